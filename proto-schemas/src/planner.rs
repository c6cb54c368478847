//! Planner messages (thesis §6.1–6.3): a task call in, a plan or a reasoned refusal out.

use crate::call::TaskCall;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use uuid::Uuid;

/// Query on `skillmesh/planner/plan`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
pub struct PlanRequest {
    pub call: TaskCall,
    /// Robots not to use (e.g. one that just failed; re-planning the rest of a job).
    #[serde(default)]
    pub exclude_robots: Vec<String>,
    /// Enumerate every combination (the thesis's reference method) instead of the search.
    #[serde(default)]
    pub exhaustive: bool,
    /// The plan will be submitted right away: count its work as the robots' queued work
    /// until the executor's queue shows it (a dry `skillmesh plan` leaves this off).
    #[serde(default)]
    pub reserve: bool,
    /// List every combination's candidate collections and rejections in the plan
    /// (`requirements`, `candidates`, `rejected`); a dialogue that only submits the plan
    /// turns this off, which is much faster for tasks with many combinations.
    #[serde(default = "yes")]
    pub explain: bool,
}

fn yes() -> bool {
    true
}

/// Life-cycle stage at which a task call was refused (Fig. 65).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    Initialize,
    Generate,
    Simulate,
    Requirements,
    Match,
    Check,
    Assign,
}

/// A refusal the dialogue can say and act on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Refusal {
    pub stage: Stage,
    /// Machine-readable cause: `wrong_type`, `not_found`, `not_at_location`, `no_robot`, ...
    pub cause: String,
    /// One sentence for the worker, in English ("The EdelGold B- is not in the storage, it is at the workbench.").
    pub message: String,
    /// The same sentence per language where the planner can say it (`de`).
    #[serde(default)]
    pub messages: BTreeMap<String, String>,
    /// The parameter at fault, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameter: Option<String>,
    /// Data to act on (e.g. `{"object": "edelgold_b_minus", "expected": "storage", "actual": "workbench"}`).
    #[serde(default)]
    pub data: serde_json::Map<String, serde_json::Value>,
}

/// One robot action of the chosen plan, in execution order (as simulated).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PlannedAction {
    pub node_id: String,
    pub robot: String,
    pub skill: String,
    pub location: String,
    #[serde(default)]
    pub inputs: BTreeMap<String, serde_json::Value>,
    pub estimate_s: f64,
}

/// Cost of one robot of the chosen collection (§6.3.2): runtime × value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RobotCost {
    pub robot: String,
    pub value: f64,
    /// The value's components (skills, unique_skills, frequent_skills, location).
    pub value_parts: BTreeMap<String, f64>,
    pub runtime_s: f64,
    pub queued_s: f64,
    pub cost: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CostBreakdown {
    pub total: f64,
    pub robots: Vec<RobotCost>,
}

/// One task-requirement combination: the alternative chosen at every skill selector and
/// turnover, and its task requirement (robot requirements as text, Def. 7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RequirementCombination {
    pub label: String,
    pub choices: BTreeMap<String, String>,
    pub robot_requirements: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CandidateSet {
    pub combination: String,
    /// Robot collections (robot-id lists) satisfying the combination (Def. 9).
    pub collections: Vec<Vec<String>>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Rejection {
    pub candidate: Vec<String>,
    pub combination: String,
    pub stage: Stage,
    pub reason: String,
}

/// The chosen assignment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Chosen {
    pub combination: String,
    pub robots: Vec<String>,
    /// Robot node id (in the unfolded graph) → robot id.
    pub assignment: BTreeMap<String, String>,
    /// Free variables (e.g. `location_B`) → location.
    pub bindings: BTreeMap<String, String>,
    pub cost: CostBreakdown,
}

/// A plan: everything the executor needs to run the task and the dialogue needs to
/// announce it, plus the explanation of how it was found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Plan {
    pub plan_id: Uuid,
    pub call: TaskCall,
    /// The arguments after initialization (defaults filled in, references resolved).
    pub args: BTreeMap<String, serde_json::Value>,
    /// The unfolded execution graph (a `skillmesh-taskmodel` TaskGraph, skills included);
    /// robots are attached through `chosen.assignment`. Shared: every plan of one task
    /// holds the same graph, and the planner makes many.
    pub graph: std::sync::Arc<serde_json::Value>,
    pub kb_revision: u64,
    /// iTax class of the task, subtasks included (ID, XD, CD).
    pub itax: String,
    pub chosen: Chosen,
    /// The robot actions as simulated, in order.
    pub actions: Vec<PlannedAction>,
    /// Skill-selector node id → the alternative (branch) chosen.
    #[serde(default)]
    pub selector_choices: BTreeMap<String, String>,
    pub requirements: Vec<RequirementCombination>,
    pub candidates: Vec<CandidateSet>,
    pub rejected: Vec<Rejection>,
    /// Stages with counts, in plain words (`--explain`).
    pub explanation: Vec<String>,
    /// Combinations considered by the search.
    pub combinations_considered: u64,
    pub planning_ms: f64,
}

/// Reply on `skillmesh/planner/plan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", tag = "result")]
pub enum PlanReply {
    Planned {
        plan: Box<Plan>,
        /// Set when the request went to `skillmesh/planner/submit` and the executor accepted
        /// the plan: the job it runs as. The plan's `graph` is then left out (null): the
        /// executor has it. Without it the caller submits the plan itself.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        job_id: Option<Uuid>,
    },
    Refused {
        refusal: Refusal,
    },
}
