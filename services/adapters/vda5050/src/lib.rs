//! skillmesh-vda5050: the adapter that drives VDA 5050 vehicles (AGVs, AMRs) over MQTT,
//! as their master control, on the adapter SDK.
//!
//! It serves every robot of the KB concept `robot_type` (default `Vda5050Vehicle`) whose
//! KB instance names its VDA 5050 identity (`vda_manufacturer`, `vda_serial_number`, …;
//! see the crate README and [`props`]). Skills become orders ([`driver`]): `move` an
//! order from the vehicle's last node to the location's node, `grab`/`store`/`place`
//! the predefined `pick`/`drop` node actions, other skills the actions the KB or the
//! factsheet names; cancel becomes the instant action `cancelOrder`. The vehicle's
//! `state` decides how a command ends. A vehicle is served (its liveliness token held)
//! only while it is healthy ([`fleet::Health`]): a FATAL error, an operating mode other
//! than AUTOMATIC/SEMIAUTOMATIC, `CONNECTIONBROKEN`/`OFFLINE` on its connection topic or
//! a silent `state` fail its running command and withdraw the token. MQTT connections
//! reconnect with back-off and resubscribe; an order is never sent twice.
//!
//! ```text
//! skillmesh_vda5050::run(VdaConfig::default(), bus, shutdown).await?;
//! ```

pub mod driver;
pub mod fleet;
pub mod props;
pub mod wire;

pub use driver::{Timing, VdaDriver};
pub use fleet::{Fleet, Health, LinkConfig};
pub use props::{NodeMap, NodeSpec, Vehicle};

use serde::{Deserialize, Serialize};
use skillmesh_adapter_sdk::kb::LOCATION_CONCEPT;
use skillmesh_adapter_sdk::{Adapter, AdapterConfig, KbClient, RobotInfo};
use skillmesh_bus::Bus;
use skillmesh_proto::kb::{Change, KbEvent};
use skillmesh_proto::keys;
use std::collections::{BTreeMap, HashMap};
use std::future::Future;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The KB concept whose instances the adapter serves unless configured otherwise (a
/// launcher starts the adapter when the KB has instances of it).
pub const DEFAULT_ROBOT_TYPE: &str = "Vda5050Vehicle";

/// Configuration of one VDA 5050 adapter process.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VdaConfig {
    /// The KB concept whose robots are VDA 5050 vehicles.
    pub robot_type: String,
    /// The broker of every vehicle whose KB instance names no `vda_broker`.
    pub broker: String,
    /// MQTT client id (a suffix is added for a second broker); default
    /// `skillmesh-vda5050-{instance}`.
    pub client_id: Option<String>,
    /// Names the adapter process in its liveliness token; random when absent.
    pub instance: Option<String>,
    /// MQTT user name of master control (the broker's ACL grants it the vehicles' order
    /// and instantActions topics); none: anonymous.
    pub username: Option<String>,
    /// A file whose first line is the MQTT password of `username` (e.g. a systemd
    /// credential), so no password sits in the config.
    pub password_file: Option<std::path::PathBuf>,
    /// MQTT keep-alive towards the broker (s, ≥ 1).
    pub keep_alive_s: u64,
    /// First and longest wait between reconnection attempts.
    pub reconnect_min_ms: u64,
    pub reconnect_max_ms: u64,
    /// A vehicle without `state` for this long is lost (robot property
    /// `vda_state_timeout_s` wins). VDA 5050 vehicles send one at least every 30 s.
    pub state_timeout_ms: u64,
    /// An order must show in the vehicle's state within this time.
    pub order_accept_timeout_ms: u64,
    /// `cancelOrder` must be confirmed within this time.
    pub cancel_timeout_ms: u64,
    /// How long a message waits for a disconnected broker before its command fails.
    pub publish_wait_ms: u64,
    /// m/s for estimates when neither factsheet (`speedMax`) nor KB (`speed_mps`) say.
    pub default_speed_mps: f64,
    /// How long one KB query may take.
    pub kb_deadline_ms: u64,
    /// How long shutdown lets running commands finish before leaving them to the vehicles.
    pub shutdown_grace_ms: u64,
}

impl Default for VdaConfig {
    fn default() -> Self {
        Self {
            robot_type: DEFAULT_ROBOT_TYPE.into(),
            broker: "mqtt://127.0.0.1:1883".into(),
            client_id: None,
            instance: None,
            username: None,
            password_file: None,
            keep_alive_s: 15,
            reconnect_min_ms: 100,
            reconnect_max_ms: 5000,
            state_timeout_ms: 45_000,
            order_accept_timeout_ms: 5000,
            cancel_timeout_ms: 10_000,
            publish_wait_ms: 10_000,
            default_speed_mps: 1.0,
            kb_deadline_ms: 3000,
            shutdown_grace_ms: 2000,
        }
    }
}

