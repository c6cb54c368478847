//! What the task interpreter needs from a knowledge base, and how skill effects change it.
//!
//! The trait is deliberately small so that an adapter to the real KB (`skillmesh-ontology`)
//! is a few lines. Location semantics (§4.1: every LocationEntity has a `location` property):
//! an object held or stored by a robot has `location` = the robot's id; a robot's move sets the
//! robot's `location`; an object's *effective* location follows its carrier chain
//! ([`location_of`]).

use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};

/// Concept given to the placeholder robots of a simulation (`robot#<segment>`).
pub const CARRIER_CONCEPT: &str = "Robot";

/// Read access to a knowledge base.
pub trait KbView {
    /// Whether a concept of this name exists (TBox).
    fn concept_exists(&self, concept: &str) -> bool;
    /// Whether an instance of this id exists (ABox).
    fn instance_exists(&self, id: &str) -> bool;
    /// Whether `id` is an instance of `concept` or of one of its descendants.
    fn isa(&self, id: &str, concept: &str) -> bool;
    /// Property of an instance, inherited values included; `path` is `property` or
    /// `Parent.property` (properties inherited under one name from several parents).
    fn property(&self, id: &str, path: &str) -> Option<Value>;
    /// All instances of a concept (descendants included), in a stable order.
    fn instances_of(&self, concept: &str) -> Vec<String>;
    /// Human name of an instance in a language (`en`, `de`).
    fn label(&self, id: &str, lang: &str) -> Option<String>;
    /// Distance between two locations, when the KB knows it; `nearest` falls back to
    /// "same location first, then by id".
    fn distance(&self, _from: &str, _to: &str) -> Option<f64> {
        None
    }
    /// Whether two parts fit together through their shared interface concepts (Fig. 76);
    /// `None` when the KB cannot tell.
    fn fits(&self, _a: &str, _b: &str) -> Option<bool> {
        None
    }
}

/// A change to the KB caused by a skill (convertible 1:1 into a KB change set).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum Effect {
    SetProperty {
        instance: String,
        property: String,
        value: Value,
    },
    AddConcept {
        instance: String,
        concept: String,
    },
    RemoveConcept {
        instance: String,
        concept: String,
    },
}

/// A KB that effects can be applied to (a simulation copy, or an overlay).
pub trait KbWorld: KbView {
    fn apply(&mut self, effect: &Effect) -> Result<(), String>;
}

/// The effective location of an instance: its `location`, followed through carriers
/// (`location` naming a robot, or a workpiece a part is joined to → that one's location) until
/// an instance without a `location` (a place). `None` when unknown or cyclic.
pub fn location_of(kb: &dyn KbView, id: &str) -> Option<String> {
    let mut cur = kb.property(id, "location")?.as_str()?.to_string();
    let mut seen = BTreeSet::from([id.to_string()]);
    while let Some(next) = kb
        .property(&cur, "location")
        .and_then(|v| v.as_str().map(str::to_string))
    {
        if !seen.insert(cur.clone()) {
            return None;
        }
        cur = next;
    }
    Some(cur)
}

/// Loose equality used by filters and `==`: numbers compare numerically.
pub fn values_equal(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// The instance of all `concepts` satisfying the property `filters` that is nearest to `from`
/// (by [`KbView::distance`], else same location first), ties broken by id.
pub fn nearest(
    kb: &dyn KbView,
    concepts: &[String],
    from: &str,
    filters: &[(String, Value)],
) -> Option<String> {
    let first = concepts.first()?;
    let mut best: Option<(f64, String)> = None;
    for id in kb.instances_of(first) {
        if !concepts.iter().all(|c| kb.isa(&id, c)) {
            continue;
        }
        if !filters.iter().all(|(p, v)| {
            kb.property(&id, p).is_some_and(|x| {
                crate::symbolic::observe_comparison(&x, v);
                values_equal(&x, v)
            })
        }) {
            continue;
        }
        let Some(loc) = location_of(kb, &id) else {
            continue;
        };
        crate::symbolic::observe_text_comparison(&loc, from);
        let d = if loc == from {
            0.0
        } else {
            kb.distance(from, &loc).unwrap_or(f64::MAX / 2.0)
        };
        let better = match &best {
            None => true,
            Some((bd, bid)) => d < *bd || (d == *bd && id < *bid),
        };
        if better {
            best = Some((d, id));
        }
    }
    best.map(|(_, id)| id)
}

/// Copy-on-write view over a KB: effects land in the overlay, the base stays untouched.
/// Simulation uses it; cloning it forks the simulated world cheaply. Concepts added here are
/// matched by name only (the overlay has no TBox to infer their ancestors).
#[derive(Clone)]
pub struct Overlay<'a> {
    base: &'a dyn KbView,
    props: BTreeMap<(String, String), Value>,
    added: BTreeMap<String, BTreeSet<String>>,
    removed: BTreeMap<String, BTreeSet<String>>,
    log: Vec<Effect>,
}

