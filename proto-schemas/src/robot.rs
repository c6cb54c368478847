//! Messages between the planner/executor and robot adapters (thesis §6.3.1, §6.4.2).
//!
//! An adapter serves every robot of one robot type. Per robot it holds the liveliness
//! token `skillmesh/robot/{id}/alive` and answers `check`, `estimate`, `command` and
//! `state` queries; it publishes progress and outcomes on `skillmesh/robot/{id}/outcome`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use uuid::Uuid;

/// One high-level robot action: a skill used at a location with resolved inputs
/// (a robot node of a task after simulation, §4.5.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RobotAction {
    pub skill: String,
    pub location: String,
    /// Resolved inputs of the robot node: `object`, `colour`, `target`, ...; ids are KB ids.
    #[serde(default)]
    pub inputs: BTreeMap<String, serde_json::Value>,
    /// Resolved KB properties of every instance the inputs name, so an adapter can
    /// decide without its own KB copy (weight, finish, size...).
    #[serde(default)]
    pub objects: BTreeMap<String, BTreeMap<String, serde_json::Value>>,
}

/// "Can this robot do this action with these parameters here?" (`.../check`).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
pub struct CheckRequest {
    pub robot: String,
    pub action: RobotAction,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CheckReply {
    pub robot: String,
    pub ok: bool,
    /// Why not, in words a worker can be told ("the housing weighs 180 g, I carry 100 g").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// "How long would these actions take, starting from `from_location`?" (`.../estimate`).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
pub struct EstimateRequest {
    pub robot: String,
    /// Where the robot starts; its current location when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_location: Option<String>,
    pub actions: Vec<RobotAction>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct EstimateReply {
    pub robot: String,
    /// Seconds of robot time, in real (not simulated-speed) seconds.
    pub seconds: f64,
}

/// Every check and estimate a plan needs from one robot, in one round trip
/// (`.../assess`): the planner's questions batched, answered in the same order. Equivalent
/// to one `check` per entry of `checks` and one `estimate` (from the robot's current
/// location) per entry of `estimates`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
pub struct AssessRequest {
    pub robot: String,
    #[serde(default)]
    pub checks: Vec<RobotAction>,
    /// Each entry: the actions of one segment, estimated together.
    #[serde(default)]
    pub estimates: Vec<Vec<RobotAction>>,
}

/// One estimate of an [`AssessReply`]: seconds, or why the robot cannot estimate it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct AssessEstimate {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct AssessReply {
    pub robot: String,
    /// One per requested check, in order.
    pub checks: Vec<CheckReply>,
    /// One per requested estimate, in order.
    pub estimates: Vec<AssessEstimate>,
}

/// A command to execute one action (`.../command`). Idempotent by `command_id`:
/// sending the same id again never executes twice, it returns the command's state.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
pub struct CommandRequest {
    pub command_id: Uuid,
    pub robot: String,
    pub job_id: Uuid,
    pub node_id: String,
    pub action: RobotAction,
}

/// Where a command stands at its adapter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum CommandState {
    /// Accepted, running now.
    Running { progress: f64 },
    /// Finished; `outcome` names the transition to take (`success`, `navigation_error`...).
    Done {
        outcome: String,
        message: Option<String>,
    },
    /// Refused (robot busy with another command, cannot do it, unknown robot).
    Rejected { reason: String },
}

/// Stop a running command (`.../cancel`), e.g. because its job was cancelled. The robot
/// stops as soon as it safely can; the command then ends with outcome `cancelled` (its
/// `Done` event follows on `.../outcome`). Idempotent: the reply is the command's state
/// (`Running` while it stops, or how it already ended).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
pub struct CancelRequest {
    pub robot: String,
    pub command_id: Uuid,
    /// Why, for the robot's log and the command's end message.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CommandReply {
    pub command_id: Uuid,
    pub robot: String,
    /// True when this id was already known and nothing new was started.
    pub duplicate: bool,
    #[serde(flatten)]
    pub state: CommandState,
}

/// Published on `skillmesh/robot/{id}/outcome` while a command runs and when it ends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CommandEvent {
    pub command_id: Uuid,
    pub robot: String,
    pub job_id: Uuid,
    pub node_id: String,
    #[serde(flatten)]
    pub state: CommandState,
}

/// A robot's state (`.../state`, queryable and published on change).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RobotState {
    pub robot: String,
    pub robot_type: String,
    pub location: String,
    pub busy: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current_command: Option<Uuid>,
    /// Commands executed since the adapter started (each id once).
    pub commands_executed: u64,
}

/// Failure injection for tests (`.../inject`): the next `count` commands end with
/// `outcome`, or each command does with `probability`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct InjectFailure {
    pub outcome: String,
    #[serde(default)]
    pub count: u32,
    #[serde(default)]
    pub probability: f64,
    /// Replace the failure plan instead of adding to it; `count: 0, probability: 0` clears.
    #[serde(default)]
    pub replace: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct InjectReply {
    pub robot: String,
    pub pending_failures: u32,
    pub probability: f64,
}

/// The command log of a robot (`.../state` with `?log`), used to prove no command ran twice.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CommandLog {
    pub robot: String,
    pub executed: Vec<Uuid>,
}