impl VdaConfig {
    pub fn timing(&self) -> Timing {
        Timing {
            state_timeout: Duration::from_millis(self.state_timeout_ms),
            accept_timeout: Duration::from_millis(self.order_accept_timeout_ms),
            cancel_timeout: Duration::from_millis(self.cancel_timeout_ms),
            publish_wait: Duration::from_millis(self.publish_wait_ms),
            default_speed_mps: self.default_speed_mps,
        }
    }

    /// Reads a config file (JSON; missing fields take their defaults); errors name the file.
    pub fn load(path: &std::path::Path) -> anyhow::Result<VdaConfig> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("vda5050 config {}: {e}", path.display()))?;
        let c: VdaConfig = serde_json::from_str(&text)
            .map_err(|e| anyhow::anyhow!("vda5050 config {}: {e}", path.display()))?;
        c.validate()
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        Ok(c)
    }

    /// Checks the values `run` would refuse.
    pub fn validate(&self) -> anyhow::Result<()> {
        if self.robot_type.trim().is_empty() {
            anyhow::bail!("vda5050 config: `robot_type` is empty");
        }
        props::parse_broker(&self.broker)
            .map_err(|e| anyhow::anyhow!("vda5050 config: `broker`: {e}"))?;
        if self.keep_alive_s == 0 {
            anyhow::bail!("vda5050 config: `keep_alive_s` must be at least 1");
        }
        if self.state_timeout_ms == 0 {
            anyhow::bail!("vda5050 config: `state_timeout_ms` must be positive");
        }
        if self.password_file.is_some() && self.username.is_none() {
            anyhow::bail!("vda5050 config: `password_file` needs a `username`");
        }
        Ok(())
    }

    /// User name and password for the broker (the password read from `password_file`).
    pub fn credentials(&self) -> anyhow::Result<Option<(String, String)>> {
        let Some(user) = &self.username else {
            return Ok(None);
        };
        let password = match &self.password_file {
            Some(p) => std::fs::read_to_string(p)
                .map_err(|e| {
                    anyhow::anyhow!("vda5050 config: `password_file` {}: {e}", p.display())
                })?
                .lines()
                .next()
                .unwrap_or_default()
                .to_string(),
            None => String::new(),
        };
        Ok(Some((user.clone(), password)))
    }
}

/// Serves the KB's VDA 5050 vehicles until `shutdown` completes.
pub async fn run(
    config: VdaConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    config.validate()?;
    let credentials = config.credentials()?;
    let mut ac = AdapterConfig::new(&config.robot_type);
    if let Some(i) = &config.instance {
        ac.instance = i.clone();
    }
    ac.shutdown_grace = Duration::from_millis(config.shutdown_grace_ms);
    let client_id = config
        .client_id
        .clone()
        .unwrap_or_else(|| format!("skillmesh-vda5050-{}", ac.instance));
    let fleet = Fleet::new(LinkConfig {
        client_id,
        keep_alive: Duration::from_secs(config.keep_alive_s),
        reconnect_min: Duration::from_millis(config.reconnect_min_ms.max(10)),
        reconnect_max: Duration::from_millis(config.reconnect_max_ms.max(config.reconnect_min_ms)),
        credentials,
    });
    let adapter = Adapter::start(
        bus.clone(),
        ac,
        VdaDriver::new(fleet.clone(), config.timing()),
    )
    .await?;
    let result = supervise(&adapter, &config, shutdown).await;
    adapter.driver().set_closing();
    adapter.shutdown().await;
    fleet.close().await;
    result
}

/// What the KB says: the robots of the concept, and the nodes.
struct KbView {
    robots: BTreeMap<String, RobotInfo>,
    nodes: NodeMap,
}

async fn load_kb(
    kb: &KbClient,
    concept: &str,
) -> Result<(KbView, skillmesh_adapter_sdk::Site), skillmesh_adapter_sdk::KbError> {
    let robots = kb
        .robots(concept)
        .await?
        .into_iter()
        .map(|r| (r.id.clone(), r))
        .collect();
    let mut nodes = NodeMap::default();
    for id in kb.instances_of(LOCATION_CONCEPT).await? {
        if let Some(n) = props::node_of_view(&kb.instance(&id).await?) {
            nodes.insert(n);
        }
    }
    let site = kb.site().await?;
    Ok((KbView { robots, nodes }, site))
}

/// Per robot: what the supervisor last did about it.
#[derive(Default)]
struct Watch {
    problem: Option<String>,
    fault_since: Option<Instant>,
    state_requested: Option<(u64, Instant)>,
    /// The vehicle record followed (a new one after an identity change in the KB).
    tracked: Option<Arc<fleet::Tracked>>,
}

