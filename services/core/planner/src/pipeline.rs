//! The planning pipeline, free of IO. [`prepare`] runs the life cycle up to the point
//! where robots must be asked ([`Prepared::questions`]); [`decide`](crate::decide::decide)
//! takes their answers and returns the cheapest feasible plan or a reasoned refusal.

use crate::answers::{can_do_all, ActionTable, Questions};
use crate::initialize::initialize;
use crate::paths::{location_str, paths, Combination};
use crate::refusal::refusal;
use serde_json::Value;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::planner::{Refusal, Stage};
use skillmesh_proto::TaskCall;
use skillmesh_skills::Robot;
use skillmesh_taskmodel::reads::Reads;
use skillmesh_taskmodel::{TaskGraph, TaskLibrary};
use skillmesh_world::{action_objects, OntologyView};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::Arc;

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
        out.robots.push(r);
    }
    set_queued(&mut out.robots, queued);
    out
}

/// Each robot's work already queued at the executor (seconds; unusable figures count 0).
pub fn set_queued(robots: &mut [Robot], queued: &BTreeMap<String, f64>) {
    for r in robots {
        r.queued_work_s = queued
            .get(&r.id)
            .copied()
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(0.0);
    }
}

/// What the simulation made of a call (stages 2–4): the same for equal inputs, so it is
/// shared ([`PathCache`]) between plans of one call on one KB state.
pub struct Simulated {
    pub task: Arc<TaskGraph>,
    /// The unfolded graph as JSON, for the plan (shared: it is the same for every plan).
    pub graph: Arc<Value>,
    pub itax: String,
    pub combinations: Vec<Combination>,
    /// Per combination, per trace, per robot requirement: the segment id in `table`.
    pub segments: Vec<Vec<Vec<u32>>>,
    pub table: ActionTable,
    /// Execution paths the simulation ruled out, with why.
    pub simulation_failures: Vec<(String, String)>,
    pub traces_total: usize,
    /// Simulations run to find them (fewer than bindings × selector paths where the free
    /// variables could be simulated symbolically).
    pub simulation_runs: usize,
    pub bindings_total: usize,
    /// Free variable → the locations simulated.
    pub variables: Vec<(String, Vec<String>)>,
    /// Why there are as many combinations as there are.
    pub why: Vec<String>,
    /// What the simulation asked the KB (see [`Simulated::holds_for`]).
    pub reads: Reads,
}

impl Simulated {
    /// Whether this simulation is still right for `kb`: every question it asked the KB gets
    /// the same answer, and the objects its robot actions handle have the same facts (what
    /// the adapters are asked about).
    pub fn holds_for(&self, kb: &KnowledgeBase) -> bool {
        if !self.reads.still_hold(&OntologyView(kb)) {
            return false;
        }
        // Many actions handle the same objects (grab, store, place the one housing).
        let mut checked: Vec<&BTreeMap<String, Value>> = Vec::new();
        self.table.actions.iter().all(|a| {
            if checked.contains(&&a.inputs) {
                return true;
            }
            checked.push(&a.inputs);
            action_objects(kb, &a.inputs) == a.objects
        })
    }
}

/// Everything known before asking the robots.
pub struct Prepared {
    pub call: TaskCall,
    pub args: BTreeMap<String, Value>,
    pub kb_revision: u64,
    pub robots: Vec<Robot>,
    pub robot_ix: foldhash::HashMap<String, usize>,
    pub unavailable: BTreeMap<String, String>,
    pub sim: Arc<Simulated>,
}

impl std::ops::Deref for Prepared {
    type Target = Simulated;
    fn deref(&self) -> &Simulated {
        &self.sim
    }
}

/// Simulation results by everything they depend on: the task, the arguments, the call's
/// context, where the free variables may point (which follows from the robots in service),
/// and the KB — not its revision as a whole but the answers the simulation got from it
/// ([`Simulated::holds_for`]), so a robot driving about does not undo the simulation of a
/// task that never asked about it. Bounded: it forgets everything when full.
#[derive(Default)]
pub struct PathCache {
    /// Key → the KB revision the simulation was last known to hold for, and the simulation.
    entries: HashMap<String, (u64, Arc<Simulated>)>,
    /// Unfolded tasks by id, with their JSON (the library does not change while the
    /// planner runs).
    tasks: HashMap<String, UnfoldedTask>,
    pub hits: u64,
    pub misses: u64,
    /// Hits at a newer KB revision, after checking that the simulation's reads still hold.
    pub revalidated: u64,
}

const CACHE_ENTRIES: usize = 64;

