//! Simulation (§6.2.2) and execution paths for the planner (§6.2.3).
//!
//! A task is simulated on an [`Overlay`] of the KB (the KB itself stays untouched): every robot
//! action succeeds with the outputs its skill declares for simulation, its effects are applied
//! so later steps see them, and at every skill selector the simulation forks and explores each
//! alternative. Each finished branch of that exploration is a [`Trace`]: one execution path with
//! its ordered robot actions, their segments (one robot requirement each) and the choices and
//! bindings that produced it.

use crate::kb::{Effect, KbView, KbWorld, Overlay};
use crate::model::{Kind, TaskGraph};
use crate::run::{
    check_arguments, Completion, RobotAction, Run, RunOptions, SegmentInfo, SegmentStart, Step,
};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::sync::Arc;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimOptions {
    pub run: RunOptions,
    /// Bound on the number of traces explored (forks at selectors).
    pub max_traces: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            run: RunOptions::default(),
            max_traces: 4096,
        }
    }
}

/// How a trace ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TraceEnd {
    Done,
    Exception { node: String, message: String },
    Error { message: String },
}

/// One simulated execution path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Selector node id → alternative taken (only selectors that were reached).
    pub choices: BTreeMap<String, String>,
    /// Free-variable bindings of this simulation.
    pub bindings: BTreeMap<String, Value>,
    pub actions: Vec<RobotAction>,
    pub segments: Vec<SegmentInfo>,
    pub said: Vec<String>,
    pub logs: Vec<String>,
    pub effects: Vec<Effect>,
    pub end: TraceEnd,
}

impl Trace {
    /// Segments that hold at least one action, each with its actions in order.
    pub fn requirements(&self) -> Vec<(&SegmentInfo, Vec<&RobotAction>)> {
        self.segments
            .iter()
            .map(|s| {
                (
                    s,
                    self.actions
                        .iter()
                        .filter(|a| a.segment == s.id)
                        .collect::<Vec<_>>(),
                )
            })
            .filter(|(_, a)| !a.is_empty())
            .collect()
    }

    /// Algorithm 1 per segment: the segment's actions aggregated into one robot requirement
    /// (capability → the locations it is needed at), in the vocabulary of `SkillSet`.
    pub fn robot_requirements(&self) -> Vec<(SegmentInfo, skillmesh_proto::SkillSet)> {
        self.requirements()
            .into_iter()
            .map(|(seg, acts)| {
                let mut rr = skillmesh_proto::SkillSet::new();
                for a in acts {
                    rr.add(
                        a.skill.clone(),
                        a.location.value.as_str().map(str::to_string),
                    );
                }
                (seg.clone(), rr)
            })
            .collect()
    }

    /// A one-line explanation: choices, bindings, and segment structure.
    pub fn label(&self) -> String {
        let choices: Vec<String> = self
            .choices
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let bindings: Vec<String> = self
            .bindings
            .iter()
            .map(|(k, v)| format!("{k}={}", crate::eval::display(v)))
            .collect();
        let segs: Vec<String> = self
            .requirements()
            .iter()
            .map(|(seg, acts)| {
                let skills: Vec<String> = acts
                    .iter()
                    .map(|a| format!("{}@{}", a.skill, crate::eval::display(&a.location.value)))
                    .collect();
                let why = match &seg.start {
                    SegmentStart::TaskStart => String::new(),
                    SegmentStart::Turnover { .. } => "after turnover ".into(),
                    SegmentStart::ParallelBranch { branch, .. } => format!("parallel {branch} "),
                    SegmentStart::AfterJoin { .. } => "after join ".into(),
                };
                format!("{why}[{}]", skills.join(" "))
            })
            .collect();
        format!(
            "choices {{{}}} bindings {{{}}}: {} robot segment(s) {}",
            choices.join(", "),
            bindings.join(", "),
            segs.len(),
            segs.join(" | ")
        )
    }
}

/// Simulates an unfolded task with one set of free-variable bindings, forking at selectors.
pub fn simulate(
    task: &TaskGraph,
    args: &BTreeMap<String, Value>,
    bindings: &BTreeMap<String, Value>,
    kb: &dyn KbView,
    opts: &SimOptions,
) -> Result<Vec<Trace>, String> {
    simulate_shared(&Arc::new(task.clone()), args, bindings, kb, opts)
}

