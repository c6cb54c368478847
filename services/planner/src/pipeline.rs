//! The planning pipeline, free of IO. [`prepare`] runs the life cycle up to the point
//! where robots must be asked ([`Prepared::questions`]); [`decide`] takes their answers
//! and returns the cheapest feasible plan or a reasoned refusal.

use serde_json::Value;
use skillmesh_kb_client::{action_objects, OntologyView};
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::planner::{
    CandidateSet, Chosen, CostBreakdown, Plan, PlannedAction, Refusal, Rejection,
    RequirementCombination, RobotCost, Stage,
};
use skillmesh_proto::robot::RobotAction as WireAction;
use skillmesh_proto::TaskCall;
use skillmesh_skills::{
    candidate_assignments, candidate_collections, exhaustive, search, Binding, CostModel, Domains,
    ExhaustiveOptions, Fleet, LocationTerm, Matcher, Query, Robot, SearchOptions,
    SimpleRequirement, TaskRequirement,
};
use skillmesh_taskmodel::simulate::{free_variable_uses, TraceEnd};
use skillmesh_taskmodel::{simulate, SimOptions, TaskGraph, TaskLibrary, Trace};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// How many free-variable bindings are simulated at most.
const MAX_BINDINGS: usize = 256;
/// How many candidate collections are listed per combination in the explanation.
const MAX_LISTED: usize = 64;

/// One execution path family: the same selector choices and the same (symbolic) task
/// requirement, simulated under one or more bindings of the free variables.
#[derive(Clone, Debug)]
pub struct Combination {
    pub label: String,
    pub choices: BTreeMap<String, String>,
    pub requirement: TaskRequirement,
    pub domains: Domains,
    /// Binding of the free variables → the simulated trace under it.
    pub traces: Vec<(Binding, Trace)>,
}

impl Combination {
    /// The trace whose binding agrees with `partial` (a requirement's own variables).
    fn trace_for(&self, partial: &Binding) -> Option<&(Binding, Trace)> {
        self.traces
            .iter()
            .find(|(b, _)| partial.iter().all(|(k, v)| b.get(k) == Some(v)))
    }

    /// The actions of the `index`-th robot requirement (non-empty segment) of a trace.
    fn segment_actions<'t>(
        trace: &'t Trace,
        index: usize,
    ) -> Vec<&'t skillmesh_taskmodel::RobotAction> {
        trace
            .requirements()
            .into_iter()
            .nth(index)
            .map(|(_, a)| a)
            .unwrap_or_default()
    }
}

/// A question for one robot's adapter.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CheckKey {
    pub robot: String,
    pub action: String,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct EstimateKey {
    pub robot: String,
    pub actions: Vec<String>,
}

/// What the adapters answered (or did not: a missing answer makes the robot unavailable).
#[derive(Clone, Debug, Default)]
pub struct Answers {
    pub checks: HashMap<CheckKey, Result<(), String>>,
    pub estimates: HashMap<EstimateKey, f64>,
}

/// Everything known before asking the robots.
pub struct Prepared {
    pub call: TaskCall,
    pub args: BTreeMap<String, Value>,
    pub task: TaskGraph,
    pub itax: String,
    pub kb_revision: u64,
    pub robots: Vec<Robot>,
    pub combinations: Vec<Combination>,
    /// Execution paths the simulation ruled out, with why.
    pub simulation_failures: Vec<(String, String)>,
    pub traces_total: usize,
    pub bindings_total: usize,
    /// The wire form of every action, by its key (for check/estimate requests).
    pub actions: BTreeMap<String, WireAction>,
}

fn refusal(stage: Stage, cause: &str, message: impl Into<String>) -> Refusal {
    Refusal {
        stage,
        cause: cause.into(),
        message: message.into(),
        messages: BTreeMap::new(),
        parameter: None,
        data: Default::default(),
    }
}

