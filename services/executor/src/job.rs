//! One job: a plan being executed by the task-model interpreter against the real world.
//!
//! The interpreter ([`Run`]) is a resumable state machine; this module feeds it the
//! robots' outcomes, writes the skills' effects to the KB, publishes every node's
//! state, and snapshots itself to the journal before every command it sends, so a
//! restarted executor continues where it stopped without sending any command twice.

use crate::robots::Outcome;
use serde::{Deserialize, Serialize};
use skillmesh_proto::executor::{JobState, JobView, NodeState, NodeStatus};
use skillmesh_proto::planner::Plan;
use skillmesh_proto::robot::RobotAction as WireAction;
use skillmesh_taskmodel::{RobotAction, Run, TaskGraph};
use skillmesh_ontology::KnowledgeBase;
use std::collections::BTreeMap;
use uuid::Uuid;

/// The KB concept of places; an object whose `location` is one lies there (rather than
/// being held by a robot or sitting on another object).
const LOCATION_CONCEPT: &str = "Location";

/// An input naming a KB instance that lies at another `Location` than the one the action
/// happens at (someone moved it). Objects held by a robot or on another object are not
/// judged: where they are follows from their carrier.
pub fn misplaced_input(action: &RobotAction, kb: &KnowledgeBase) -> Option<String> {
    let at = action.location.value.as_str()?;
    for (input, value) in &action.inputs {
        let Some(id) = value.as_str() else { continue };
        if kb.instance(id).is_none() || kb.isa(id, LOCATION_CONCEPT) {
            continue;
        }
        let Ok(p) = kb.property(id, "location") else {
            continue;
        };
        let Some(lies_at) = p.value.as_str() else {
            continue;
        };
        if kb.isa(lies_at, LOCATION_CONCEPT) && lies_at != at {
            return Some(format!(
                "{id} (input `{input}` of {}) is at {lies_at}, not at {at}",
                action.node_id
            ));
        }
    }
    None
}

/// A command sent (or about to be sent) for one robot action of the run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct InFlight {
    pub action_id: u64,
    pub command_id: Uuid,
    pub robot: String,
    pub node_id: String,
    pub action: WireAction,
    pub estimate_s: f64,
}

/// Everything needed to continue a job after a restart (one journal line).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JobRecord {
    pub job_id: Uuid,
    /// Present when the job was accepted or re-planned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan: Option<Plan>,
    /// The interpreter state without its task graph (that is `plan.graph`).
    pub run: serde_json::Value,
    pub in_flight: Vec<InFlight>,
    pub state: JobState,
    #[serde(default)]
    pub reason: Option<String>,
    pub replans: u32,
    pub excluded: Vec<String>,
    pub seq: u64,
    pub nodes: BTreeMap<String, NodeStatus>,
    pub created_ms: u64,
    #[serde(default)]
    pub finished_ms: Option<u64>,
}

pub fn now_ms() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_millis() as u64)
        .unwrap_or(0)
}

/// Starts the interpreter on a plan.
pub fn start_run(plan: &Plan) -> Result<Run, String> {
    let graph: TaskGraph = serde_json::from_value(plan.graph.clone())
        .map_err(|e| format!("plan graph is not a task graph: {e}"))?;
    let bindings = plan
        .chosen
        .bindings
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone())))
        .collect();
    Run::new(
        graph,
        plan.args.clone(),
        bindings,
        skillmesh_kb_client::run_options(&plan.call),
    )
}

/// The run's state as journaled: its JSON without the (large, constant) task graph.
pub fn run_state(run: &Run) -> serde_json::Value {
    let mut v = serde_json::to_value(run).expect("runs serialize");
    if let Some(o) = v.as_object_mut() {
        o.remove("task");
    }
    v
}

pub fn restore_run(plan: &Plan, state: &serde_json::Value) -> Result<Run, String> {
    let mut v = state.clone();
    let o = v.as_object_mut().ok_or("journaled run is not an object")?;
    o.insert("task".into(), plan.graph.clone());
    serde_json::from_value(v).map_err(|e| format!("journaled run does not restore: {e}"))
}

/// The job as the executor holds it in memory.
pub struct Job {
    pub id: Uuid,
    pub plan: Plan,
    pub run: Run,
    pub state: JobState,
    pub reason: Option<String>,
    pub replans: u32,
    pub excluded: Vec<String>,
    pub in_flight: BTreeMap<u64, InFlight>,
    pub seq: u64,
    pub nodes: BTreeMap<String, NodeStatus>,
    pub created_ms: u64,
    pub finished_ms: Option<u64>,
    /// The plan changed since the last journal line (accepted or re-planned).
    pub plan_dirty: bool,
    pub paused: bool,
}

