//! Training data is generated, never hand-listed (§5.1.2): each callable task's templates
//! per language, expanded with the values its parameters accept — KB instances that
//! satisfy the parameter's concepts, with their labels and synonyms; the labelled kinds
//! (concepts) of such instances ("a ball", "the finished watch"); closed lists.

use skillmesh_nlu::spec::NUMBER_ENTITY;
use skillmesh_nlu::text::tokenize;
use skillmesh_nlu::{CorpusSpec, EntityValue, IntentSpec, Lang, SlotSpec};
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::task::{ParamKind, ParameterDef};
use skillmesh_taskmodel::TaskLibrary;
use std::collections::{BTreeMap, BTreeSet};

/// How many labels of an instance's kind are combined with its own labels
/// ("SilverLine C2 housing", "das Precise Clock A3 Uhrwerk").
const KIND_LABELS: usize = 2;

/// The value id under which a concept is recognised: snake case of its name
/// (`FinishedWristwatch` → `finished_wristwatch`, `Ball` → `ball`); the dialogue maps it
/// back to the concept and picks a fitting instance (thesis §5.2.5).
pub fn concept_value_id(concept: &str) -> String {
    let mut out = String::new();
    for (i, c) in concept.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// Words the task templates use as phrasing ("screws" in "hand me the right screws"): a kind
/// named only by such words would mask the very words that tell the intents apart.
pub fn template_words(lib: &TaskLibrary) -> BTreeSet<String> {
    skillmesh_nlu::spec::template_words(
        lib.tasks
            .values()
            .filter(|t| t.callable)
            .flat_map(|t| t.templates.values().flatten())
            .map(String::as_str),
    )
}

fn is_phrasing(words: &BTreeSet<String>, label: &str) -> bool {
    tokenize(label).iter().all(|t| words.contains(&t.norm))
}

/// Labels per language of a concept, without those made only of template phrasing.
fn concept_labels(
    kb: &KnowledgeBase,
    concept: &str,
    words: &BTreeSet<String>,
) -> BTreeMap<Lang, Vec<String>> {
    let mut out = BTreeMap::new();
    let Some(def) = kb.concept(concept) else {
        return out;
    };
    for lang in Lang::ALL {
        let names: Vec<String> = def
            .labels
            .get(lang.code())
            .into_iter()
            .flatten()
            .filter(|l| !is_phrasing(words, l))
            .cloned()
            .collect();
        if !names.is_empty() {
            out.insert(lang, names);
        }
    }
    out
}

/// What people call an instance, per language: its labels and synonyms — for things
/// (`with_kind`), also followed by (or, in German, preceded by) the name of their kind
/// ("SilverLine C2 housing", "das Deckglas Crystalclear 40mm"), which colours and places do
/// not need; an instance without labels is called by its id with spaces.
fn synonyms(kb: &KnowledgeBase, id: &str, with_kind: bool) -> BTreeMap<Lang, Vec<String>> {
    let mut out = BTreeMap::new();
    let labels = kb.labels(id).cloned().unwrap_or_default();
    let kinds: Vec<&str> = kb
        .instance(id)
        .map(|d| d.concepts.iter().map(String::as_str).collect())
        .unwrap_or_default();
    let mut kind_names: BTreeMap<Lang, Vec<String>> = BTreeMap::new();
    // The instance's own concepts and their labelled ancestors, most specific first.
    let mut seen = BTreeSet::new();
    let mut queue: Vec<String> = kinds.iter().map(|s| s.to_string()).collect();
    while let Some(c) = queue.first().cloned() {
        queue.remove(0);
        if !seen.insert(c.clone()) {
            continue;
        }
        if let Some(def) = kb.concept(&c) {
            let mut labelled = false;
            for lang in Lang::ALL {
                if let Some(ls) = def.labels.get(lang.code()) {
                    labelled |= !ls.is_empty();
                    kind_names
                        .entry(lang)
                        .or_default()
                        .extend(ls.iter().take(KIND_LABELS).cloned());
                }
            }
            if !labelled {
                queue.extend(def.parents.iter().cloned());
            }
        }
    }
    for lang in Lang::ALL {
        let mut names: Vec<String> = labels.get(lang.code()).cloned().unwrap_or_default();
        if names.is_empty() {
            names.push(id.replace('_', " "));
        }
        let own = names.clone();
        let kinds = if with_kind {
            kind_names.get(&lang).cloned().unwrap_or_default()
        } else {
            vec![]
        };
        for name in &own {
            let lower = name.to_lowercase();
            for k in &kinds {
                if lower.contains(&k.to_lowercase()) {
                    continue;
                }
                names.push(format!("{name} {k}"));
                if lang == Lang::De {
                    names.push(format!("{k} {name}"));
                }
            }
        }
        let mut uniq = BTreeSet::new();
        names.retain(|n| uniq.insert(n.to_lowercase()));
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

/// Labelled concepts every instance of which satisfies the parameter ("ball" for a
/// GraspableEntity, "finished watch" for a FinishedWristwatch), as values.
fn kind_values(kb: &KnowledgeBase, p: &ParameterDef, words: &BTreeSet<String>) -> Vec<EntityValue> {
    kb.concept_names()
        .filter(|c| !kb.is_builtin(c))
        .filter(|c| p.concepts.iter().all(|pc| kb.isa(c, pc)))
        .filter_map(|c| {
            let synonyms = concept_labels(kb, c, words);
            (!synonyms.is_empty()).then(|| EntityValue {
                id: concept_value_id(c),
                synonyms,
                kind: true,
            })
        })
        .collect()
}

fn values(kb: &KnowledgeBase, p: &ParameterDef, words: &BTreeSet<String>) -> Vec<EntityValue> {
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
    let mut out: Vec<EntityValue> = ids
        .into_iter()
        .map(|id| EntityValue {
            synonyms: synonyms(kb, &id, p.kind == ParamKind::Instance),
            id,
            kind: false,
        })
        .collect();
    if p.kind == ParamKind::Instance {
        let have: BTreeSet<String> = out.iter().map(|v| v.id.clone()).collect();
        out.extend(
            kind_values(kb, p, words)
                .into_iter()
                .filter(|v| !have.contains(&v.id)),
        );
    }
    out
}

/// The corpus spec of every callable task of `lib`, with values from `kb`.
pub fn corpus_spec(lib: &TaskLibrary, kb: &KnowledgeBase) -> CorpusSpec {
    corpus_spec_with(lib, &template_words(lib), kb)
}

/// [`corpus_spec`] with the library's [`template_words`] computed beforehand (they follow
/// from the library alone; a service that re-derives the spec on every KB change keeps them).
pub fn corpus_spec_with(
    lib: &TaskLibrary,
    words: &BTreeSet<String>,
    kb: &KnowledgeBase,
) -> CorpusSpec {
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
                values: values(kb, p, words),
                references: matches!(p.kind, ParamKind::Instance),
            })
            .filter(|s| s.entity == NUMBER_ENTITY || !s.values.is_empty())
            .collect();
        // A template naming a slot without values (nothing in the KB fits yet) cannot be
        // expanded; leave it out until the KB has such instances.
        for ts in templates.values_mut() {
            ts.retain(|t| match skillmesh_nlu::template::parse(t) {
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

#[cfg(test)]
mod tests {
    use super::concept_value_id;

    #[test]
    fn concept_value_ids_are_snake_case() {
        assert_eq!(
            concept_value_id("FinishedWristwatch"),
            "finished_wristwatch"
        );
        assert_eq!(concept_value_id("Ball"), "ball");
    }
}
