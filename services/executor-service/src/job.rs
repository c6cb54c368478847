//! One job: a plan being executed by the task-model interpreter against the real world.
//!
//! The interpreter ([`Run`]) is a resumable state machine; this module feeds it the
//! robots' outcomes, writes the skills' effects to the KB, publishes every node's
//! state, and snapshots itself to the journal before every command it sends, so a
//! restarted executor continues where it stopped without sending any command twice.

use crate::robots::Outcome;
use serde::{Deserialize, Serialize};
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::executor::{JobState, JobView, NodeState, NodeStatus};
use skillmesh_proto::planner::Plan;
use skillmesh_proto::robot::RobotAction as WireAction;
use skillmesh_taskmodel::{RobotAction, Run, TaskGraph};
use std::collections::BTreeMap;
use std::sync::Arc;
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

/// Task graphs already read from plans, by their JSON: the plans of one task carry the
/// same graph, and reading it was most of a submit's work before the journal write.
#[derive(Default)]
pub struct GraphCache(std::sync::Mutex<Vec<(Arc<serde_json::Value>, Arc<TaskGraph>)>>);

const GRAPHS_KEPT: usize = 16;

impl GraphCache {
    pub fn graph(&self, json: &Arc<serde_json::Value>) -> Result<Arc<TaskGraph>, String> {
        let mut kept = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, g)) = kept
            .iter()
            .find(|(v, _)| Arc::ptr_eq(v, json) || **v == **json)
        {
            return Ok(g.clone());
        }
        let g = Arc::new(
            TaskGraph::deserialize(&**json)
                .map_err(|e| format!("plan graph is not a task graph: {e}"))?,
        );
        if kept.len() >= GRAPHS_KEPT {
            kept.remove(0);
        }
        kept.push((json.clone(), g.clone()));
        Ok(g)
    }
}

/// Starts the interpreter on a plan.
pub fn start_run(plan: &Plan) -> Result<Run, String> {
    start_run_with(plan, &GraphCache::default())
}

/// [`start_run`], reading the graph through `graphs`.
pub fn start_run_with(plan: &Plan, graphs: &GraphCache) -> Result<Run, String> {
    let graph = graphs.graph(&plan.graph)?;
    Run::new(
        graph,
        plan.args.clone(),
        skillmesh_world::run_bindings(&plan.chosen.bindings),
        skillmesh_world::run_options(&plan.call),
    )
}

/// The run's state as journaled: its JSON without the (large, constant) task graph.
pub fn run_state(run: &Run) -> serde_json::Value {
    run.state()
}

pub fn restore_run(plan: &Plan, state: &serde_json::Value) -> Result<Run, String> {
    let mut v = state.clone();
    let o = v.as_object_mut().ok_or("journaled run is not an object")?;
    o.insert("task".into(), (*plan.graph).clone());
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
    /// The last journal write of this job failed: what is in memory is ahead of the
    /// journal. The job loop steps and sends nothing until a write succeeds.
    pub unsaved: bool,
    /// Why the job's dispatch is held (the journal cannot be written), shown as the
    /// view's reason meanwhile. Not journaled.
    pub held: Option<String>,
    /// Journal records queued for this job, and the newest of them whose result set
    /// `unsaved` (results of one job's records are applied newest-wins).
    pub records_queued: u64,
    pub records_answered: u64,
}

impl Job {
    pub fn new(plan: Plan) -> Result<Job, String> {
        Self::new_with(plan, &GraphCache::default())
    }

