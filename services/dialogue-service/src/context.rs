//! The dialogue's view of the world: the KB mirror and the callable tasks.

use serde_json::Value;
use skillmesh_dialogue::{DialogueContext, Lang, TaskSpec};
use skillmesh_ontology::KnowledgeBase;
use std::collections::BTreeMap;
use std::sync::Arc;

pub struct KbContext {
    pub kb: Arc<KnowledgeBase>,
    pub tasks: Arc<BTreeMap<String, TaskSpec>>,
}

impl DialogueContext for KbContext {
    fn task(&self, id: &str) -> Option<TaskSpec> {
        self.tasks.get(id).cloned()
    }
    fn own_properties(&self, id: &str) -> Vec<String> {
        self.kb
            .instance(id)
            .map(|i| i.properties.keys().cloned().collect())
            .unwrap_or_default()
    }
    fn callable_tasks(&self) -> Vec<String> {
        self.tasks.keys().cloned().collect()
    }
    /// Instances: their display label. Concepts: their first label in the language (else
    /// English), so "the finished watch" names `FinishedWristwatch`; a concept without labels
    /// has none (the dialogue then words its id itself).
    fn label(&self, id: &str, lang: Lang) -> Option<String> {
        if self.kb.instance(id).is_some() {
            return Some(self.kb.display_label(id, lang.code()));
        }
        let concept = self.kb.concept(id)?;
        concept
            .labels
            .get(lang.code())
            .or_else(|| concept.labels.get("en"))
            .and_then(|l| l.first().cloned())
    }
    fn is_instance(&self, id: &str) -> bool {
        self.kb.instance(id).is_some()
    }
    fn is_concept(&self, name: &str) -> bool {
        self.kb.concept(name).is_some() || self.kb.is_builtin(name)
    }
    fn isa(&self, id: &str, concept: &str) -> bool {
        self.kb.isa(id, concept)
    }
    fn concepts_of(&self, id: &str) -> Vec<String> {
        self.kb
            .instance(id)
            .map(|i| i.concepts.clone())
            .unwrap_or_default()
    }
    fn instances_of(&self, concept: &str) -> Vec<String> {
        self.kb.instances_of(concept)
    }
    fn property(&self, id: &str, name: &str) -> Option<Value> {
        self.kb
            .value(id, name)
            .ok()
            .filter(|v| !v.is_null())
            .cloned()
    }
}

/// The callable tasks of a library as the dialogue sees them.
pub fn task_specs(lib: &skillmesh_taskmodel::TaskLibrary) -> BTreeMap<String, TaskSpec> {
    lib.tasks
        .values()
        .filter(|t| t.callable)
        .map(|t| {
            (
                t.id.clone(),
                TaskSpec {
                    id: t.id.clone(),
                    description: t.description.trim().to_string(),
                    parameters: t.parameters.clone(),
                    phrases: Default::default(),
                },
            )
        })
        .collect()
}
