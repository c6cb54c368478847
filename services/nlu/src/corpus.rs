//! Training data is generated, never hand-listed (§5.1.2): each callable task's templates
//! per language, expanded with the values its parameters accept — KB instances that
//! satisfy the parameter's concepts, with their labels and synonyms; closed lists.

use skillmesh_nlu_engine::spec::NUMBER_ENTITY;
use skillmesh_nlu_engine::{CorpusSpec, EntityValue, IntentSpec, Lang, SlotSpec};
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::task::{ParamKind, ParameterDef};
use skillmesh_taskmodel::TaskLibrary;
use std::collections::BTreeMap;

/// What people call an instance, per language: its labels and synonyms; an instance
/// without labels is called by its id with spaces.
fn synonyms(kb: &KnowledgeBase, id: &str) -> BTreeMap<Lang, Vec<String>> {
    let mut out = BTreeMap::new();
    let labels = kb.labels(id).cloned().unwrap_or_default();
    for lang in Lang::ALL {
        let mut names: Vec<String> = labels.get(lang.code()).cloned().unwrap_or_default();
        if names.is_empty() {
            names.push(id.replace('_', " "));
        }
        out.insert(lang, names);
    }
    out
}

/// The entity type of a parameter: what kind of thing fills it.
fn entity_type(p: &ParameterDef) -> String {
    match p.kind {
        ParamKind::Instance if !p.concepts.is_empty() => p.concepts.join("+"),
        ParamKind::Instance => "instance".into(),
        ParamKind::Location => "location".into(),
        ParamKind::Choice => p.name.clone(),
        ParamKind::Number => NUMBER_ENTITY.into(),
        ParamKind::Text | ParamKind::Boolean => p.name.clone(),
    }
}

fn values(kb: &KnowledgeBase, p: &ParameterDef) -> Vec<EntityValue> {
    let ids: Vec<String> = match p.kind {
        ParamKind::Instance => {
            let ids = match p.concepts.first() {
                Some(first) => kb.instances_of(first),
                None => kb.instance_ids().map(str::to_string).collect(),
            };
            let strict: Vec<String> = ids
                .iter()
                .filter(|id| p.concepts.iter().all(|c| kb.isa(id, c)))
                .cloned()
                .collect();
            if strict.is_empty() {
                // Nothing satisfies every constraint yet (no finished watch exists before the
                // worker builds one): recognize what the worker may mean anyway, and let the
                // dialogue and the planner explain why it does not fit.
                ids
            } else {
                strict
            }
        }
        ParamKind::Location => {
            let mut ids = kb.locations();
            ids.retain(|id| p.concepts.iter().all(|c| kb.isa(id, c)));
            ids
        }
        ParamKind::Choice => p.values.clone(),
        _ => vec![],
    };
    ids.into_iter()
        .map(|id| EntityValue {
            synonyms: synonyms(kb, &id),
            id,
        })
        .collect()
}

/// The corpus spec of every callable task of `lib`, with values from `kb`.
pub fn corpus_spec(lib: &TaskLibrary, kb: &KnowledgeBase) -> CorpusSpec {
    let mut intents = Vec::new();
    for task in lib.tasks.values().filter(|t| t.callable) {
        let mut templates = BTreeMap::new();
        for (lang, ts) in &task.templates {
            if let Ok(l) = lang.parse::<Lang>() {
                templates.insert(l, ts.clone());
            }
        }
        if templates.is_empty() {
            continue;
        }
        let slots: Vec<SlotSpec> = task
            .parameters
            .iter()
            .filter(|p| !matches!(p.kind, ParamKind::Text | ParamKind::Boolean))
            .map(|p| SlotSpec {
                name: p.name.clone(),
                entity: entity_type(p),
                values: values(kb, p),
                references: matches!(p.kind, ParamKind::Instance),
            })
            .filter(|s| s.entity == NUMBER_ENTITY || !s.values.is_empty())
            .collect();
        // A template naming a slot without values (nothing in the KB fits yet) cannot be
        // expanded; leave it out until the KB has such instances.
        for ts in templates.values_mut() {
            ts.retain(|t| match skillmesh_nlu_engine::template::parse(t) {
                Ok(parsed) => parsed
                    .slots()
                    .iter()
                    .all(|n| slots.iter().any(|s| &s.name == n)),
                Err(_) => false,
            });
        }
        templates.retain(|_, ts| !ts.is_empty());
        if templates.is_empty() {
            continue;
        }
        intents.push(IntentSpec {
            name: task.id.clone(),
            templates,
            slots,
        });
    }
    CorpusSpec {
        intents,
        seed: Some(7),
    }
}