    /// [`Job::new`], reading the plan's graph through `graphs`.
    pub fn new_with(plan: Plan, graphs: &GraphCache) -> Result<Job, String> {
        let run = start_run_with(&plan, graphs)?;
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
            unsaved: false,
            held: None,
            records_queued: 0,
            records_answered: 0,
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
            unsaved: false,
            held: None,
            records_queued: 0,
            records_answered: 0,
        })
    }

    pub fn view(&self) -> JobView {
        JobView {
            job_id: self.id,
            call: self.plan.call.to_string(),
            state: self.state,
            reason: self.held.clone().or_else(|| self.reason.clone()),
            session: self.plan.call.session.clone(),
            robots: self.plan.chosen.robots.clone(),
            nodes: self.nodes.values().cloned().collect(),
            replans: self.replans,
            created_ms: self.created_ms,
            finished_ms: self.finished_ms,
        }
    }

    /// Estimated seconds of the plan's robot actions not begun yet, per robot (running
    /// commands are counted by the robot pool); nothing for an ended job.
    pub fn remaining_work(&self) -> BTreeMap<String, f64> {
        let mut out = BTreeMap::new();
        if self.state.is_final() {
            return out;
        }
        let begun: std::collections::BTreeSet<&str> = self
            .in_flight
            .values()
            .map(|f| f.node_id.as_str())
            .collect();
        for a in &self.plan.actions {
            let open = self
                .nodes
                .get(&a.node_id)
                .is_none_or(|n| matches!(n.state, NodeState::Waiting | NodeState::Paused));
            if open && !begun.contains(a.node_id.as_str()) {
                *out.entry(a.robot.clone()).or_default() += a.estimate_s.max(0.0);
            }
        }
        out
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use serde_json::json;
    use skillmesh_proto::kb::{Change, ChangeSet};
    use skillmesh_proto::planner::{Chosen, CostBreakdown, PlannedAction};
    use skillmesh_proto::TaskCall;
    use skillmesh_taskmodel::{Step, TaskLibrary};

    const SKILLS: &str = r#"
skills:
  move:
    outcomes: [success, navigation_error, error, robot_lost]
  grab:
    inputs: {object: {type: instance}}
    outcomes: [success, error]
"#;
    // `go` models navigation_error and the fault robot_lost by name; `take` only error.
    const TASK: &str = r#"
id: t
description: test
callable: true
nodes:
  - {id: start, type: entry, next: go}
  - {id: go, type: robot, skill: move, location: "'storage'", on: {success: take, navigation_error: lost, robot_lost: lost, error: lost}}
  - {id: take, type: robot, skill: grab, location: "'storage'", inputs: {object: "'edelgold_b_minus'"}, on: {success: done, error: lost}}
  - {id: lost, type: exception, text: {en: "lost"}}
  - {id: done, type: end}
"#;

    pub(crate) fn plan() -> Plan {
        let lib = TaskLibrary::from_sources(Some(("skills.yaml", SKILLS)), &[("t.yaml", TASK)]);
        assert!(lib.load_problems.is_empty(), "{:?}", lib.load_problems);
        let graph = skillmesh_taskmodel::unfold(&lib, "t").unwrap();
        let action = |node: &str, skill: &str| PlannedAction {
            node_id: node.into(),
            robot: "r1".into(),
            skill: skill.into(),
            location: "storage".into(),
            inputs: Default::default(),
            estimate_s: 1.0,
        };
        Plan {
            plan_id: Uuid::new_v4(),
            call: TaskCall::parse("t()").unwrap(),
            args: Default::default(),
            graph: serde_json::to_value(graph).unwrap().into(),
            kb_revision: 0,
            itax: "ID".into(),
            chosen: Chosen {
                combination: "c".into(),
                robots: vec!["r1".into()],
                assignment: [("go", "r1"), ("take", "r1")]
                    .iter()
                    .map(|(a, b)| (a.to_string(), b.to_string()))
                    .collect(),
                bindings: Default::default(),
                cost: CostBreakdown {
                    total: 0.0,
                    robots: vec![],
                },
            },
            actions: vec![action("go", "move"), action("take", "grab")],
            selector_choices: Default::default(),
            requirements: vec![],
            candidates: vec![],
            rejected: vec![],
            explanation: vec![],
            combinations_considered: 0,
            planning_ms: 0.0,
        }
    }

    fn outcome(o: &str) -> Outcome {
        Outcome {
            outcome: o.into(),
            message: None,
        }
    }

    #[test]
    fn plans_of_one_graph_share_it_and_a_bad_graph_is_refused_not_kept() {
        let graphs = GraphCache::default();
        let a = plan();
        // A second plan with an equal graph in its own allocation (as from the wire).
        let mut b = plan();
        b.graph = Arc::new((*a.graph).clone());
        assert!(!Arc::ptr_eq(&a.graph, &b.graph));
        let ga = graphs.graph(&a.graph).unwrap();
        let gb = graphs.graph(&b.graph).unwrap();
        assert!(Arc::ptr_eq(&ga, &gb), "an equal graph was read twice");
        assert!(Job::new_with(b, &graphs).is_ok());
        let mut bad = plan();
        bad.graph = Arc::new(json!({"id": "t", "nodes": "not a list"}));
        let err = Job::new_with(bad, &graphs)
            .err()
            .expect("a bad graph is refused");
        assert!(err.contains("plan graph is not a task graph"), "{err}");
        assert_eq!(graphs.0.lock().unwrap().len(), 1, "the bad graph was kept");
    }

    #[test]
    fn faults_take_only_transitions_modelled_by_their_own_name() {
        let job = Job::new(plan()).unwrap();
        // (node, skill, reported, expected input to the interpreter; None = re-plan)
        let cases = [
            ("go", "move", "success", Some("success")),
            ("go", "move", "navigation_error", Some("navigation_error")),
            (
                "go",
                "move",
                crate::robots::ROBOT_LOST,
                Some(crate::robots::ROBOT_LOST),
            ),
            ("go", "move", crate::robots::DEADLINE_MISSED, None),
            ("take", "grab", "error", Some("error")),
            // `take` models `error`, but a vanished robot did not report an error.
            ("take", "grab", crate::robots::ROBOT_LOST, None),
            ("take", "grab", crate::robots::REJECTED, None),
            // An outcome the skill does not declare cannot be fed to the interpreter.
            ("take", "grab", "navigation_error", None),
        ];
        for (node, skill, reported, expected) in cases {
            assert_eq!(
                job.outcome_for_run(node, skill, &outcome(reported))
                    .as_deref(),
                expected,
                "{node} reporting {reported}"
            );
        }
    }

    fn mrk40() -> KnowledgeBase {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../kb/mrk40");
        skillmesh_ontology::fs::load_dir(dir).unwrap()
    }

    #[test]
    fn a_moved_object_is_a_deviation_a_held_one_is_not() {
        let mut kb = mrk40();
        let mut job = Job::new(plan()).unwrap();
        let kbv = skillmesh_world::OntologyView(&kb);
        let Step::Robot { actions } = job.run.step(&kbv) else {
            panic!("the run starts with a robot action")
        };
        job.run
            .complete(
                actions[0].action_id,
                skillmesh_taskmodel::Completion::outcome("success"),
            )
            .unwrap();
        let Step::Robot { actions } = job.run.step(&kbv) else {
            panic!("then the grab")
        };
        let take = actions[0].clone();
        assert_eq!(take.node_id, "take");
        assert_eq!(
            job.deviation(&take, &kb),
            None,
            "the housing is in the storage"
        );
        let set = |kb: &mut KnowledgeBase, at: &str| {
            kb.apply(&ChangeSet {
                expected_revision: None,
                changes: vec![Change::SetProperty {
                    id: "edelgold_b_minus".into(),
                    property: "location".into(),
                    value: json!(at),
                }],
            })
            .unwrap();
        };
        set(&mut kb, "yumi_cell");
        let d = job.deviation(&take, &kb).expect("moved away");
        assert!(
            d.contains("edelgold_b_minus") && d.contains("yumi_cell"),
            "{d}"
        );
        set(&mut kb, "mobipick_1");
        assert_eq!(
            job.deviation(&take, &kb),
            None,
            "held by a robot: not judged"
        );
    }

    #[test]
    fn remaining_work_counts_actions_not_begun_and_nothing_once_ended() {
        let mut job = Job::new(plan()).unwrap();
        assert_eq!(job.remaining_work().get("r1"), Some(&2.0));
        job.nodes.get_mut("go").unwrap().state = NodeState::Finished;
        assert_eq!(job.remaining_work().get("r1"), Some(&1.0));
        job.state = JobState::Cancelled;
        assert!(job.remaining_work().is_empty());
    }

    #[test]
    fn a_job_restores_from_its_journal_records_with_its_commands_in_flight() {
        let kb = mrk40();
        let mut job = Job::new(plan()).unwrap();
        let first = job.record();
        assert!(first.plan.is_some(), "the first record carries the plan");
        let Step::Robot { actions } = job.run.step(&skillmesh_world::OntologyView(&kb)) else {
            panic!()
        };
        let f = InFlight {
            action_id: actions[0].action_id,
            command_id: Uuid::new_v4(),
            robot: "r1".into(),
            node_id: "go".into(),
            action: WireAction {
                skill: "move".into(),
                location: "storage".into(),
                inputs: Default::default(),
                objects: Default::default(),
            },
            estimate_s: 1.0,
        };
        job.in_flight.insert(f.action_id, f.clone());
        let second = job.record();
        assert!(second.plan.is_none(), "the plan is journaled once");
        // Through JSON, as the journal stores them.
        let lines: Vec<JobRecord> = [first, second]
            .iter()
            .map(|r| serde_json::from_str(&serde_json::to_string(r).unwrap()).unwrap())
            .collect();
        let back = Job::from_records(&lines).unwrap();
        assert_eq!(back.id, job.id);
        assert_eq!(back.in_flight[&f.action_id].command_id, f.command_id);
        assert_eq!(back.run.pending(), job.run.pending());
        assert!(Job::from_records(&lines[1..]).is_err(), "no plan, no job");
    }
}
