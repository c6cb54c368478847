//! NLU gateway messages (thesis §5.1).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Query on `skillmesh/nlu/parse`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ParseRequest {
    pub text: String,
    /// `en` or `de`; detected when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lang: Option<String>,
    /// Only consider these intents (e.g. `affirm`, `deny`, `cancel` while confirming).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub intents: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ParsedEntity {
    /// The task parameter it fills (role), if one fits.
    pub slot: Option<String>,
    /// Entity type (`housing`, `colour`, `location`...).
    pub entity: String,
    /// KB instance id or list value.
    pub value: String,
    /// The words as said.
    pub text: String,
    /// Character offsets into the request text.
    pub start: usize,
    pub end: usize,
    pub score: f64,
    /// Other values the same words may name ("the EdelGold": A+, B-, B+), best first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub alternatives: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct IntentConfidence {
    pub intent: String,
    pub confidence: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ParseReply {
    pub text: String,
    pub intent: String,
    pub confidence: f64,
    pub language: String,
    pub entities: Vec<ParsedEntity>,
    pub alternatives: Vec<IntentConfidence>,
    pub model_version: u64,
    /// Phrases where a parameter's value stands that name nothing in the KB ("the ceramic
    /// housing"): the dialogue says so instead of picking the nearest known thing.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unknown: Vec<UnknownMention>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct UnknownMention {
    /// The task parameter the phrase would fill.
    pub slot: String,
    /// The words as said.
    pub text: String,
    /// Character offsets into the request text.
    pub start: usize,
    pub end: usize,
}

/// Query on `skillmesh/nlu/export/{format}` (rasa, mix, jsgf).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ExportRequest {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lang: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ExportReply {
    pub format: String,
    pub lang: String,
    pub content: String,
    pub model_version: u64,
}

/// Published on `skillmesh/nlu/model` after every (re)training.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ModelEvent {
    pub version: u64,
    pub kb_revision: u64,
    pub sentences: usize,
    pub intents: usize,
    pub train_ms: f64,
}
