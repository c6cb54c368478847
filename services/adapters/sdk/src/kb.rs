//! Robots from the knowledge base: the robots of one concept, the site's locations and
//! zones, and following `skillmesh/kb/events` so robots added, removed or changed in the
//! KB at run time are served, dropped or updated without a restart.

use crate::adapter::{Adapter, AdapterError};
use crate::driver::RobotDriver;
use crate::robot::{number, Point, RobotInfo, Site, UNKNOWN_LOCATION};
use serde_json::Value;
use skillmesh_bus::{Bus, BusError};
use skillmesh_proto::kb::{Change, InstanceView, KbAnswer, KbEvent, KbQuery};
use skillmesh_proto::{keys, Empty};
use std::collections::{BTreeMap, BTreeSet};
use std::future::Future;
use std::time::Duration;

/// KB names the SDK relies on (built-in concepts and properties of the ontology).
pub const LOCATION_CONCEPT: &str = "Location";
pub const ZONE_CONCEPT: &str = "Zone";
pub const LOCATION_PROPERTY: &str = "location";
pub const IN_SERVICE_PROPERTY: &str = "in_service";
pub const ZONE_LOCATIONS_PROPERTY: &str = "locations";

#[derive(Debug, thiserror::Error)]
pub enum KbError {
    #[error(transparent)]
    Bus(#[from] BusError),
    #[error("the KB answered `{query}` with {answer}, expected a list of ids")]
    UnexpectedAnswer { query: String, answer: String },
    #[error(transparent)]
    Adapter(#[from] AdapterError),
}

/// Asks the KB service; every call waits at most `deadline` for an answer.
#[derive(Clone)]
pub struct KbClient {
    bus: Bus,
    deadline: Duration,
}

impl KbClient {
    pub fn new(bus: Bus, deadline: Duration) -> Self {
        Self { bus, deadline }
    }

    pub async fn instances_of(&self, concept: &str) -> Result<Vec<String>, KbError> {
        let q = KbQuery::InstancesOf {
            concept: concept.to_string(),
        };
        match self
            .bus
            .query::<_, KbAnswer>(keys::KB_QUERY, &q, self.deadline)
            .await?
        {
            KbAnswer::Ids(ids) => Ok(ids),
            other => Err(KbError::UnexpectedAnswer {
                query: format!("instances_of {concept}"),
                answer: format!("{other:?}"),
            }),
        }
    }

    pub async fn instance(&self, id: &str) -> Result<InstanceView, KbError> {
        Ok(self
            .bus
            .query(&keys::kb_instance(id), &Empty {}, self.deadline)
            .await?)
    }

    /// Every robot of `concept` (transitively, as the KB answers `instances_of`).
    pub async fn robots(&self, concept: &str) -> Result<Vec<RobotInfo>, KbError> {
        let mut out = Vec::new();
        for id in self.instances_of(concept).await? {
            out.push(robot_from_view(&self.instance(&id).await?, concept));
        }
        Ok(out)
    }

    /// Coordinates of every `Location` (those without `x`/`y` are left out) and the
    /// members of every `Zone`.
    pub async fn site(&self) -> Result<Site, KbError> {
        let mut site = Site::default();
        for id in self.instances_of(LOCATION_CONCEPT).await? {
            if let Some(p) = point_of(&self.instance(&id).await?) {
                site.locations.insert(id, p);
            } else {
                tracing::warn!(location = %id, "location has no x/y coordinates; travel to it cannot be timed");
            }
        }
        for id in self.instances_of(ZONE_CONCEPT).await? {
            let view = self.instance(&id).await?;
            let members = properties_of(&view)
                .get(ZONE_LOCATIONS_PROPERTY)
                .and_then(Value::as_array)
                .map(|a| {
                    a.iter()
                        .filter_map(|v| v.as_str().map(str::to_string))
                        .collect()
                })
                .unwrap_or_default();
            site.zones.insert(id, members);
        }
        Ok(site)
    }
}

/// Resolved properties by plain name (a value set on the instance wins over an
/// inherited one of the same name) and by qualified `Declarer.name`.
pub fn properties_of(view: &InstanceView) -> BTreeMap<String, Value> {
    let mut out: BTreeMap<String, Value> = BTreeMap::new();
    for p in &view.properties {
        let own = p.value_from == skillmesh_proto::kb::ValueOrigin::Instance;
        let replace = match out.get(&p.name) {
            None => true,
            Some(v) => own || (v.is_null() && !p.value.is_null()),
        };
        if replace {
            out.insert(p.name.clone(), p.value.clone());
        }
        if p.declared_by.is_some() {
            out.insert(p.qualified_name(), p.value.clone());
        }
    }
    out
}

/// A robot as the adapter serves it, from its KB instance.
pub fn robot_from_view(view: &InstanceView, robot_type: &str) -> RobotInfo {
    let properties = properties_of(view);
    let location = properties
        .get(LOCATION_PROPERTY)
        .and_then(Value::as_str)
        .map(str::to_string)
        .unwrap_or_else(|| UNKNOWN_LOCATION.to_string());
    let in_service = properties
        .get(IN_SERVICE_PROPERTY)
        .and_then(Value::as_bool)
        .unwrap_or(true);
    RobotInfo {
        id: view.id.clone(),
        robot_type: robot_type.to_string(),
        location,
        in_service,
        skillset: view.skillset.clone(),
        properties,
    }
}

/// `x`/`y` of a location instance.
pub fn point_of(view: &InstanceView) -> Option<Point> {
    let props = properties_of(view);
    Some(Point {
        x: number(props.get("x")?)?,
        y: number(props.get("y")?)?,
    })
}

fn touches_location_property(change: &Change) -> bool {
    let is_loc = |p: &str| p == LOCATION_PROPERTY || p.ends_with(".location");
    match change {
        Change::SetProperty { property, .. } | Change::RemoveProperty { property, .. } => {
            is_loc(property)
        }
        _ => false,
    }
}

fn changes_site(change: &Change, site: &Site) -> bool {
    match change {
        Change::AddInstance { .. }
        | Change::RemoveInstance { .. }
        | Change::AddConcepts { .. }
        | Change::RemoveConcepts { .. }
        | Change::AddConcept { .. } => true,
        other => {
            let t = other.target();
            site.locations.contains_key(t) || site.zones.contains_key(t)
        }
    }
}

/// Serves every robot of `concept` in the KB through `adapter` until `shutdown`
/// completes (the adapter itself is left running; shut it down after). Waits for the
/// KB service when it is not there yet.
pub async fn follow_kb<D: RobotDriver>(
    adapter: &Adapter<D>,
    concept: &str,
    kb_deadline: Duration,
    shutdown: impl Future<Output = ()>,
) -> Result<(), KbError> {
    tokio::pin!(shutdown);
    let kb = KbClient::new(adapter.bus().clone(), kb_deadline);
    // Subscribe before the first sync so no change falls between the two.
    let events = adapter.bus().subscribe::<KbEvent>(keys::KB_EVENTS).await?;
    let mut wait = Duration::from_millis(100);
    loop {
        let sync = async {
            adapter.set_site(kb.site().await?);
            resync_members(adapter, &kb, concept).await
        };
        tokio::select! {
            _ = &mut shutdown => return Ok(()),
            r = sync => match r {
                Ok(()) => break,
                Err(e) => {
                    tracing::warn!(%concept, "robots from the KB: {e}; retrying");
                    tokio::select! {
                        _ = &mut shutdown => return Ok(()),
                        _ = tokio::time::sleep(wait) => {}
                    }
                    wait = (wait * 2).min(Duration::from_secs(2));
                }
            }
        }
    }
    tracing::info!(%concept, robots = ?adapter.robot_ids(), "serving the KB's robots");
    loop {
        let ev = tokio::select! {
            _ = &mut shutdown => return Ok(()),
            ev = events.recv() => ev,
        };
        let Some(ev) = ev else { return Ok(()) };
        let Ok(ev) = ev.msg else { continue };
        if let Err(e) = apply_event(adapter, &kb, concept, &ev).await {
            tracing::warn!(revision = ev.revision, "applying a KB change: {e}");
        }
    }
}

/// Adds robots the KB has and the adapter does not serve, removes the reverse.
async fn resync_members<D: RobotDriver>(
    adapter: &Adapter<D>,
    kb: &KbClient,
    concept: &str,
) -> Result<(), KbError> {
    let wanted: BTreeSet<String> = kb.instances_of(concept).await?.into_iter().collect();
    let served: BTreeSet<String> = adapter.robot_ids().into_iter().collect();
    for id in served.difference(&wanted) {
        adapter.remove_robot(id).await;
    }
    for id in wanted.difference(&served) {
        let info = robot_from_view(&kb.instance(id).await?, concept);
        adapter.add_robot(info).await?;
    }
    Ok(())
}

async fn apply_event<D: RobotDriver>(
    adapter: &Adapter<D>,
    kb: &KbClient,
    concept: &str,
    ev: &KbEvent,
) -> Result<(), KbError> {
    if ev.changes.iter().any(|c| changes_site(c, &adapter.site())) {
        adapter.set_site(kb.site().await?);
    }
    let before: BTreeSet<String> = adapter.robot_ids().into_iter().collect();
    // Only these change which instances are robots of the concept; most events (a job's
    // effects) set properties, and every adapter would otherwise ask the KB per event.
    if ev.changes.iter().any(|c| {
        matches!(
            c,
            Change::AddConcept { .. }
                | Change::AddInstance { .. }
                | Change::RemoveInstance { .. }
                | Change::AddConcepts { .. }
                | Change::RemoveConcepts { .. }
        )
    }) {
        resync_members(adapter, kb, concept).await?;
    }
    let mut touched: BTreeMap<&str, bool> = BTreeMap::new();
    for c in &ev.changes {
        if before.contains(c.target()) {
            *touched.entry(c.target()).or_default() |= touches_location_property(c);
        }
    }
    for (id, location_changed) in touched {
        if !adapter.robot_ids().iter().any(|r| r == id) {
            continue;
        }
        let fresh = robot_from_view(&kb.instance(id).await?, concept);
        adapter
            .update_robot(id, |info| {
                info.properties = fresh.properties;
                info.skillset = fresh.skillset;
                info.in_service = fresh.in_service;
                // The adapter knows where its robot went; only an explicit KB change of
                // `location` (a worker moved it, a KB effect) overrides that.
                if location_changed {
                    info.location = fresh.location;
                }
            })
            .await;
        tracing::info!(robot = %id, revision = ev.revision, "robot updated from the KB");
    }
    Ok(())
}
