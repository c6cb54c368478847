//! The planning pipeline, free of IO. [`prepare`] runs the life cycle up to the point
//! where robots must be asked ([`Prepared::questions`]); [`decide`](crate::decide::decide)
//! takes their answers and returns the cheapest feasible plan or a reasoned refusal.

use crate::answers::{can_do_all, ActionTable, Questions};
use crate::initialize::initialize;
use crate::paths::{paths, Combination};
use crate::refusal::refusal;
use serde_json::Value;
use skillmesh_kb_client::action_objects;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::planner::{Refusal, Stage};
use skillmesh_proto::TaskCall;
use skillmesh_skills::Robot;
use skillmesh_taskmodel::{TaskGraph, TaskLibrary};
use std::collections::{BTreeMap, HashMap};

/// The robots as the matcher sees them, and why some cannot be planned.
#[derive(Clone, Debug, Default)]
pub struct FleetState {
    pub robots: Vec<Robot>,
    /// Robot → why it is unavailable (out of service, no adapter on the bus, excluded).
    pub unavailable: BTreeMap<String, String>,
}

/// The robots from the KB: skills, position, `in_service`, queued work. `exclude` maps
/// robots that must not be planned to why (no adapter on the bus, excluded by the caller).
pub fn fleet_from_kb(
    kb: &KnowledgeBase,
    exclude: &BTreeMap<String, String>,
    queued: &BTreeMap<String, f64>,
) -> FleetState {
    let mut out = FleetState::default();
    for id in kb.robots() {
        let Ok(skillset) = kb.skillset(&id) else {
            continue;
        };
        let location = kb.location_of(&id).unwrap_or_default();
        let mut r = Robot::new(&id, skillset, location);
        let in_service = kb
            .value(&id, "in_service")
            .ok()
            .and_then(Value::as_bool)
            .unwrap_or(true);
        if !in_service {
            out.unavailable.insert(id.clone(), "out of service".into());
        } else if let Some(why) = exclude.get(&id) {
            out.unavailable.insert(id.clone(), why.clone());
        }
        r.in_service = !out.unavailable.contains_key(&id);
        r.queued_work_s = queued
            .get(&id)
            .copied()
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(0.0);
        out.robots.push(r);
    }
    out
}

/// Everything known before asking the robots.
pub struct Prepared {
    pub call: TaskCall,
    pub args: BTreeMap<String, Value>,
    pub task: TaskGraph,
    pub itax: String,
    pub kb_revision: u64,
    pub robots: Vec<Robot>,
    pub robot_ix: HashMap<String, usize>,
    pub unavailable: BTreeMap<String, String>,
    pub combinations: Vec<Combination>,
    /// Per combination, per trace, per robot requirement: the segment id in `table`.
    pub segments: Vec<Vec<Vec<u32>>>,
    pub table: ActionTable,
    /// Execution paths the simulation ruled out, with why.
    pub simulation_failures: Vec<(String, String)>,
    pub traces_total: usize,
    pub bindings_total: usize,
    /// Free variable → the locations simulated.
    pub variables: Vec<(String, Vec<String>)>,
    /// Why there are as many combinations as there are.
    pub why: Vec<String>,
}

fn location_of(a: &skillmesh_taskmodel::RobotAction) -> String {
    match &a.location.value {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Stages 1–4: initialize, unfold, simulate (per binding of the free variables), and the
/// task requirements per execution path.
pub fn prepare(
    call: &TaskCall,
    kb: &KnowledgeBase,
    lib: &TaskLibrary,
    fleet: FleetState,
) -> Result<Prepared, Refusal> {
    let (def, args) = initialize(call, kb, lib)?;
    let task = skillmesh_taskmodel::unfold(lib, &def.id).map_err(|p| {
        refusal(
            Stage::Generate,
            "unfold",
            format!("The task {} cannot be put together: {p}", def.id),
            format!("Die Aufgabe {} lässt sich nicht zusammensetzen: {p}", def.id),
        )
    })?;
    let itax = format!("{:?}", skillmesh_taskmodel::classify(&task));
    let found = paths(call, &task, &args, kb, &fleet.robots)?;
    let mut table = ActionTable::default();
    let mut segments = Vec::with_capacity(found.combinations.len());
    for c in &found.combinations {
        let per_trace = c
            .traces
            .iter()
            .map(|(_, t)| {
                t.requirements()
                    .iter()
                    .map(|(_, acts)| {
                        let ids = acts
                            .iter()
                            .map(|a| {
                                table.action(&a.skill, &location_of(a), &a.inputs, || {
                                    action_objects(kb, &a.inputs)
                                })
                            })
                            .collect();
                        table.segment(ids)
                    })
                    .collect()
            })
            .collect();
        segments.push(per_trace);
    }
    let robot_ix = fleet
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| (r.id.clone(), i))
        .collect();
    Ok(Prepared {
        call: call.clone(),
        args,
        task,
        itax,
        kb_revision: kb.revision(),
        robots: fleet.robots,
        robot_ix,
        unavailable: fleet.unavailable,
        combinations: found.combinations,
        segments,
        table,
        simulation_failures: found.failures,
        traces_total: found.traces,
        bindings_total: found.bindings,
        variables: found.variables,
        why: found.why,
    })
}

impl Prepared {
    /// The checks and estimates to put to the adapters: for every segment, every robot in
    /// service whose skills allow all of its actions there is asked for an estimate of the
    /// segment and a check of each action.
    pub fn questions(&self) -> Questions {
        let mut q = Questions::default();
        for (s, actions) in self.table.segments.iter().enumerate() {
            for (r, robot) in self.robots.iter().enumerate() {
                if can_do_all(robot, self.table.segment_actions(s as u32)) {
                    q.estimates.insert((r, s as u32));
                    for &a in actions {
                        q.checks.insert((r, a));
                    }
                }
            }
        }
        q
    }
}