impl Job {
    pub fn new(plan: Plan) -> Result<Job, String> {
        let run = start_run(&plan)?;
        let mut nodes = BTreeMap::new();
        for a in &plan.actions {
            nodes.insert(
                a.node_id.clone(),
                NodeStatus {
                    node_id: a.node_id.clone(),
                    state: NodeState::Waiting,
                    robot: Some(a.robot.clone()),
                    skill: Some(a.skill.clone()),
                },
            );
        }
        Ok(Job {
            id: Uuid::new_v4(),
            plan,
            run,
            state: JobState::Queued,
            reason: None,
            replans: 0,
            excluded: vec![],
            in_flight: BTreeMap::new(),
            seq: 0,
            nodes,
            created_ms: now_ms(),
            finished_ms: None,
            plan_dirty: true,
            paused: false,
        })
    }

    pub fn record(&mut self) -> JobRecord {
        let plan = if self.plan_dirty {
            Some(self.plan.clone())
        } else {
            None
        };
        self.plan_dirty = false;
        JobRecord {
            job_id: self.id,
            plan,
            run: run_state(&self.run),
            in_flight: self.in_flight.values().cloned().collect(),
            state: self.state,
            reason: self.reason.clone(),
            replans: self.replans,
            excluded: self.excluded.clone(),
            seq: self.seq,
            nodes: self.nodes.clone(),
            created_ms: self.created_ms,
            finished_ms: self.finished_ms,
        }
    }

    /// Rebuilds a job from its journal lines (the latest plan and the latest state).
    pub fn from_records(records: &[JobRecord]) -> Result<Job, String> {
        let last = records.last().ok_or("no records")?;
        let plan = records
            .iter()
            .rev()
            .find_map(|r| r.plan.clone())
            .ok_or("no plan in the journal")?;
        let run = restore_run(&plan, &last.run)?;
        Ok(Job {
            id: last.job_id,
            plan,
            run,
            state: last.state,
            reason: last.reason.clone(),
            replans: last.replans,
            excluded: last.excluded.clone(),
            in_flight: last
                .in_flight
                .iter()
                .map(|f| (f.action_id, f.clone()))
                .collect(),
            seq: last.seq,
            nodes: last.nodes.clone(),
            created_ms: last.created_ms,
            finished_ms: last.finished_ms,
            plan_dirty: false,
            paused: last.state == JobState::Paused,
        })
    }

    pub fn view(&self) -> JobView {
        JobView {
            job_id: self.id,
            call: self.plan.call.to_string(),
            state: self.state,
            reason: self.reason.clone(),
            session: self.plan.call.session.clone(),
            robots: self.plan.chosen.robots.clone(),
            nodes: self.nodes.values().cloned().collect(),
            replans: self.replans,
            created_ms: self.created_ms,
            finished_ms: self.finished_ms,
        }
    }

    /// The robot the plan put on this action's node.
    pub fn robot_for(&self, action: &RobotAction) -> Option<String> {
        self.plan.chosen.assignment.get(&action.node_id).cloned()
    }

    /// Whether the world still looks as the planner simulated it for this node: the same
    /// location and inputs, and every object the node names still where the node acts
    /// (§6.2.2: the world may change between planning and execution).
    pub fn deviation(&self, action: &RobotAction, kb: &KnowledgeBase) -> Option<String> {
        if let Some(d) = misplaced_input(action, kb) {
            return Some(d);
        }
        let planned = self
            .plan
            .actions
            .iter()
            .find(|p| p.node_id == action.node_id)?;
        let actual_location = action.location.value.as_str().unwrap_or_default();
        if planned.location != actual_location {
            return Some(format!(
                "{} was planned at {} but would now happen at {}",
                action.node_id, planned.location, actual_location
            ));
        }
        for (k, v) in &planned.inputs {
            if action.inputs.get(k) != Some(v) {
                return Some(format!(
                    "input `{k}` of {} changed since planning",
                    action.node_id
                ));
            }
        }
        None
    }

    /// Whether the node models a transition for `outcome` explicitly (not via `other`).
    pub fn models_transition(&self, node_id: &str, outcome: &str) -> bool {
        let Some(node) = self.run.task().find(node_id) else {
            return false;
        };
        match &node.kind {
            skillmesh_taskmodel::model::Kind::Robot(r) => r.on.contains_key(outcome),
            _ => false,
        }
    }

    /// The outcome to feed the interpreter for what the robot reported, or `None` when
    /// the rest of the job must be re-planned instead.
    pub fn outcome_for_run(&self, node_id: &str, skill: &str, o: &Outcome) -> Option<String> {
        let declared = self
            .run
            .task()
            .skills
            .get(skill)
            .map(|s| s.outcomes.clone())
            .unwrap_or_default();
        if o.is_fault() {
            // The robot vanished, timed out or refused: it did not report how the action
            // went, so the task's `error` transition (a robot reporting failure) does not
            // apply; only a node that models this very fault (`robot_lost: ...`) handles
            // it, otherwise the rest is re-planned without the robot.
            return (declared.iter().any(|d| d == &o.outcome)
                && self.models_transition(node_id, &o.outcome))
            .then(|| o.outcome.clone());
        }
        if declared.iter().any(|d| d == &o.outcome)
            && (self.models_transition(node_id, &o.outcome)
                || self.models_transition(node_id, "other"))
        {
            return Some(o.outcome.clone());
        }
        None
    }
}