async fn supervise(
    adapter: &Adapter<VdaDriver>,
    config: &VdaConfig,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    tokio::pin!(shutdown);
    let concept = config.robot_type.as_str();
    let kb = KbClient::new(
        adapter.bus().clone(),
        Duration::from_millis(config.kb_deadline_ms),
    );
    let events = adapter.bus().subscribe::<KbEvent>(keys::KB_EVENTS).await?;
    let fleet = adapter.driver().fleet().clone();
    let mut view = KbView {
        robots: BTreeMap::new(),
        nodes: NodeMap::default(),
    };
    let mut dirty = true;
    let mut retry_at = Instant::now();
    let mut kb_wait = Duration::from_millis(100);
    let mut watches: HashMap<String, Watch> = HashMap::new();
    let mut tick = tokio::time::interval(Duration::from_millis(100));
    loop {
        tokio::select! {
            _ = &mut shutdown => return Ok(()),
            ev = events.recv() => {
                let Some(ev) = ev else { return Ok(()) };
                if let Ok(ev) = ev.msg {
                    if ev.changes.iter().any(|c| relevant(c, &view)) {
                        dirty = true;
                    }
                }
            }
            _ = tick.tick() => {}
        }
        if dirty && Instant::now() >= retry_at {
            let loaded = tokio::select! {
                _ = &mut shutdown => return Ok(()),
                r = load_kb(&kb, concept) => r,
            };
            match loaded {
                Ok((v, site)) => {
                    dirty = false;
                    kb_wait = Duration::from_millis(100);
                    adapter.set_site(site);
                    fleet.set_nodes(v.nodes.clone());
                    for gone in view.robots.keys().filter(|id| !v.robots.contains_key(*id)) {
                        if adapter.remove_robot(gone).await {
                            tracing::info!(robot = %gone, "no longer in the KB; not served");
                        }
                        fleet.untrack(gone);
                        watches.remove(gone);
                    }
                    for (id, info) in &v.robots {
                        adapter
                            .update_robot(id, |i| {
                                i.properties = info.properties.clone();
                                i.skillset = info.skillset.clone();
                                i.in_service = info.in_service;
                            })
                            .await;
                    }
                    if view.robots.is_empty() || view.robots.keys().ne(v.robots.keys()) {
                        tracing::info!(%concept, robots = ?v.robots.keys().collect::<Vec<_>>(), nodes = v.nodes.by_location.len(), "VDA 5050 vehicles in the KB");
                    }
                    view = v;
                }
                Err(e) => {
                    tracing::warn!(%concept, "reading the KB: {e}; retrying");
                    retry_at = Instant::now() + kb_wait;
                    kb_wait = (kb_wait * 2).min(Duration::from_secs(2));
                }
            }
        }
        for (id, info) in &view.robots {
            let w = watches.entry(id.clone()).or_default();
            reconcile(adapter, config, &fleet, &view.nodes, info, w).await;
        }
    }
}

fn relevant(c: &Change, view: &KbView) -> bool {
    matches!(
        c,
        Change::AddInstance { .. }
            | Change::RemoveInstance { .. }
            | Change::AddConcept { .. }
            | Change::AddConcepts { .. }
            | Change::RemoveConcepts { .. }
    ) || view.robots.contains_key(c.target())
        || view.nodes.by_location.contains_key(c.target())
}

/// Logs a change of a robot's service (a vehicle not heard from yet is news, not a warning).
fn note(w: &mut Watch, robot: &str, problem: Option<String>) {
    note_as(w, robot, problem, true)
}

fn note_as(w: &mut Watch, robot: &str, problem: Option<String>, warn: bool) {
    if w.problem != problem {
        match &problem {
            Some(p) if warn => tracing::warn!(%robot, "not served: {p}"),
            Some(p) => tracing::info!(%robot, "not served: {p}"),
            None => tracing::info!(%robot, "vehicle healthy; served"),
        }
        w.problem = problem;
    }
}

