//! Service-level messages: presence details and the KB service's replies.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Reply to `skillmesh/kb/update`: the revision the change set produced. Sent only
/// after the change set is safe on disk.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct UpdateReply {
    pub revision: u64,
}

/// Reply to `skillmesh/kb/reload`: the YAML folder was read again and replaced the
/// running KB (acknowledged changes since start are re-applied on top).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct ReloadReply {
    pub revision: u64,
    pub concepts: usize,
    pub instances: usize,
}

/// What a service tells about itself (`skillmesh/service/{name}/{instance}/info`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ServiceInfo {
    pub name: String,
    pub instance: String,
    pub version: String,
    pub pid: u32,
    /// Service-specific figures (KB revision, NLU model version, jobs...).
    #[serde(default)]
    pub details: serde_json::Map<String, serde_json::Value>,
}
