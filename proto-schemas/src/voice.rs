//! Voice service messages (thesis §5.2.2): audio in, a transcript with a confidence out.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use uuid::Uuid;

/// Audio to recognize: WAV bytes (base64) or a path the service can read.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RecognizeRequest {
    /// WAV file content, base64 (standard alphabet).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wav_base64: Option<String>,
    /// A WAV file on the service's host.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// The dialogue session: recognition is narrowed to the parameter it awaits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub session: Option<String>,
    /// Hand an accepted transcript to `session` as a `UserUtterance` (push-to-talk boxes).
    #[serde(default)]
    pub dispatch: bool,
    /// Listen only for this parameter's values (overrides what the session awaits).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameter: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lang: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worker_location: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub utterance_id: Option<Uuid>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RecognizeReply {
    /// Best grammar sentence; empty when rejected as off-command.
    pub text: String,
    pub confidence: f64,
    pub accepted: bool,
    /// `command` or `parameter:NAME`.
    pub search: String,
    pub decode_ms: f64,
    pub audio_seconds: f64,
    /// NLU model version whose grammar was used.
    pub grammar_version: u64,
    /// The transcript was published to the session.
    pub dispatched: bool,
}