/// The robots as the matcher sees them, from the KB (in service, where they are).
pub fn fleet_from_kb(
    kb: &KnowledgeBase,
    exclude: &[String],
    queued: &BTreeMap<String, f64>,
) -> Vec<Robot> {
    let mut out = Vec::new();
    for id in kb.robots() {
        let Ok(skillset) = kb.skillset(&id) else {
            continue;
        };
        let location = kb.location_of(&id).unwrap_or_default();
        let mut r = Robot::new(&id, skillset, location);
        r.in_service = kb
            .value(&id, "in_service")
            .ok()
            .and_then(Value::as_bool)
            .unwrap_or(true)
            && !exclude.contains(&id);
        r.queued_work_s = queued.get(&id).copied().unwrap_or(0.0);
        out.push(r);
    }
    out
}

fn action_key(a: &WireAction) -> String {
    format!(
        "{}@{}:{}",
        a.skill,
        a.location,
        serde_json::to_string(&a.inputs).unwrap_or_default()
    )
}

fn wire_action(kb: &KnowledgeBase, a: &skillmesh_taskmodel::RobotAction) -> WireAction {
    WireAction {
        skill: a.skill.clone(),
        location: a.location.value.as_str().unwrap_or_default().to_string(),
        inputs: a.inputs.clone(),
        objects: action_objects(kb, &a.inputs),
    }
}

fn term_of(a: &skillmesh_taskmodel::RobotAction) -> LocationTerm {
    match &a.location.free_variable {
        Some(v) => LocationTerm::Variable(v.clone()),
        None => LocationTerm::Location(a.location.value.as_str().unwrap_or_default().to_string()),
    }
}

fn requirement_of(trace: &Trace) -> TaskRequirement {
    let segments: Vec<Vec<SimpleRequirement>> = trace
        .requirements()
        .iter()
        .map(|(_, acts)| {
            acts.iter()
                .map(|a| SimpleRequirement::at(a.skill.clone(), term_of(a)))
                .collect()
        })
        .collect();
    skillmesh_skills::task_requirement(&segments)
}

