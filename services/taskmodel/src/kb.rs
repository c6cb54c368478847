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

/// Concept of instances that carry objects (the carrier chain of [`location_of`] follows them).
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
        if !filters
            .iter()
            .all(|(p, v)| kb.property(&id, p).is_some_and(|x| values_equal(&x, v)))
        {
            continue;
        }
        let Some(loc) = location_of(kb, &id) else {
            continue;
        };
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
