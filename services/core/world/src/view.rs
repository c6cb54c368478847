//! The task model's read interface over the ontology's knowledge base.

use serde_json::Value;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::kb::Change;
use skillmesh_taskmodel::{Effect, KbView};

/// A skill's effects as KB changes (1:1).
pub fn effects_to_changes(effects: &[Effect]) -> Vec<Change> {
    effects
        .iter()
        .map(|e| match e {
            Effect::SetProperty {
                instance,
                property,
                value,
            } => Change::SetProperty {
                id: instance.clone(),
                property: property.clone(),
                value: value.clone(),
            },
            Effect::AddConcept { instance, concept } => Change::AddConcepts {
                id: instance.clone(),
                concepts: vec![concept.clone()],
            },
            Effect::RemoveConcept { instance, concept } => Change::RemoveConcepts {
                id: instance.clone(),
                concepts: vec![concept.clone()],
            },
        })
        .collect()
}

/// Adapts a [`KnowledgeBase`] to [`KbView`].
pub struct OntologyView<'a>(pub &'a KnowledgeBase);

impl KbView for OntologyView<'_> {
    fn concept_exists(&self, concept: &str) -> bool {
        self.0.concept(concept).is_some() || self.0.is_builtin(concept)
    }
    fn instance_exists(&self, id: &str) -> bool {
        self.0.instance(id).is_some()
    }
    fn isa(&self, id: &str, concept: &str) -> bool {
        self.0.isa(id, concept)
    }
    fn property(&self, id: &str, path: &str) -> Option<Value> {
        self.0
            .value(id, path)
            .ok()
            .filter(|v| !v.is_null())
            .cloned()
    }
    fn instances_of(&self, concept: &str) -> Vec<String> {
        self.0.instances_of(concept)
    }
    fn label(&self, id: &str, lang: &str) -> Option<String> {
        self.0.instance(id)?;
        Some(self.0.display_label(id, lang))
    }
    fn distance(&self, from: &str, to: &str) -> Option<f64> {
        self.0.distance(from, to)
    }
    fn fits(&self, a: &str, b: &str) -> Option<bool> {
        self.0.fits(a, b).ok()
    }
}

/// The resolved properties of every instance an action's inputs name, so an adapter can
/// check the action without a KB of its own (weight, finish, size...).
pub fn action_objects(
    kb: &KnowledgeBase,
    inputs: &std::collections::BTreeMap<String, Value>,
) -> std::collections::BTreeMap<String, std::collections::BTreeMap<String, Value>> {
    let mut out = std::collections::BTreeMap::new();
    let mut ids: Vec<&str> = Vec::new();
    for v in inputs.values() {
        match v {
            Value::String(s) => ids.push(s),
            Value::Array(items) => ids.extend(items.iter().filter_map(|i| i.as_str())),
            _ => {}
        }
    }
    for id in ids {
        if let Ok(props) = kb.properties(id) {
            let mut m: std::collections::BTreeMap<String, Value> = props
                .iter()
                .filter(|p| !p.value.is_null())
                .map(|p| (p.name.clone(), p.value.clone()))
                .collect();
            m.insert(
                "concepts".into(),
                Value::from(
                    kb.ancestors(id)
                        .map(|a| a.iter().cloned().collect::<Vec<_>>())
                        .unwrap_or_default(),
                ),
            );
            out.insert(id.to_string(), m);
        }
    }
    out
}
