//! Dialogue messages (thesis §5.2): what the worker says and what the system answers.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use uuid::Uuid;

/// Published on `skillmesh/dialogue/{session}/user`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct UserUtterance {
    pub text: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lang: Option<String>,
    /// Speech recognizer confidence, when the text came from audio.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub asr_confidence: Option<f64>,
    /// Where the worker of this session is (first utterance opens the session there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worker_location: Option<String>,
    /// Client-chosen id, echoed in the replies it caused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub utterance_id: Option<Uuid>,
}

/// What the system line is for; the console and voice front-ends act on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SystemKind {
    /// Asks for something; the dialogue awaits the worker.
    Question,
    /// "Did you mean ...?" — awaits yes/no.
    Confirm,
    /// Please say it differently.
    Rephrase,
    /// The plan was accepted and submitted.
    Announce,
    /// Progress or speech from a running job.
    Progress,
    /// A job ended well.
    Done,
    /// A job failed or was refused; says why.
    Failure,
    /// Anything else.
    Info,
}

/// Published on `skillmesh/dialogue/{session}/system`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SystemUtterance {
    pub session: String,
    pub text: String,
    pub lang: String,
    pub kind: SystemKind,
    /// True when the dialogue now waits for the worker.
    pub awaiting_input: bool,
    /// The parameter being asked for, when `kind` is `question`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub awaiting_parameter: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub job_id: Option<Uuid>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub utterance_id: Option<Uuid>,
}