/// Text of a robot requirement: `{(move, {storage, $location_B}), (grab, ...)}`.
pub fn describe_requirement(rr: &skillmesh_skills::RobotRequirement) -> String {
    let parts: Vec<String> = rr
        .entries()
        .map(|(c, ls)| {
            format!(
                "({c}, {{{}}})",
                ls.iter()
                    .map(|l| l.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .collect();
    format!("{{{}}}", parts.join(", "))
}

/// Stages 1–4: initialize, unfold, simulate (per binding of the free variables), and the
/// task requirements per execution path.
pub fn prepare(
    call: &TaskCall,
    kb: &KnowledgeBase,
    lib: &TaskLibrary,
    robots: Vec<Robot>,
) -> Result<Prepared, Refusal> {
    let view = OntologyView(kb);
    let Some(def) = lib.get(&call.task) else {
        let known: Vec<&str> = lib.tasks.keys().map(String::as_str).collect();
        return Err(refusal(
            Stage::Initialize,
            "unknown_task",
            format!(
                "There is no task `{}` (known: {}).",
                call.task,
                known.join(", ")
            ),
        ));
    };
    // Initialize: arguments against parameter types and concept constraints.
    let args = match skillmesh_taskmodel::run::bind_parameters(&def.parameters, &call.args, &def.id)
    {
        Ok(a) => a,
        Err(e) => {
            let mut r = refusal(Stage::Initialize, "bad_arguments", e.clone());
            r.parameter = def
                .parameters
                .iter()
                .find(|p| e.contains(&format!("`{}`", p.name)))
                .map(|p| p.name.clone());
            return Err(r);
        }
    };
    let problems = skillmesh_taskmodel::run::check_arguments(def, &args, &view);
    if let Some(first) = problems.first() {
        let mut r = refusal(Stage::Initialize, "wrong_type", first.clone());
        r.parameter = def
            .parameters
            .iter()
            .find(|p| first.contains(&format!("`{}`", p.name)))
            .map(|p| p.name.clone());
        if let Some(p) = &r.parameter {
            if let Some(v) = args.get(p) {
                r.data.insert(p.clone(), v.clone());
            }
        }
        return Err(r);
    }
    // Generate and unfold.
    let task = skillmesh_taskmodel::unfold(lib, &call.task)
        .map_err(|p| refusal(Stage::Generate, "unfold", p.to_string()))?;
    let itax = format!("{:?}", skillmesh_taskmodel::classify(&task));

    // Free variables range over the locations where an in-service robot offers the skill
    // of every robot node that uses them.
    let uses = free_variable_uses(&task);
    let mut domains: Vec<(String, Vec<String>)> = Vec::new();
    for u in &uses {
        let mut dom: Option<BTreeSet<String>> = None;
        for (_, skill) in &u.constrained_by {
            let at: BTreeSet<String> = robots
                .iter()
                .filter(|r| r.in_service)
                .filter_map(|r| r.skillset.locations(skill))
                .flatten()
                .cloned()
                .collect();
            dom = Some(match dom {
                None => at,
                Some(d) => d.intersection(&at).cloned().collect(),
            });
        }
        let mut dom: Vec<String> = dom
            .unwrap_or_else(|| kb.locations().into_iter().collect())
            .into_iter()
            .collect();
        dom.retain(|l| u.concepts.iter().all(|c| kb.isa(l, c)));
        if dom.is_empty() {
            let skills: Vec<&str> = u.constrained_by.iter().map(|(_, s)| s.as_str()).collect();
            return Err(refusal(
                Stage::Requirements,
                "no_location",
                format!(
                    "No robot in service can {} anywhere, so `{}` has no place.",
                    skills.join(" and "),
                    u.name
                ),
            ));
        }
        domains.push((u.name.clone(), dom));
    }
    let mut bindings: Vec<Binding> = vec![Binding::new()];
    for (name, dom) in &domains {
        bindings = bindings
            .into_iter()
            .flat_map(|b| {
                dom.iter().map(move |l| {
                    let mut b = b.clone();
                    b.insert(name.clone(), l.clone());
                    b
                })
            })
            .collect();
        if bindings.len() > MAX_BINDINGS {
            return Err(refusal(
                Stage::Simulate,
                "too_many_bindings",
                format!("more than {MAX_BINDINGS} placements of free variables"),
            ));
        }
    }

    // Simulate on a copy of the KB, once per binding.
    let opts = SimOptions {
        run: skillmesh_kb_client::run_options(call),
        ..Default::default()
    };
    let mut by_key: BTreeMap<String, Combination> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut traces_total = 0;
    for b in &bindings {
        let bv: BTreeMap<String, Value> = b
            .iter()
            .map(|(k, v)| (k.clone(), Value::String(v.clone())))
            .collect();
        let traces = simulate(&task, &args, &bv, &view, &opts)
            .map_err(|e| refusal(Stage::Simulate, "simulation", e))?;
        for t in traces {
            traces_total += 1;
            match &t.end {
                TraceEnd::Done => {}
                TraceEnd::Exception { message, .. } | TraceEnd::Error { message } => {
                    failures.push((t.label(), message.clone()));
                    continue;
                }
            }
            let requirement = requirement_of(&t);
            let choices: Vec<String> = t.choices.iter().map(|(k, v)| format!("{k}={v}")).collect();
            let rrs: Vec<String> = requirement
                .requirements()
                .iter()
                .map(describe_requirement)
                .collect();
            let key = format!("{} :: {}", choices.join(", "), rrs.join(" "));
            let c = by_key.entry(key).or_insert_with(|| Combination {
                label: String::new(),
                choices: t.choices.clone(),
                requirement: requirement.clone(),
                domains: Domains::new(),
                traces: vec![],
            });
            for (k, v) in b {
                c.domains.entry(k.clone()).or_default().insert(v.clone());
            }
            c.traces.push((b.clone(), t));
        }
    }
    if by_key.is_empty() {
        let (label, why) = failures.first().cloned().unwrap_or_default();
        let mut r = refusal(Stage::Simulate, "simulation_failed", why.clone());
        r.data.insert("path".into(), Value::String(label));
        return Err(r);
    }
    let mut combinations: Vec<Combination> = by_key.into_values().collect();
    for (i, c) in combinations.iter_mut().enumerate() {
        let choices: Vec<String> = c.choices.iter().map(|(k, v)| format!("{k}={v}")).collect();
        c.label = format!(
            "#{} [{}] {} robot requirement(s)",
            i + 1,
            choices.join(", "),
            c.requirement.len()
        );
    }
    let mut actions = BTreeMap::new();
    for c in &combinations {
        for (_, t) in &c.traces {
            for a in &t.actions {
                let w = wire_action(kb, a);
                actions.insert(action_key(&w), w);
            }
        }
    }
    Ok(Prepared {
        call: call.clone(),
        args,
        task,
        itax,
        kb_revision: kb.revision(),
        robots,
        combinations,
        simulation_failures: failures,
        traces_total,
        bindings_total: bindings.len(),
        actions,
    })
}

fn can_do(r: &Robot, skill: &str, location: &str) -> bool {
    r.in_service
        && r.skillset
            .locations(skill)
            .is_some_and(|l| l.contains(location))
}

impl Prepared {
    /// The checks and estimates to put to the adapters: every action of every path for
    /// every in-service robot whose skills allow it there; every segment for every robot
    /// that could do all of it.
    pub fn questions(&self) -> (BTreeSet<CheckKey>, BTreeSet<EstimateKey>) {
        let mut checks = BTreeSet::new();
        let mut estimates = BTreeSet::new();
        for c in &self.combinations {
            for (_, t) in &c.traces {
                for (_, acts) in t.requirements() {
                    let keys: Vec<(String, &str, &str)> = acts
                        .iter()
                        .map(|a| {
                            let loc = a.location.value.as_str().unwrap_or_default();
                            let k = action_key(&WireAction {
                                skill: a.skill.clone(),
                                location: loc.to_string(),
                                inputs: a.inputs.clone(),
                                objects: Default::default(),
                            });
                            (k, a.skill.as_str(), loc)
                        })
                        .collect();
                    for r in &self.robots {
                        let mut all = true;
                        for (k, skill, loc) in &keys {
                            if can_do(r, skill, loc) {
                                checks.insert(CheckKey {
                                    robot: r.id.clone(),
                                    action: k.clone(),
                                });
                            } else {
                                all = false;
                            }
                        }
                        if all && !keys.is_empty() {
                            estimates.insert(EstimateKey {
                                robot: r.id.clone(),
                                actions: keys.iter().map(|(k, _, _)| k.clone()).collect(),
                            });
                        }
                    }
                }
            }
        }
        (checks, estimates)
    }
}

fn keys_of(trace: &Trace, index: usize) -> Vec<String> {
    Combination::segment_actions(trace, index)
        .iter()
        .map(|a| {
            action_key(&WireAction {
                skill: a.skill.clone(),
                location: a.location.value.as_str().unwrap_or_default().to_string(),
                inputs: a.inputs.clone(),
                objects: Default::default(),
            })
        })
        .collect()
}

/// Stages 5–7: match, check, cost, assign.
pub fn decide(
    p: &Prepared,
    answers: &Answers,
    model: &CostModel,
    exhaustive_mode: bool,
) -> Result<Plan, Refusal> {
    let started = std::time::Instant::now();
    let fleet =
        Fleet::new(&p.robots, model).map_err(|e| refusal(Stage::Match, "fleet", e.to_string()))?;
    let mut best: Option<(usize, skillmesh_skills::Candidate)> = None;
    let mut rejected = Vec::new();
    let mut candidates = Vec::new();
    let mut considered = 0u64;
    let mut unsatisfiable = Vec::new();
    for (ci, c) in p.combinations.iter().enumerate() {
        let estimator = |q: &Query<'_>| -> f64 {
            let Some((_, t)) = c.trace_for(&q.binding()) else {
                return f64::INFINITY;
            };
            let key = EstimateKey {
                robot: q.robot.id.clone(),
                actions: keys_of(t, q.index),
            };
            answers
                .estimates
                .get(&key)
                .copied()
                .unwrap_or(f64::INFINITY)
        };
        let check = |q: &Query<'_>| -> Result<(), String> {
            let Some((_, t)) = c.trace_for(&q.binding()) else {
                return Err("no simulated path for this binding".into());
            };
            for k in keys_of(t, q.index) {
                match answers.checks.get(&CheckKey {
                    robot: q.robot.id.clone(),
                    action: k.clone(),
                }) {
                    Some(Ok(())) => {}
                    Some(Err(reason)) => return Err(reason.clone()),
                    None => {
                        return Err(format!(
                            "{} did not answer whether it can do {}",
                            q.robot.id,
                            k.split(':').next().unwrap_or(&k)
                        ))
                    }
                }
            }
            Ok(())
        };
        let m = Matcher {
            fleet: &fleet,
            estimator: &estimator,
            check: &check,
            domains: &c.domains,
        };
        let bound = best
            .as_ref()
            .map(|(_, b)| b.cost.total)
            .unwrap_or(f64::INFINITY);
        let outcome = if exhaustive_mode {
            let mut o = exhaustive(
                &m,
                &c.requirement,
                &ExhaustiveOptions {
                    max_combinations: Some(2_000_000),
                    time_limit: Some(std::time::Duration::from_secs(20)),
                    max_rejections: 100,
                },
            );
            if o.best.as_ref().is_some_and(|b| b.cost.total >= bound) {
                o.best = None;
            }
            o
        } else {
            search(
                &m,
                &c.requirement,
                &SearchOptions {
                    upper_bound: bound,
                    ..Default::default()
                },
            )
        };
        considered += outcome.stats.combinations;
        unsatisfiable.extend(outcome.unsatisfiable.iter().cloned());
        for r in &outcome.rejected {
            rejected.push(Rejection {
                candidate: vec![r.robot.clone()],
                combination: c.label.clone(),
                stage: Stage::Check,
                reason: r.reason.clone(),
            });
        }
        if let Some(b) = outcome.best {
            best = Some((ci, b));
        }
        // The candidate collections (Def. 9), for the explanation.
        let en = candidate_assignments(&fleet, &c.requirement, &c.domains, None, 10_000);
        let cols = candidate_collections(&en.assignments);
        candidates.push(CandidateSet {
            combination: c.label.clone(),
            collections: cols
                .iter()
                .take(MAX_LISTED)
                .map(|cc| cc.collection.0.iter().cloned().collect())
                .collect(),
        });
    }
    let Some((ci, cand)) = best else {
        let why = if let Some(r) = rejected.first() {
            refusal(
                Stage::Check,
                "rejected",
                format!("Every robot that could do it declined: {}", r.reason),
            )
        } else {
            let detail = unsatisfiable
                .first()
                .cloned()
                .unwrap_or_else(|| "no robot collection satisfies the task requirements".into());
            refusal(
                Stage::Match,
                "no_robot",
                format!("No robot (or team of robots) can do this: {detail}."),
            )
        };
        return Err(why);
    };
    let c = &p.combinations[ci];
    let (binding, trace) = c
        .trace_for(&cand.binding)
        .cloned()
        .ok_or_else(|| refusal(Stage::Assign, "internal", "chosen binding has no trace"))?;
    let segs = trace.requirements();
    let mut assignment = BTreeMap::new();
    let mut actions = Vec::new();
    for (i, (_, acts)) in segs.iter().enumerate() {
        let robot = cand.assignment.get(i).cloned().unwrap_or_default();
        let est = answers
            .estimates
            .get(&EstimateKey {
                robot: robot.clone(),
                actions: keys_of(&trace, i),
            })
            .copied()
            .unwrap_or(0.0);
        for a in acts {
            assignment.insert(a.node_id.clone(), robot.clone());
            actions.push(PlannedAction {
                node_id: a.node_id.clone(),
                robot: robot.clone(),
                skill: a.skill.clone(),
                location: a.location.value.as_str().unwrap_or_default().to_string(),
                inputs: a.inputs.clone(),
                estimate_s: est / acts.len().max(1) as f64,
            });
        }
    }
    let cost = CostBreakdown {
        total: cand.cost.total,
        robots: cand
            .cost
            .robots
            .iter()
            .map(|r| RobotCost {
                robot: r.robot.clone(),
                value: r.value.total,
                value_parts: serde_json::to_value(&r.value)
                    .ok()
                    .and_then(|v| serde_json::from_value::<BTreeMap<String, Value>>(v).ok())
                    .unwrap_or_default()
                    .into_iter()
                    .filter_map(|(k, v)| v.as_f64().map(|f| (k, f)))
                    .collect(),
                runtime_s: r.runtime_s,
                queued_s: r.queued_s,
                cost: r.cost,
            })
            .collect(),
    };
    let requirements = p
        .combinations
        .iter()
        .map(|c| RequirementCombination {
            label: c.label.clone(),
            choices: c.choices.clone(),
            robot_requirements: c
                .requirement
                .requirements()
                .iter()
                .map(describe_requirement)
                .collect(),
        })
        .collect();
    for (label, why) in &p.simulation_failures {
        rejected.push(Rejection {
            candidate: vec![],
            combination: label.clone(),
            stage: Stage::Simulate,
            reason: why.clone(),
        });
    }
    let robots: Vec<String> = cand.collection.0.iter().cloned().collect();
    let explanation = vec![
        format!("initialize: {} with {}", p.call.task, serde_json::to_string(&p.args).unwrap_or_default()),
        format!("unfold: task is {} (iTax), {} free-variable binding(s) simulated", p.itax, p.bindings_total),
        format!(
            "simulate: {} execution path(s), {} ruled out by the simulation",
            p.traces_total,
            p.simulation_failures.len()
        ),
        format!(
            "requirements: {} task-requirement combination(s) (selector choices × turnover segments × bindings with distinct requirements)",
            p.combinations.len()
        ),
        format!(
            "match: {} candidate collection(s) in total; {} combination(s) of robots and bindings considered by the {} search",
            candidates.iter().map(|c| c.collections.len()).sum::<usize>(),
            considered,
            if exhaustive_mode { "exhaustive" } else { "pruned" }
        ),
        format!("check: {} robot action(s) rejected by their adapters", rejected.iter().filter(|r| r.stage == Stage::Check).count()),
        format!("assign: {} via {} — cost {:.1}", robots.join(" + "), c.label, cand.cost.total),
    ];
    Ok(Plan {
        plan_id: uuid::Uuid::new_v4(),
        call: p.call.clone(),
        args: p.args.clone(),
        graph: serde_json::to_value(&p.task).expect("task graphs serialize"),
        kb_revision: p.kb_revision,
        itax: p.itax.clone(),
        chosen: Chosen {
            combination: c.label.clone(),
            robots,
            assignment,
            bindings: binding,
            cost,
        },
        actions,
        selector_choices: trace.choices.clone(),
        requirements,
        candidates,
        rejected,
        explanation,
        combinations_considered: considered,
        planning_ms: started.elapsed().as_secs_f64() * 1000.0,
    })
}