impl PathCache {
    /// A cache with every task of `lib` unfolded already, so that the first plan of a task
    /// after the planner starts costs what later ones do (on §7.4 unfolding and writing the
    /// plan's graph is a sixth of a plan). A task that cannot be unfolded is left out: its
    /// plan gives the refusal.
    pub fn unfolded(lib: &TaskLibrary) -> PathCache {
        let mut cache = PathCache::default();
        for id in lib.tasks.keys() {
            if let Ok(t) = unfolded(lib, id) {
                cache.tasks.insert(id.clone(), UnfoldedTask::new(t));
            }
        }
        cache
    }

    /// How many unfolded tasks the cache holds.
    pub fn tasks_unfolded(&self) -> usize {
        self.tasks.len()
    }

    /// Forgets every simulation but keeps the unfolded tasks: the state after the KB
    /// changed (the benchmark's "new KB revision" case).
    pub fn forget_simulations(&mut self) {
        self.entries.clear();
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
    prepare_cached(call, kb, lib, fleet, None)
}

/// [`prepare`], reusing the simulation from `cache` when nothing it depends on changed.
pub fn prepare_cached(
    call: &TaskCall,
    kb: &KnowledgeBase,
    lib: &TaskLibrary,
    fleet: FleetState,
    cache: Option<&mut PathCache>,
) -> Result<Prepared, Refusal> {
    let (def, args) = initialize(call, kb, lib)?;
    let unfolded = match cache.as_deref() {
        Some(c) if c.tasks.contains_key(&def.id) => c.tasks[&def.id].clone(),
        _ => UnfoldedTask::new(unfolded(lib, &def.id)?),
    };
    let mut cache = cache;
    if let Some(c) = cache.as_deref_mut() {
        c.tasks
            .entry(def.id.clone())
            .or_insert_with(|| unfolded.clone());
    }
    let UnfoldedTask {
        task,
        graph,
        context_names,
    } = unfolded;
    let domains = if task.free_variables.is_empty() {
        vec![]
    } else {
        crate::paths::domains_of(&task, kb, &fleet.robots)?
    };
    // Only the context the task can read (`worker_location`, not the session) tells
    // simulations apart.
    let mut options = skillmesh_world::run_options(call);
    if let Some(names) = &context_names {
        options.context.retain(|k, _| names.contains(k));
    }
    let key = format!(
        "{}|{}|{}|{}",
        def.id,
        serde_json::to_string(&args).unwrap_or_default(),
        serde_json::to_string(&options).unwrap_or_default(),
        serde_json::to_string(&domains).unwrap_or_default()
    );
    let simulate = || simulate_call(call, task.clone(), graph.clone(), &args, kb, domains);
    let sim = match cache {
        Some(cache) => match cache.entries.get_mut(&key) {
            Some((revision, s)) if *revision == kb.revision() => {
                cache.hits += 1;
                s.clone()
            }
            Some((revision, s)) if s.holds_for(kb) => {
                *revision = kb.revision();
                cache.hits += 1;
                cache.revalidated += 1;
                s.clone()
            }
            _ => {
                cache.misses += 1;
                let s = Arc::new(simulate()?);
                if cache.entries.len() >= CACHE_ENTRIES {
                    cache.entries.clear();
                }
                cache.entries.insert(key, (kb.revision(), s.clone()));
                s
            }
        },
        None => Arc::new(simulate()?),
    };
    let robot_ix = fleet
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| (r.id.clone(), i))
        .collect();
    Ok(Prepared {
        call: call.clone(),
        args,
        kb_revision: kb.revision(),
        robots: fleet.robots,
        robot_ix,
        unavailable: fleet.unavailable,
        sim,
    })
}

/// An unfolded task with what the cache needs to know about it.
#[derive(Clone)]
struct UnfoldedTask {
    task: Arc<TaskGraph>,
    /// Its JSON (the plan's graph).
    graph: Arc<Value>,
    /// The names of the call context it reads with `context('name')`; `None` when it
    /// computes a name, so that it may read anything.
    context_names: Option<BTreeSet<String>>,
}

impl UnfoldedTask {
    fn new(task: TaskGraph) -> UnfoldedTask {
        let graph = serde_json::to_value(&task).unwrap_or(Value::Null);
        let context_names = context_names(&graph.to_string());
        UnfoldedTask {
            task: Arc::new(task),
            graph: Arc::new(graph),
            context_names,
        }
    }
}