impl<'a> Overlay<'a> {
    pub fn new(base: &'a dyn KbView) -> Self {
        Overlay {
            base,
            props: BTreeMap::new(),
            added: BTreeMap::new(),
            removed: BTreeMap::new(),
            log: Vec::new(),
        }
    }

    /// Every effect applied, in order.
    pub fn applied(&self) -> &[Effect] {
        &self.log
    }
}

impl KbView for Overlay<'_> {
    fn concept_exists(&self, concept: &str) -> bool {
        self.base.concept_exists(concept)
    }
    fn instance_exists(&self, id: &str) -> bool {
        self.added.contains_key(id) || self.base.instance_exists(id)
    }
    fn isa(&self, id: &str, concept: &str) -> bool {
        if self.removed.get(id).is_some_and(|s| s.contains(concept)) {
            return false;
        }
        self.added.get(id).is_some_and(|s| s.contains(concept)) || self.base.isa(id, concept)
    }
    fn property(&self, id: &str, path: &str) -> Option<Value> {
        match self.props.get(&(id.to_string(), path.to_string())) {
            Some(v) => Some(v.clone()),
            None => self.base.property(id, path),
        }
    }
    fn instances_of(&self, concept: &str) -> Vec<String> {
        let mut out: BTreeSet<String> = self.base.instances_of(concept).into_iter().collect();
        for (id, cs) in &self.added {
            if cs.contains(concept) {
                out.insert(id.clone());
            }
        }
        out.into_iter().filter(|id| self.isa(id, concept)).collect()
    }
    fn label(&self, id: &str, lang: &str) -> Option<String> {
        self.base.label(id, lang)
    }
    fn distance(&self, from: &str, to: &str) -> Option<f64> {
        self.base.distance(from, to)
    }
    fn fits(&self, a: &str, b: &str) -> Option<bool> {
        self.base.fits(a, b)
    }
}

impl KbWorld for Overlay<'_> {
    fn apply(&mut self, effect: &Effect) -> Result<(), String> {
        match effect {
            Effect::SetProperty {
                instance,
                property,
                value,
            } => {
                self.props
                    .insert((instance.clone(), property.clone()), value.clone());
            }
            Effect::AddConcept { instance, concept } => {
                if let Some(r) = self.removed.get_mut(instance) {
                    r.remove(concept);
                }
                self.added
                    .entry(instance.clone())
                    .or_default()
                    .insert(concept.clone());
            }
            Effect::RemoveConcept { instance, concept } => {
                if let Some(a) = self.added.get_mut(instance) {
                    a.remove(concept);
                }
                self.removed
                    .entry(instance.clone())
                    .or_default()
                    .insert(concept.clone());
            }
        }
        self.log.push(effect.clone());
        Ok(())
    }
}

/// Prefix of the placeholder robot ids the interpreter uses when no robot is assigned
/// (simulation): `robot#<segment>`.
pub const PLACEHOLDER_ROBOT_PREFIX: &str = "robot#";

impl Effect {
    /// The instance the effect changes.
    pub fn instance(&self) -> &str {
        match self {
            Effect::SetProperty { instance, .. }
            | Effect::AddConcept { instance, .. }
            | Effect::RemoveConcept { instance, .. } => instance,
        }
    }

    /// The same change in the KB's change-set vocabulary.
    pub fn to_change(&self) -> skillmesh_proto::kb::Change {
        use skillmesh_proto::kb::Change;
        match self.clone() {
            Effect::SetProperty {
                instance,
                property,
                value,
            } => Change::SetProperty {
                id: instance,
                property,
                value,
            },
            Effect::AddConcept { instance, concept } => Change::AddConcepts {
                id: instance,
                concepts: vec![concept],
            },
            Effect::RemoveConcept { instance, concept } => Change::RemoveConcepts {
                id: instance,
                concepts: vec![concept],
            },
        }
    }
}

