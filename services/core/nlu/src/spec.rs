//! The corpus specification: what the engine is trained from (intents with sentence templates
//! per language, slots with the values that may fill them). A glue layer builds it from the task
//! models (entry-node parameters and annotated sentences) and the knowledge base (instances that
//! satisfy each parameter's concept constraints, with labels and synonyms; closed lists).

use std::collections::{BTreeMap, BTreeSet};

use serde::{Deserialize, Serialize};

use crate::lang::Lang;
use crate::template::{self, Template, TemplateError};

/// Built-in entity type for numbers ("two screws", "zwei"); a slot of this type needs no values.
pub const NUMBER_ENTITY: &str = "number";
/// Entity type the engine gives deictic references ("it", "my current workpiece").
pub const REFERENCE_ENTITY: &str = "reference";
/// Reference value: the object last interacted with ("it", "es", "that one").
pub const REF_IT: &str = "@it";
/// Reference value: the worker's current workpiece ("my current workpiece", "das Werkstück").
pub const REF_WORKPIECE: &str = "@workpiece";

/// Names the engine reserves for its built-in intents.
pub const BUILTIN_INTENTS: [&str; 4] = ["affirm", "deny", "cancel", "none"];

/// Everything the NLU is trained from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CorpusSpec {
    pub intents: Vec<IntentSpec>,
    /// Seed for sampling sentences (deterministic generation).
    #[serde(default)]
    pub seed: Option<u64>,
}

/// One intent = one callable task.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IntentSpec {
    pub name: String,
    /// Templates per language (see [`crate::template`]).
    pub templates: BTreeMap<Lang, Vec<String>>,
    #[serde(default)]
    pub slots: Vec<SlotSpec>,
}

/// One task parameter.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SlotSpec {
    pub name: String,
    /// Entity type name (e.g. `housing`, `colour`, `location`, or `number`).
    pub entity: String,
    #[serde(default)]
    pub values: Vec<EntityValue>,
    /// Whether a deictic reference ("it", "my current workpiece") may fill this slot; the
    /// dialogue grounds `@it` / `@workpiece` from its discourse memory (thesis §5.2.5).
    #[serde(default)]
    pub references: bool,
}

/// One value of an entity: a KB instance id or a list value, with what people call it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EntityValue {
    pub id: String,
    #[serde(default)]
    pub synonyms: BTreeMap<Lang, Vec<String>>,
    /// A kind of thing (a concept: "a housing") rather than one thing. A word the model does
    /// not know right before a kind ("the ceramic housing") makes the phrase unknown.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub kind: bool,
}

/// A problem in a corpus spec, naming where it is.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpecError {
    #[error("intent #{index}: empty intent name")]
    EmptyIntentName { index: usize },
    #[error("intent '{0}' is defined twice")]
    DuplicateIntent(String),
    #[error("intent '{0}' is a built-in intent name")]
    ReservedIntent(String),
    #[error("intent '{intent}': has no templates")]
    NoTemplates { intent: String },
    #[error("intent '{intent}', {lang} template #{index} \"{text}\": {error}")]
    Template {
        intent: String,
        lang: Lang,
        index: usize,
        text: String,
        error: TemplateError,
    },
    #[error("intent '{intent}', {lang} template #{index} \"{text}\": slot '{slot}' is not declared in slots")]
    UndeclaredSlot {
        intent: String,
        lang: Lang,
        index: usize,
        text: String,
        slot: String,
    },
    #[error("intent '{intent}': slot '{slot}' is declared twice")]
    DuplicateSlot { intent: String, slot: String },
    #[error("intent '{intent}', slot '{slot}': empty entity type")]
    EmptyEntity { intent: String, slot: String },
    #[error("intent '{intent}', slot '{slot}': no values (and not a '{NUMBER_ENTITY}' slot)")]
    NoValues { intent: String, slot: String },
    #[error("intent '{intent}', slot '{slot}', value #{index}: empty id")]
    EmptyValueId {
        intent: String,
        slot: String,
        index: usize,
    },
    #[error("intent '{intent}', slot '{slot}', value '{value}': no synonyms")]
    NoSynonyms {
        intent: String,
        slot: String,
        value: String,
    },
}

/// A spec whose templates have been parsed and checked.
#[derive(Clone, Debug)]
pub struct CheckedSpec<'a> {
    pub spec: &'a CorpusSpec,
    /// Parsed templates per intent index and language.
    pub templates: Vec<BTreeMap<Lang, Vec<Template>>>,
}

