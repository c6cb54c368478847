//! Skills and skillsets (thesis §4.2.1, Definitions 1–2).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// Definition 1: a skill is a capability together with the locations where it can be used.
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
pub struct Skill {
    pub capability: String,
    pub locations: BTreeSet<String>,
}

/// Definition 2: a set of skills in which every capability occurs at most once.
/// Stored as capability → locations, which makes the uniqueness structural.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(transparent)]
pub struct SkillSet(pub BTreeMap<String, BTreeSet<String>>);

impl SkillSet {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a skill, merging locations when the capability is already present
    /// (a composed robot gets the union of its parts' skills, Fig. 79).
    pub fn add(
        &mut self,
        capability: impl Into<String>,
        locations: impl IntoIterator<Item = String>,
    ) {
        self.0
            .entry(capability.into())
            .or_default()
            .extend(locations);
    }

    pub fn locations(&self, capability: &str) -> Option<&BTreeSet<String>> {
        self.0.get(capability)
    }

    pub fn has(&self, capability: &str) -> bool {
        self.0.contains_key(capability)
    }

    pub fn skills(&self) -> impl Iterator<Item = Skill> + '_ {
        self.0.iter().map(|(c, l)| Skill {
            capability: c.clone(),
            locations: l.clone(),
        })
    }

    pub fn capabilities(&self) -> impl Iterator<Item = &str> {
        self.0.keys().map(String::as_str)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}