/// A change set for the real KB; effects on simulation placeholder robots are left out.
pub fn change_set(
    effects: &[Effect],
    expected_revision: Option<u64>,
) -> skillmesh_proto::kb::ChangeSet {
    skillmesh_proto::kb::ChangeSet {
        expected_revision,
        changes: effects
            .iter()
            .filter(|e| !e.instance().starts_with(PLACEHOLDER_ROBOT_PREFIX))
            .map(Effect::to_change)
            .collect(),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use serde_json::json;

    /// A box on a shelf and a robot at a bench.
    pub(crate) struct Tiny;
    impl KbView for Tiny {
        fn concept_exists(&self, c: &str) -> bool {
            c == "Robot"
        }
        fn instance_exists(&self, id: &str) -> bool {
            ["box", "bot", "shelf", "bench", "far"].contains(&id)
        }
        fn isa(&self, id: &str, c: &str) -> bool {
            (c == "Robot" && id == "bot") || (c == "Thing" && id == "box")
        }
        fn property(&self, id: &str, p: &str) -> Option<Value> {
            match (id, p) {
                ("box", "location") => Some(json!("shelf")),
                ("box", "size") => Some(json!(2)),
                ("bot", "location") => Some(json!("bench")),
                _ => None,
            }
        }
        fn instances_of(&self, c: &str) -> Vec<String> {
            if c == "Thing" {
                vec!["box".into()]
            } else {
                vec![]
            }
        }
        fn label(&self, _: &str, _: &str) -> Option<String> {
            None
        }
    }

    #[test]
    fn overlay_changes_stay_in_the_overlay_and_carriers_are_followed() {
        let base = Tiny;
        let mut o = Overlay::new(&base);
        o.apply(&Effect::SetProperty {
            instance: "box".into(),
            property: "location".into(),
            value: json!("bot"),
        })
        .unwrap();
        assert_eq!(location_of(&o, "box").as_deref(), Some("bench"));
        assert_eq!(location_of(&base, "box").as_deref(), Some("shelf"));
        o.apply(&Effect::SetProperty {
            instance: "bot".into(),
            property: "location".into(),
            value: json!("far"),
        })
        .unwrap();
        assert_eq!(location_of(&o, "box").as_deref(), Some("far"));
        o.apply(&Effect::AddConcept {
            instance: "box".into(),
            concept: "Thing".into(),
        })
        .unwrap();
        o.apply(&Effect::AddConcept {
            instance: "new".into(),
            concept: "Thing".into(),
        })
        .unwrap();
        assert_eq!(o.instances_of("Thing"), ["box", "new"]);
        o.apply(&Effect::RemoveConcept {
            instance: "box".into(),
            concept: "Thing".into(),
        })
        .unwrap();
        assert_eq!(o.instances_of("Thing"), ["new"]);
        assert!(!o.isa("box", "Thing"));
        assert_eq!(o.applied().len(), 5);
        // a carrier cycle is not an endless loop
        o.apply(&Effect::SetProperty {
            instance: "bot".into(),
            property: "location".into(),
            value: json!("box"),
        })
        .unwrap();
        assert_eq!(location_of(&o, "box"), None);
    }

    #[test]
    fn nearest_uses_filters_then_distance_then_id() {
        let base = Tiny;
        let mut o = Overlay::new(&base);
        o.apply(&Effect::AddConcept {
            instance: "a".into(),
            concept: "Thing".into(),
        })
        .unwrap();
        o.apply(&Effect::SetProperty {
            instance: "a".into(),
            property: "location".into(),
            value: json!("bench"),
        })
        .unwrap();
        o.apply(&Effect::SetProperty {
            instance: "a".into(),
            property: "size".into(),
            value: json!(2.0),
        })
        .unwrap();
        let size2 = [("size".to_string(), json!(2))];
        assert_eq!(
            nearest(&o, &["Thing".into()], "bench", &size2).as_deref(),
            Some("a")
        );
        assert_eq!(
            nearest(&o, &["Thing".into()], "shelf", &size2).as_deref(),
            Some("box")
        );
        assert_eq!(
            nearest(&o, &["Thing".into()], "shelf", &[("size".into(), json!(3))]),
            None
        );
        assert_eq!(
            nearest(&o, &["Thing".into(), "Robot".into()], "shelf", &[]),
            None
        );
    }

    #[test]
    fn change_sets_leave_out_placeholder_robots() {
        let effects = vec![
            Effect::AddConcept {
                instance: "robot#2".into(),
                concept: "Robot".into(),
            },
            Effect::SetProperty {
                instance: "box".into(),
                property: "location".into(),
                value: json!("mobipick_1"),
            },
            Effect::RemoveConcept {
                instance: "box".into(),
                concept: "Raw".into(),
            },
        ];
        let cs = change_set(&effects, Some(7));
        assert_eq!(cs.expected_revision, Some(7));
        assert_eq!(cs.changes.len(), 2);
        assert_eq!(
            cs.changes[0],
            skillmesh_proto::kb::Change::SetProperty {
                id: "box".into(),
                property: "location".into(),
                value: json!("mobipick_1")
            }
        );
    }
}