impl CorpusSpec {
    /// Parses from YAML (fixtures, files written by the glue layer).
    pub fn from_yaml(src: &str) -> Result<CorpusSpec, serde_yaml::Error> {
        serde_yaml::from_str(src)
    }

    /// Checks names, slots and templates; returns the parsed templates.
    pub fn check(&self) -> Result<CheckedSpec<'_>, SpecError> {
        let mut names = BTreeSet::new();
        let mut templates = vec![];
        for (index, intent) in self.intents.iter().enumerate() {
            if intent.name.trim().is_empty() {
                return Err(SpecError::EmptyIntentName { index });
            }
            if BUILTIN_INTENTS.contains(&intent.name.as_str()) {
                return Err(SpecError::ReservedIntent(intent.name.clone()));
            }
            if !names.insert(intent.name.as_str()) {
                return Err(SpecError::DuplicateIntent(intent.name.clone()));
            }
            let mut slot_names = BTreeSet::new();
            for slot in &intent.slots {
                let e =
                    |f: fn(String, String) -> SpecError| f(intent.name.clone(), slot.name.clone());
                if !slot_names.insert(slot.name.as_str()) {
                    return Err(e(|intent, slot| SpecError::DuplicateSlot { intent, slot }));
                }
                if slot.entity.trim().is_empty() {
                    return Err(e(|intent, slot| SpecError::EmptyEntity { intent, slot }));
                }
                if slot.values.is_empty() && slot.entity != NUMBER_ENTITY {
                    return Err(e(|intent, slot| SpecError::NoValues { intent, slot }));
                }
                for (vi, v) in slot.values.iter().enumerate() {
                    if v.id.trim().is_empty() {
                        return Err(SpecError::EmptyValueId {
                            intent: intent.name.clone(),
                            slot: slot.name.clone(),
                            index: vi,
                        });
                    }
                    if v.synonyms
                        .values()
                        .all(|s| s.iter().all(|x| x.trim().is_empty()))
                    {
                        return Err(SpecError::NoSynonyms {
                            intent: intent.name.clone(),
                            slot: slot.name.clone(),
                            value: v.id.clone(),
                        });
                    }
                }
            }
            if intent.templates.values().all(|t| t.is_empty()) {
                return Err(SpecError::NoTemplates {
                    intent: intent.name.clone(),
                });
            }
            let mut per_lang = BTreeMap::new();
            for (&lang, srcs) in &intent.templates {
                let mut parsed = vec![];
                for (ti, src) in srcs.iter().enumerate() {
                    let t = template::parse(src).map_err(|error| SpecError::Template {
                        intent: intent.name.clone(),
                        lang,
                        index: ti,
                        text: src.clone(),
                        error,
                    })?;
                    for s in t.slots() {
                        if !slot_names.contains(s.as_str()) {
                            return Err(SpecError::UndeclaredSlot {
                                intent: intent.name.clone(),
                                lang,
                                index: ti,
                                text: src.clone(),
                                slot: s,
                            });
                        }
                    }
                    parsed.push(t);
                }
                per_lang.insert(lang, parsed);
            }
            templates.push(per_lang);
        }
        Ok(CheckedSpec {
            spec: self,
            templates,
        })
    }
}

impl IntentSpec {
    pub fn slot(&self, name: &str) -> Option<&SlotSpec> {
        self.slots.iter().find(|s| s.name == name)
    }
}

impl EntityValue {
    /// Synonyms in `lang`, falling back to all synonyms when the language has none.
    pub fn synonyms_for(&self, lang: Lang) -> Vec<&str> {
        let own: Vec<&str> = self
            .synonyms
            .get(&lang)
            .map(|v| {
                v.iter()
                    .map(|s| s.as_str())
                    .filter(|s| !s.trim().is_empty())
                    .collect()
            })
            .unwrap_or_default();
        if !own.is_empty() {
            return own;
        }
        self.synonyms
            .values()
            .flatten()
            .map(|s| s.as_str())
            .filter(|s| !s.trim().is_empty())
            .collect()
    }
}

/// The plain words of sentence templates, normalised (every alternative, slots left out);
/// a template that does not parse contributes nothing (`check` reports it).
pub fn template_words<'a>(templates: impl IntoIterator<Item = &'a str>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for src in templates {
        if let Ok(t) = crate::template::parse(src) {
            for w in t.words() {
                out.extend(crate::text::tokenize(w).into_iter().map(|t| t.norm));
            }
        }
    }
    out
}