/// [`simulate`] of a graph the caller shares (no copy of the graph per simulation).
pub fn simulate_shared(
    task: &Arc<TaskGraph>,
    args: &BTreeMap<String, Value>,
    bindings: &BTreeMap<String, Value>,
    kb: &dyn KbView,
    opts: &SimOptions,
) -> Result<Vec<Trace>, String> {
    explore(task, args, bindings, kb, Overlay::new(kb), opts)
}

/// The simulation proper, in any simulated world (an [`Overlay`], or the symbolic world of
/// [`crate::symbolic`]).
pub(crate) fn explore<W: KbWorld + Clone>(
    task: &Arc<TaskGraph>,
    args: &BTreeMap<String, Value>,
    bindings: &BTreeMap<String, Value>,
    kb: &dyn KbView,
    world: W,
    opts: &SimOptions,
) -> Result<Vec<Trace>, String> {
    let problems = check_arguments(task, args, kb);
    if !problems.is_empty() {
        return Err(problems.join("; "));
    }
    let run = Run::new(
        task.clone(),
        args.clone(),
        bindings.clone(),
        opts.run.clone(),
    )?
    .without_node_states();
    let empty = Trace {
        choices: BTreeMap::new(),
        bindings: bindings.clone(),
        actions: vec![],
        segments: vec![],
        said: vec![],
        logs: vec![],
        effects: vec![],
        end: TraceEnd::Done,
    };
    let mut stack = vec![(run, world, empty)];
    let mut done = Vec::new();
    while let Some((mut run, mut world, mut trace)) = stack.pop() {
        if done.len() + stack.len() >= opts.max_traces {
            return Err(format!(
                "more than {} execution paths; simulation stopped",
                opts.max_traces
            ));
        }
        let end = loop {
            match run.step(&world) {
                Step::Robot { actions } => {
                    let mut failed = None;
                    for a in actions {
                        let outputs = task
                            .skills
                            .get(&a.skill)
                            .map(|s| {
                                s.outputs
                                    .iter()
                                    .map(|(k, o)| (k.clone(), o.simulated.clone()))
                                    .collect()
                            })
                            .unwrap_or_default();
                        let c = Completion {
                            outcome: "success".into(),
                            robot: None,
                            outputs,
                        };
                        let id = a.action_id;
                        trace.actions.push(a);
                        match run.complete(id, c) {
                            Ok(effects) => {
                                for e in effects {
                                    if let Err(m) = world.apply(&e) {
                                        failed = Some(m);
                                    }
                                    trace.effects.push(e);
                                }
                            }
                            Err(m) => failed = Some(m),
                        }
                    }
                    if let Some(m) = failed {
                        break Ok(TraceEnd::Error { message: m });
                    }
                }
                Step::Say { text, .. } => trace.said.push(text),
                Step::Log { message, .. } => trace.logs.push(message),
                Step::Choose {
                    selector,
                    alternatives,
                } => break Err((selector, alternatives)),
                Step::Waiting { .. } => {
                    break Ok(TraceEnd::Error {
                        message: "waiting with nothing pending".into(),
                    })
                }
                Step::Exception(c) => {
                    break Ok(TraceEnd::Exception {
                        node: c.node_id,
                        message: c.message,
                    })
                }
                Step::Done => break Ok(TraceEnd::Done),
                Step::Error { message } => break Ok(TraceEnd::Error { message }),
            }
        };
        let end = match end {
            Ok(end) => end,
            // Fork: each alternative continues on the stack, the first one on this very
            // run (one copy fewer per selector), popped first.
            Err((selector, alternatives)) => {
                for alt in alternatives.iter().skip(1).rev() {
                    let mut r = run.clone();
                    r.choose(&selector, alt)?;
                    let mut t = trace.clone();
                    t.choices.insert(selector.clone(), alt.clone());
                    stack.push((r, world.clone(), t));
                }
                if let Some(first) = alternatives.first() {
                    run.choose(&selector, first)?;
                    trace.choices.insert(selector, first.clone());
                    stack.push((run, world, trace));
                }
                continue;
            }
        };
        trace.segments = run.segments().to_vec();
        trace.end = end;
        done.push(trace);
    }
    Ok(done)
}