/// Brings one robot's service in line with its vehicle: served (token held) while
/// healthy, withdrawn on a fault; its location follows the vehicle's last node.
async fn reconcile(
    adapter: &Adapter<VdaDriver>,
    config: &VdaConfig,
    fleet: &Arc<Fleet>,
    nodes: &NodeMap,
    info: &RobotInfo,
    w: &mut Watch,
) {
    let id = info.id.as_str();
    let served = adapter.robot(id).is_some();
    let vehicle = match Vehicle::of(info) {
        Ok(v) => v,
        Err(e) => {
            if served {
                adapter.remove_robot(id).await;
            }
            fleet.untrack(id);
            note(w, id, Some(e));
            return;
        }
    };
    let broker = vehicle
        .broker
        .clone()
        .unwrap_or_else(|| config.broker.clone());
    let tracked = match fleet.track(vehicle, &broker) {
        Ok(t) => t,
        Err(e) => {
            if served {
                adapter.remove_robot(id).await;
            }
            note(w, id, Some(e));
            return;
        }
    };
    if !w.tracked.as_ref().is_some_and(|t| Arc::ptr_eq(t, &tracked)) {
        w.tracked = Some(tracked.clone());
        w.state_requested = None;
    }
    // Ask for a state after every (re)connect while the vehicle has not spoken since.
    let status = tracked.link.status();
    let seen = tracked.seen();
    if status.connected {
        let due = match w.state_requested {
            None => true,
            Some((connects, at)) => {
                connects != status.connects
                    || (seen.state.is_none() && at.elapsed() > Duration::from_secs(10))
            }
        };
        if due {
            w.state_requested = Some((status.connects, Instant::now()));
            let t = tracked.clone();
            let wait = Duration::from_millis(config.publish_wait_ms);
            tokio::spawn(async move {
                if let Err(e) = t.request_state(wait).await {
                    tracing::debug!(robot = %t.vehicle().robot, "stateRequest: {e}");
                }
            });
        }
    }
    match adapter.driver().health(&tracked) {
        Health::Ok => {
            w.fault_since = None;
            let at = seen
                .state
                .as_ref()
                .and_then(|s| nodes.location_of(&s.last_node_id))
                .map(str::to_string);
            if !served {
                let mut r = info.clone();
                if let Some(l) = &at {
                    r.location = l.clone();
                }
                match adapter.add_robot(r).await {
                    Ok(()) => note(w, id, None),
                    Err(e) => note(w, id, Some(format!("serving on the bus: {e}"))),
                }
            } else if let (Some(l), Some(s)) = (at, adapter.state(id)) {
                if !s.busy && s.location != l {
                    tracing::info!(robot = %id, from = %s.location, to = %l, "location from the vehicle's lastNodeId");
                    adapter.update_robot(id, |i| i.location = l).await;
                }
            }
        }
        Health::Unknown(why) => withdraw(adapter, id, served, why, false, w).await,
        Health::Fault(why) => withdraw(adapter, id, served, why, true, w).await,
    }
}

/// Stops serving a robot whose vehicle is not healthy (or not heard from yet).
async fn withdraw(
    adapter: &Adapter<VdaDriver>,
    id: &str,
    served: bool,
    why: String,
    fault: bool,
    w: &mut Watch,
) {
    let since = *w.fault_since.get_or_insert_with(Instant::now);
    if served {
        // A running command fails through the driver first, with the vehicle's words.
        let busy = adapter.state(id).is_some_and(|s| s.busy);
        if !busy || since.elapsed() > Duration::from_millis(500) {
            adapter.remove_robot(id).await;
            note_as(w, id, Some(why), true);
        }
    } else {
        note_as(w, id, Some(why), fault);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(dead_code)]
    fn run_is_send(bus: Bus) {
        fn send<T: Send>(_: T) {}
        send(run(VdaConfig::default(), bus, async {}));
    }

    #[test]
    fn config_reads_with_defaults_and_checks_the_broker() {
        let c: VdaConfig = serde_json::from_str(r#"{"broker": "mqtt://10.1.2.3:1884"}"#).unwrap();
        assert_eq!(
            (c.robot_type.as_str(), c.keep_alive_s),
            ("Vda5050Vehicle", 15)
        );
        c.validate().unwrap();
        let bad = VdaConfig {
            broker: "mqtts://x".into(),
            ..VdaConfig::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("broker"));
    }

    #[test]
    fn credentials_come_from_the_user_name_and_the_password_file() {
        let dir = std::env::temp_dir().join(format!("vda-cred-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let pw = dir.join("pw");
        std::fs::write(&pw, "s3cret\n").unwrap();
        let c: VdaConfig = serde_json::from_str(&format!(
            r#"{{"username": "skillmesh-vda5050", "password_file": "{}"}}"#,
            pw.display()
        ))
        .unwrap();
        c.validate().unwrap();
        assert_eq!(
            c.credentials().unwrap(),
            Some(("skillmesh-vda5050".into(), "s3cret".into()))
        );
        assert_eq!(VdaConfig::default().credentials().unwrap(), None);
        let no_user = VdaConfig {
            password_file: Some(pw.clone()),
            ..VdaConfig::default()
        };
        assert!(no_user
            .validate()
            .unwrap_err()
            .to_string()
            .contains("username"));
        let missing = VdaConfig {
            username: Some("u".into()),
            password_file: Some(dir.join("absent")),
            ..VdaConfig::default()
        };
        assert!(missing
            .credentials()
            .unwrap_err()
            .to_string()
            .contains("absent"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
