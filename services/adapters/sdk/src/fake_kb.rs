//! A stand-in for the KB service on the real bus, for tests and demos without one:
//! answers `skillmesh/kb/query` (`instances_of`, `isa`) and `skillmesh/kb/instance/{id}`
//! from `InstanceView`s, and publishes `KbEvent`s for the changes applied to it.

use serde_json::Value;
use skillmesh_bus::{Bus, BusError, Served};
use skillmesh_proto::kb::{
    Change, InstanceView, KbAnswer, KbEvent, KbQuery, LocationSpec, ResolvedProperty, ValueOrigin,
    ValueType,
};
use skillmesh_proto::{keys, Empty, ErrorReply, SkillSet};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

struct State {
    views: BTreeMap<String, InstanceView>,
    revision: u64,
}

pub struct FakeKb {
    bus: Bus,
    state: Arc<Mutex<State>>,
    _served: Vec<Served>,
}

fn lock(s: &Mutex<State>) -> std::sync::MutexGuard<'_, State> {
    s.lock().unwrap_or_else(|e| e.into_inner())
}

/// An instance view from plain data: `properties` is a JSON object whose values are
/// set on the instance; `concepts` double as the ancestors.
pub fn view(
    id: &str,
    concepts: &[&str],
    properties: Value,
    skillset: Option<SkillSet>,
) -> InstanceView {
    let properties = properties
        .as_object()
        .map(|o| {
            o.iter()
                .map(|(k, v)| ResolvedProperty {
                    name: k.clone(),
                    declared_by: None,
                    value_from: ValueOrigin::Instance,
                    value: v.clone(),
                    value_type: ValueType::Any,
                })
                .collect()
        })
        .unwrap_or_default();
    let mut ancestors: Vec<String> = concepts.iter().map(|c| c.to_string()).collect();
    ancestors.sort();
    InstanceView {
        id: id.into(),
        concepts: concepts.iter().map(|c| c.to_string()).collect(),
        ancestors,
        labels: BTreeMap::new(),
        properties,
        skillset,
        revision: 0,
    }
}

impl FakeKb {
    pub async fn serve(bus: &Bus, views: Vec<InstanceView>) -> Result<Self, BusError> {
        let state = Arc::new(Mutex::new(State {
            views: views.into_iter().map(|v| (v.id.clone(), v)).collect(),
            revision: 1,
        }));
        let s = state.clone();
        let query = bus
            .serve(keys::KB_QUERY, move |_ctx, q: KbQuery| {
                let s = s.clone();
                async move {
                    let st = lock(&s);
                    let is = |v: &InstanceView, c: &str| {
                        v.concepts.iter().chain(&v.ancestors).any(|x| x == c)
                    };
                    match q {
                        KbQuery::InstancesOf { concept } => Ok(KbAnswer::Ids(
                            st.views
                                .values()
                                .filter(|v| is(v, &concept))
                                .map(|v| v.id.clone())
                                .collect(),
                        )),
                        KbQuery::Isa { id, concept } => Ok(KbAnswer::Bool(
                            st.views.get(&id).is_some_and(|v| is(v, &concept)),
                        )),
                        other => Err(ErrorReply::invalid(format!(
                            "the fake KB does not answer {other:?}"
                        ))),
                    }
                }
            })
            .await?;
        let s = state.clone();
        let instance = bus
            .serve(keys::KB_INSTANCE_ANY, move |ctx, _: Empty| {
                let s = s.clone();
                async move {
                    let id = ctx.last_chunk().to_string();
                    lock(&s)
                        .views
                        .get(&id)
                        .cloned()
                        .ok_or_else(|| ErrorReply::not_found(format!("no instance `{id}`")))
                }
            })
            .await?;
        Ok(Self {
            bus: bus.clone(),
            state,
            _served: vec![query, instance],
        })
    }

    /// Applies `SetProperty`, `RemoveProperty`, `AddInstance` and `RemoveInstance`
    /// changes, then publishes them as one `KbEvent`.
    pub async fn apply(&self, changes: Vec<Change>) -> Result<u64, BusError> {
        let revision = {
            let mut st = lock(&self.state);
            for c in &changes {
                match c {
                    Change::SetProperty {
                        id,
                        property,
                        value,
                    } => {
                        if let Some(v) = st.views.get_mut(id) {
                            v.properties.retain(|p| &p.name != property);
                            v.properties.push(ResolvedProperty {
                                name: property.clone(),
                                declared_by: None,
                                value_from: ValueOrigin::Instance,
                                value: value.clone(),
                                value_type: ValueType::Any,
                            });
                        }
                    }
                    Change::RemoveProperty { id, property } => {
                        if let Some(v) = st.views.get_mut(id) {
                            v.properties.retain(|p| &p.name != property);
                        }
                    }
                    Change::AddInstance { instance } => {
                        let concepts: Vec<&str> =
                            instance.concepts.iter().map(String::as_str).collect();
                        let mut skills = SkillSet::new();
                        for (cap, spec) in &instance.skills {
                            match spec {
                                LocationSpec::Only(l) => skills.add(cap.clone(), l.iter().cloned()),
                                LocationSpec::All => {
                                    let all = st
                                        .views
                                        .values()
                                        .filter(|v| v.ancestors.iter().any(|a| a == "Location"));
                                    let all: Vec<String> = all.map(|v| v.id.clone()).collect();
                                    skills.add(cap.clone(), all)
                                }
                            }
                        }
                        let props =
                            Value::Object(instance.properties.clone().into_iter().collect());
                        let v = view(
                            &instance.id,
                            &concepts,
                            props,
                            (!skills.is_empty()).then_some(skills),
                        );
                        st.views.insert(instance.id.clone(), v);
                    }
                    Change::RemoveInstance { id } => {
                        st.views.remove(id);
                    }
                    _ => {}
                }
            }
            st.revision += 1;
            st.revision
        };
        self.bus
            .publish(keys::KB_EVENTS, &KbEvent { revision, changes })
            .await?;
        Ok(revision)
    }
}