/// Simulates once per binding set (the planner enumerates candidate values of free variables).
pub fn simulate_all(
    task: &TaskGraph,
    args: &BTreeMap<String, Value>,
    binding_sets: &[BTreeMap<String, Value>],
    kb: &dyn KbView,
    opts: &SimOptions,
) -> Result<Vec<Trace>, String> {
    let mut out = Vec::new();
    let task = Arc::new(task.clone());
    if binding_sets.is_empty() {
        return simulate_shared(&task, args, &BTreeMap::new(), kb, opts);
    }
    for b in binding_sets {
        out.extend(simulate_shared(&task, args, b, kb, opts)?);
    }
    Ok(out)
}

/// Explains how many execution paths (task-requirement combinations) there are and why.
pub fn explain(traces: &[Trace]) -> String {
    let ok = traces.iter().filter(|t| t.end == TraceEnd::Done).count();
    let mut s = format!("{} execution path(s), {} complete:\n", traces.len(), ok);
    let mut bindings: Vec<&BTreeMap<String, Value>> = traces.iter().map(|t| &t.bindings).collect();
    bindings.dedup();
    if bindings.iter().any(|b| !b.is_empty()) {
        s.push_str(&format!("  {} free-variable binding(s)\n", bindings.len()));
    }
    let mut selectors: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for t in traces {
        for (k, v) in &t.choices {
            let alts = selectors.entry(k).or_default();
            if !alts.contains(&v.as_str()) {
                alts.push(v);
            }
        }
    }
    for (k, alts) in &selectors {
        s.push_str(&format!(
            "  selector {k}: {} alternative(s) ({})\n",
            alts.len(),
            alts.join(", ")
        ));
    }
    for (i, t) in traces.iter().enumerate() {
        let end = match &t.end {
            TraceEnd::Done => String::new(),
            TraceEnd::Exception { node, message } => format!(" — exception at {node}: {message}"),
            TraceEnd::Error { message } => format!(" — error: {message}"),
        };
        s.push_str(&format!("{:>3}. {}{}\n", i + 1, t.label(), end));
    }
    s
}

/// A free variable of an (unfolded) task and the robot nodes whose location or inputs take
/// its value (directly or through copies and call parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FreeVariableUse {
    pub name: String,
    pub declared_in: String,
    pub concepts: Vec<String>,
    /// `(robot node id, skill)`.
    pub constrained_by: Vec<(String, String)>,
}

/// Which free variables a task has and which skill nodes constrain each.
pub fn free_variable_uses(task: &TaskGraph) -> Vec<FreeVariableUse> {
    let mut out = Vec::new();
    for f in &task.free_variables {
        let mut aliases = std::collections::BTreeSet::from([f.name.clone()]);
        loop {
            let before = aliases.len();
            task.root.walk(&mut |n| match &n.kind {
                Kind::Compute { assign, .. } => {
                    for a in assign {
                        if aliases.contains(&format!("{}{}", n.scope, a.value.trim())) {
                            aliases.insert(format!("{}{}", n.scope, a.var));
                        }
                    }
                }
                Kind::Enter {
                    callee_scope, args, ..
                } => {
                    for (p, v) in args {
                        if aliases.contains(&format!("{}{}", n.scope, v.trim())) {
                            aliases.insert(format!("{callee_scope}{p}"));
                        }
                    }
                }
                _ => {}
            });
            if aliases.len() == before {
                break;
            }
        }
        let mut by = Vec::new();
        task.root.walk(&mut |n| {
            if let Kind::Robot(r) = &n.kind {
                let uses = std::iter::once(&r.location)
                    .chain(r.inputs.values())
                    .any(|src| {
                        crate::expr::parse_cached(src)
                            .map(|e| {
                                e.vars()
                                    .iter()
                                    .any(|v| aliases.contains(&format!("{}{v}", n.scope)))
                            })
                            .unwrap_or(false)
                    });
                if uses {
                    by.push((n.id.clone(), r.skill.clone()));
                }
            }
        });
        out.push(FreeVariableUse {
            name: f.name.clone(),
            declared_in: f.declared_in.clone(),
            concepts: f.concepts.clone(),
            constrained_by: by,
        });
    }
    out
}
