//! The schema-version envelope and structured error replies shared by every message.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Version of the wire protocol. Bumped on every incompatible change of any message.
pub const SCHEMA_VERSION: u32 = 1;

fn current_version() -> u32 {
    SCHEMA_VERSION
}

/// Every payload on the bus is `{"v": <schema version>, ...message fields}`.
///
/// A missing `v` is read as the current version so that hand-typed payloads
/// (`z_get -p '{"id": "x"}'`) work; a newer version than ours is refused by the
/// bus helpers with a structured error instead of being half-understood.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
pub struct Envelope<T> {
    #[serde(default = "current_version")]
    pub v: u32,
    #[serde(flatten)]
    pub body: T,
}

impl<T> Envelope<T> {
    pub fn new(body: T) -> Self {
        Self {
            v: SCHEMA_VERSION,
            body,
        }
    }
}

/// Machine-readable class of an error reply.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ErrorCode {
    /// The payload is not valid JSON or not the expected message.
    BadRequest,
    /// The payload is well-formed but violates a rule (wrong type, unknown concept, ...).
    Invalid,
    /// The named id, concept, job or robot does not exist.
    NotFound,
    /// The state moved on (e.g. expected KB revision differs).
    Conflict,
    /// The request was understood and refused on purpose (e.g. a planner refusal).
    Refused,
    /// A service the request depends on did not answer.
    Unavailable,
    /// The message's schema version is newer than this service understands.
    UnsupportedVersion,
    /// A bug or an unexpected condition in the service.
    Internal,
}

/// Structured error reply: what went wrong, and where (field or key).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ErrorReply {
    pub code: ErrorCode,
    pub message: String,
    /// The offending field of the request, as a JSON path (`changes[2].value`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// The key expression the request was sent to.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
    /// Further machine-readable detail (e.g. every load error of a KB reload).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub details: Vec<String>,
}

impl ErrorReply {
    pub fn new(code: ErrorCode, message: impl Into<String>) -> Self {
        Self {
            code,
            message: message.into(),
            field: None,
            key: None,
            details: Vec::new(),
        }
    }
    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }
    pub fn with_key(mut self, key: impl Into<String>) -> Self {
        self.key = Some(key.into());
        self
    }
    pub fn with_details(mut self, details: Vec<String>) -> Self {
        self.details = details;
        self
    }
    pub fn bad_request(message: impl Into<String>) -> Self {
        Self::new(ErrorCode::BadRequest, message)
    }
    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(ErrorCode::Invalid, message)
    }
    pub fn not_found(message: impl Into<String>) -> Self {
        Self::new(ErrorCode::NotFound, message)
    }
    pub fn internal(message: impl Into<String>) -> Self {
        Self::new(ErrorCode::Internal, message)
    }
}

impl std::fmt::Display for ErrorReply {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}: {}", self.code, self.message)?;
        if let Some(field) = &self.field {
            write!(f, " (field `{field}`)")?;
        }
        for d in &self.details {
            write!(f, "\n  {d}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ErrorReply {}

/// An empty request body, for queries whose key says everything (`kb/instance/{id}`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
pub struct Empty {}