/// The literal names of every `context(...)` call in a task's JSON, or `None` if one of them
/// is not a literal. Every expression is a string somewhere in the JSON, so none is missed.
fn context_names(json: &str) -> Option<BTreeSet<String>> {
    let mut names = BTreeSet::new();
    for (at, _) in json.match_indices("context") {
        // A call, perhaps with blanks before its parenthesis (`context ('x')`).
        let Some(rest) = json[at + "context".len()..].trim_start().strip_prefix('(') else {
            continue;
        };
        let rest = rest.trim_start();
        // In JSON text a quote inside an expression is `'` or an escaped `\"`.
        let (rest, quote) = if let Some(r) = rest.strip_prefix('\'') {
            (r, "'")
        } else if let Some(r) = rest.strip_prefix("\\\"") {
            (r, "\\\"")
        } else {
            return None;
        };
        let end = rest.find(quote)?;
        let name = &rest[..end];
        let closed = rest[end + quote.len()..].trim_start().starts_with(')');
        if !closed || name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return None;
        }
        names.insert(name.to_string());
    }
    Some(names)
}

fn unfolded(lib: &TaskLibrary, id: &str) -> Result<TaskGraph, Refusal> {
    skillmesh_taskmodel::unfold(lib, id).map_err(|p| {
        refusal(
            Stage::Generate,
            "unfold",
            format!("The task {id} cannot be put together: {p}"),
            format!("Die Aufgabe {id} lässt sich nicht zusammensetzen: {p}"),
        )
    })
}

fn simulate_call(
    call: &TaskCall,
    task: Arc<TaskGraph>,
    graph: Arc<Value>,
    args: &BTreeMap<String, Value>,
    kb: &KnowledgeBase,
    variables: Vec<(String, Vec<String>)>,
) -> Result<Simulated, Refusal> {
    let itax = format!("{:?}", skillmesh_taskmodel::classify(&task));
    let found = paths(call, &task, args, kb, variables)?;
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
                                table.action(&a.skill, &location_str(a), &a.inputs, || {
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
    Ok(Simulated {
        graph,
        task,
        itax,
        combinations: found.combinations,
        segments,
        table,
        simulation_failures: found.failures,
        traces_total: found.traces,
        simulation_runs: found.simulation_runs,
        bindings_total: found.bindings,
        variables: found.variables,
        why: found.why,
        reads: found.reads,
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

#[cfg(test)]
mod tests {
    use super::context_names;

    #[test]
    fn a_warmed_cache_holds_every_task_unfolded_and_plans_as_a_cold_one() {
        use super::{fleet_from_kb, prepare, prepare_cached, PathCache};
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..");
        let kb = skillmesh_ontology::load_dir(root.join("kb/mrk40")).unwrap();
        let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&root.join("tasks/mrk40")).unwrap();
        let mut cache = PathCache::unfolded(&lib);
        assert_eq!(cache.tasks_unfolded(), lib.tasks.len());
        let fleet = || fleet_from_kb(&kb, &Default::default(), &Default::default());
        let call =
            skillmesh_proto::TaskCall::parse("inspect_object(object=edelgold_b_minus)").unwrap();
        let warm = prepare_cached(&call, &kb, &lib, fleet(), Some(&mut cache)).unwrap();
        let cold = prepare(&call, &kb, &lib, fleet()).unwrap();
        assert_eq!(warm.graph, cold.graph);
        let labels = |p: &super::Prepared| -> Vec<String> {
            p.combinations.iter().map(|c| c.label.clone()).collect()
        };
        assert_eq!(labels(&warm), labels(&cold));
        assert_eq!(
            (cache.hits, cache.misses),
            (0, 1),
            "simulated once, unfolded never"
        );
        assert_eq!(cache.tasks_unfolded(), lib.tasks.len());
    }

    #[test]
    fn the_context_a_task_reads_is_what_its_expressions_name() {
        let names = |json: &str| context_names(json).map(|n| n.into_iter().collect::<Vec<_>>());
        assert_eq!(
            names(r#"{"value":"default(context('worker_location'), 'workbench')"}"#),
            Some(vec!["worker_location".to_string()])
        );
        assert_eq!(
            names(r#"{"a":"context( \"session\" )","b":"context('worker_location')"}"#),
            Some(vec!["session".to_string(), "worker_location".to_string()])
        );
        assert_eq!(names(r#"{"value":"1 + 2"}"#), Some(vec![]));
        assert_eq!(
            names(r#"{"value":"context(name)"}"#),
            None,
            "a computed name"
        );
        assert_eq!(
            names(r#"{"value":"context('a' + 'b')"}"#),
            None,
            "a computed name"
        );
        assert_eq!(
            names(r#"{"value":"context ( 'x')"}"#),
            Some(vec!["x".to_string()])
        );
        assert_eq!(names(r#"{"description":"the call context"}"#), Some(vec![]));
    }
}
