//! Execution-queue messages (thesis §6.4): submit a plan, follow its job.

use crate::planner::Plan;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use uuid::Uuid;

/// Query on `skillmesh/executor/submit`; answered only after the job is journaled.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
pub struct SubmitRequest {
    pub plan: Plan,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SubmitReply {
    pub job_id: Uuid,
}

/// State of one node of a running task (Fig. 105).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NodeState {
    Waiting,
    Running,
    Finished,
    Failed,
    Disabled,
    Paused,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum JobState {
    Queued,
    Running,
    Paused,
    /// Re-planning the rest after a robot failed or the world changed.
    Replanning,
    Succeeded,
    Failed,
    Cancelled,
    /// An exception node was reached; handed to a person / external handler (§6.4.3).
    Exception,
}

impl JobState {
    pub fn is_final(self) -> bool {
        matches!(
            self,
            JobState::Succeeded | JobState::Failed | JobState::Cancelled | JobState::Exception
        )
    }
}

/// Published on `skillmesh/executor/events/{job}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct JobEvent {
    pub job_id: Uuid,
    /// Increases by one per event of this job, so a follower sees gaps.
    pub seq: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub session: Option<String>,
    #[serde(flatten)]
    pub kind: JobEventKind,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", tag = "event")]
pub enum JobEventKind {
    Node {
        node_id: String,
        state: NodeState,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        skill: Option<String>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        outcome: Option<String>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        command_id: Option<Uuid>,
    },
    Job {
        state: JobState,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reason: Option<String>,
    },
    /// A user-interaction node: speech for the worker.
    Say {
        text: String,
    },
    Log {
        text: String,
    },
}

/// Published on `skillmesh/executor/exceptions` for a transfer-of-control handler.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct JobException {
    pub job_id: Uuid,
    pub node_id: String,
    pub message: String,
    #[serde(default)]
    pub context: BTreeMap<String, serde_json::Value>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct NodeStatus {
    pub node_id: String,
    pub state: NodeState,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skill: Option<String>,
}

/// A job as `skillmesh job ID` shows it (`skillmesh/executor/job/{id}`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct JobView {
    pub job_id: Uuid,
    pub call: String,
    pub state: JobState,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub session: Option<String>,
    pub robots: Vec<String>,
    pub nodes: Vec<NodeStatus>,
    pub replans: u32,
    pub created_ms: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finished_ms: Option<u64>,
}

/// Reply on `skillmesh/executor/jobs`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct JobList {
    pub jobs: Vec<JobView>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ControlAction {
    Pause,
    Resume,
    Cancel,
}

/// Query on `skillmesh/executor/control`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct JobControl {
    pub job_id: Uuid,
    pub action: ControlAction,
}

/// Reply on `skillmesh/executor/queue`: work already queued per robot, for the planner's cost.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct QueueReply {
    pub queued_s: BTreeMap<String, f64>,
    /// Plans submitted as jobs in the last minute (finished ones included): their work is
    /// in `queued_s` (or done), so the planner stops counting it as promised.
    #[serde(default)]
    pub plans: Vec<Uuid>,
}
