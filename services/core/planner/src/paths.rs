//! Stages 2–4: unfold, simulate per binding of the free variables on a KB copy, and turn
//! the execution paths into task-requirement combinations (§6.2.2–6.2.3).
//!
//! A combination is one way through the skill selectors with the free variables kept
//! symbolic: the simulation has to run with concrete values, so it runs once per binding,
//! and the traces that took the same selector alternatives and have the same robot-node
//! sequence are merged back into one task requirement. An action location that follows
//! the binding (`location_B`, also where the KB copy only knows it as "where the object is
//! now", like the way back of `inspect_object`) becomes the variable again; one that is
//! the same under every binding stays concrete. Traces that cannot be merged so stay
//! separate combinations, one per binding.

use crate::refusal::{join_words, refusal, RefusalExt};
use serde_json::Value;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::planner::{Refusal, Stage};
use skillmesh_proto::TaskCall;
use skillmesh_skills::{Binding, Domains, LocationTerm, Robot, SimpleRequirement, TaskRequirement};
use skillmesh_taskmodel::model::Kind;
use skillmesh_taskmodel::reads::{Reads, Recording};
use skillmesh_taskmodel::run::{Completion, ExceptionContext, Run, RunOptions, SegmentStart, Step};
use skillmesh_taskmodel::simulate::{free_variable_uses, TraceEnd};
use skillmesh_taskmodel::symbolic::{instantiate, simulate_symbolic, Symbol, Verdict};
use skillmesh_taskmodel::{simulate_shared, KbWorld, Overlay, SimOptions, TaskGraph, Trace};
use skillmesh_world::{run_bindings, OntologyView};
use std::collections::{BTreeMap, BTreeSet};

/// How many free-variable bindings are simulated at most.
pub const MAX_BINDINGS: usize = 256;

/// One task-requirement combination (see the module documentation).
#[derive(Clone, Debug)]
pub struct Combination {
    /// `#N`, the start of the label (rejections name combinations by it).
    pub id: String,
    /// `#N` and the selector alternatives.
    pub label: String,
    /// Skill selector → alternative.
    pub choices: BTreeMap<String, String>,
    pub requirement: TaskRequirement,
    /// Per variable of the requirement, the values it was simulated with.
    pub domains: Domains,
    /// Per robot requirement, why its segment starts (task start, turnover, branch).
    pub starts: Vec<String>,
    /// The simulated traces, one per binding.
    pub traces: Vec<(Binding, Trace)>,
    /// Per robot requirement: the requirements with equal content (itself included).
    pub same_content: Vec<Vec<usize>>,
}

impl Combination {
    /// The trace whose binding agrees with `partial` (a requirement's own variables).
    pub fn trace_index(&self, partial: &[(&str, &str)]) -> Option<usize> {
        self.traces.iter().position(|(b, _)| {
            partial
                .iter()
                .all(|(k, v)| b.get(*k).map(String::as_str) == Some(*v))
        })
    }
}

/// What the simulation found.
pub struct Paths {
    pub combinations: Vec<Combination>,
    /// Free variable → the locations it was simulated with.
    pub variables: Vec<(String, Vec<String>)>,
    pub bindings: usize,
    /// Execution paths, one per binding and way through the selectors.
    pub traces: usize,
    /// How many simulations it took to find them (see [`Simulation::explore`]).
    pub simulation_runs: usize,
    /// What the simulations asked the KB: while the answers hold, so do the paths.
    pub reads: Reads,
    /// Execution paths the simulation ruled out: (label, why).
    pub failures: Vec<(String, String)>,
    /// Plain-words account of how the combinations come about.
    pub why: Vec<String>,
}

fn start_text(s: &SegmentStart) -> String {
    match s {
        SegmentStart::TaskStart => "start".into(),
        SegmentStart::Turnover { node } => format!("turnover {node}"),
        SegmentStart::ParallelBranch { node, branch } => format!("parallel {node}/{branch}"),
        SegmentStart::AfterJoin { node } => format!("after join {node}"),
    }
}

/// The location an action takes place at, as text (borrowed when it is text already).
pub(crate) fn location_str(a: &skillmesh_taskmodel::RobotAction) -> std::borrow::Cow<'_, str> {
    match &a.location.value {
        Value::String(s) => std::borrow::Cow::Borrowed(s),
        other => std::borrow::Cow::Owned(other.to_string()),
    }
}

/// Same selector choices and the same robot nodes per segment.
type Shape = (BTreeMap<String, String>, Vec<Vec<(String, String)>>);

fn shape(t: &Trace) -> Shape {
    (
        t.choices.clone(),
        t.requirements()
            .iter()
            .map(|(_, acts)| {
                acts.iter()
                    .map(|a| (a.node_id.clone(), a.skill.clone()))
                    .collect()
            })
            .collect(),
    )
}

type Segments<'t> = Vec<Vec<&'t skillmesh_taskmodel::RobotAction>>;

/// The location term of action `k` of segment `j` over a group of traces (`segs[i]` are
/// trace i's segments), or `None` when its value varies in a way no variable explains.
fn term(
    group: &[(Binding, Trace)],
    segs: &[Segments<'_>],
    j: usize,
    k: usize,
) -> Option<LocationTerm> {
    // Without collecting: this runs for every robot node of every combination.
    let act = |i: usize| segs[i][j][k];
    let first = act(0);
    if let Some(v) = &first.location.free_variable {
        if (1..segs.len()).all(|i| act(i).location.free_variable.as_ref() == Some(v)) {
            return Some(LocationTerm::var(v.clone()));
        }
    }
    if (1..segs.len()).all(|i| act(i).location.value == first.location.value) {
        return Some(LocationTerm::loc(location_str(first).into_owned()));
    }
    let values: Vec<String> = (0..segs.len())
        .map(|i| location_str(act(i)).into_owned())
        .collect();
    let vars: BTreeSet<&String> = group.iter().flat_map(|(b, _)| b.keys()).collect();
    vars.into_iter()
        .find(|v| {
            group
                .iter()
                .zip(&values)
                .all(|((b, _), val)| b.get(*v) == Some(val))
        })
        .map(|v| LocationTerm::var(v.clone()))
}

/// The symbolic requirement of a group, if every location can be expressed.
fn symbolic(group: &[(Binding, Trace)]) -> Option<TaskRequirement> {
    let segs: Vec<Segments<'_>> = group
        .iter()
        .map(|(_, t)| t.requirements().into_iter().map(|(_, a)| a).collect())
        .collect();
    let mut segments = Vec::with_capacity(segs[0].len());
    for (j, acts) in segs[0].iter().enumerate() {
        let mut seg = Vec::with_capacity(acts.len());
        for (k, a) in acts.iter().enumerate() {
            seg.push(SimpleRequirement::at(
                a.skill.clone(),
                term(group, &segs, j, k)?,
            ));
        }
        segments.push(seg);
    }
    Some(skillmesh_skills::task_requirement(&segments))
}

fn combination(group: Vec<(Binding, Trace)>, requirement: TaskRequirement) -> Combination {
    let mut domains = Domains::new();
    for v in requirement.variables() {
        let vals: BTreeSet<String> = group
            .iter()
            .filter_map(|(b, _)| b.get(v).cloned())
            .collect();
        domains.insert(v.to_string(), vals);
    }
    let starts = group[0]
        .1
        .requirements()
        .iter()
        .map(|(s, _)| start_text(&s.start))
        .collect();
    let rrs = requirement.requirements();
    let same_content = rrs
        .iter()
        .map(|a| (0..rrs.len()).filter(|&j| &rrs[j] == a).collect())
        .collect();
    Combination {
        id: String::new(),
        label: String::new(),
        choices: group[0].1.choices.clone(),
        same_content,
        requirement,
        domains,
        starts,
        traces: group,
    }
}

/// Where a free variable may point: where in-service robots offer every skill of the robot
/// nodes that use it, among the instances of its concepts.
pub fn domains_of(
    task: &TaskGraph,
    kb: &KnowledgeBase,
    robots: &[Robot],
) -> Result<Vec<(String, Vec<String>)>, Refusal> {
    let mut out = Vec::new();
    for u in free_variable_uses(task) {
        let skills: BTreeSet<&str> = u.constrained_by.iter().map(|(_, s)| s.as_str()).collect();
        let mut dom: Option<BTreeSet<String>> = None;
        let mut lacking = Vec::new();
        for skill in &skills {
            let at: BTreeSet<String> = robots
                .iter()
                .filter(|r| r.in_service)
                .filter_map(|r| r.skillset.locations(skill))
                .flatten()
                .cloned()
                .collect();
            if at.is_empty() {
                lacking.push(skill.to_string());
            }
            dom = Some(match dom {
                None => at,
                Some(d) => d.intersection(&at).cloned().collect(),
            });
        }
        let mut dom: Vec<String> = dom
            .unwrap_or_else(|| kb.locations().into_iter().collect())
            .into_iter()
            .filter(|l| u.concepts.iter().all(|c| kb.isa(l, c)))
            .collect();
        dom.sort();
        if dom.is_empty() {
            let named = if lacking.is_empty() {
                skills.iter().map(|s| s.to_string()).collect::<Vec<_>>()
            } else {
                lacking.clone()
            };
            let could: Vec<String> = robots
                .iter()
                .filter(|r| !r.in_service && named.iter().any(|s| r.skillset.has(s)))
                .map(|r| r.id.clone())
                .collect();
            let (en_why, de_why) = if could.is_empty() {
                (String::new(), String::new())
            } else {
                (
                    format!(
                        " ({} could, but {} out of service or not on the bus)",
                        join_words(&could, "and"),
                        if could.len() == 1 {
                            "it is"
                        } else {
                            "they are"
                        }
                    ),
                    format!(
                        " ({} könnte es, ist aber außer Betrieb oder nicht erreichbar)",
                        join_words(&could, "und")
                    ),
                )
            };
            let en = format!(
                "No robot can {} anywhere the task could take place{en_why}, so there is no place for {}.",
                join_words(&named, "and"),
                u.name
            );
            let de = format!(
                "Kein Roboter kann irgendwo {}{de_why}, daher gibt es keinen Ort für {}.",
                join_words(&named, "und"),
                u.name
            );
            return Err(refusal(Stage::Requirements, "no_robot", en, de)
                .with_data("variable", u.name.clone())
                .with_data("skills", named)
                .with_data("unavailable", could));
        }
        out.push((u.name.clone(), dom));
    }
    Ok(out)
}

/// How the free variables are simulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exploration {
    /// Symbolically where that is sound, per binding where not (the default).
    Symbolic,
    /// Once per binding, as the thesis does: the reference the symbolic way is tested against.
    PerBinding,
}

/// What every simulation of one planning call shares.
struct Simulation<'s> {
    task: &'s std::sync::Arc<TaskGraph>,
    args: &'s BTreeMap<String, Value>,
    view: &'s dyn skillmesh_taskmodel::KbView,
    opts: &'s SimOptions,
    how: Exploration,
}

impl Simulation<'_> {
    /// The traces of every binding that extends `fixed` over the `open` variables, pushed to
    /// `out` (in no particular order); returns how many simulations that took.
    ///
    /// The open variables are simulated symbolically (`skillmesh_taskmodel::symbolic`): one
    /// run stands for all their values when nothing in it looked at them. The values a run
    /// compared a variable with are split off and explored on their own; a run that depended
    /// on the variables otherwise is redone per binding.
    fn explore(
        &self,
        mut fixed: Binding,
        mut open: Vec<Symbol>,
        out: &mut Vec<(Binding, Vec<Trace>)>,
    ) -> Result<usize, String> {
        // A variable with one value is no variable.
        open.retain(|s| match s.domain.as_slice() {
            [one] => {
                fixed.insert(s.variable.clone(), one.clone());
                false
            }
            _ => true,
        });
        if open.iter().any(|s| s.domain.is_empty()) {
            return Ok(0);
        }
        if open.is_empty() {
            let ts = simulate_shared(
                self.task,
                self.args,
                &run_bindings(&fixed),
                self.view,
                self.opts,
            )?;
            out.push((fixed, ts));
            return Ok(1);
        }
        let (ts, verdict) = match self.how {
            Exploration::Symbolic => simulate_symbolic(
                self.task,
                self.args,
                &run_bindings(&fixed),
                &open,
                self.view,
                self.opts,
            )?,
            Exploration::PerBinding => (Vec::new(), Verdict::Opaque { why: String::new() }),
        };
        let mut runs = usize::from(self.how == Exploration::Symbolic);
        match verdict {
            Verdict::Generic { except } => {
                // The run is right wherever no variable takes a value it was compared with.
                let covered: Vec<Symbol> = open
                    .iter()
                    .map(|s| Symbol {
                        variable: s.variable.clone(),
                        domain: s
                            .domain
                            .iter()
                            .filter(|v| !except.get(&s.variable).is_some_and(|e| e.contains(*v)))
                            .cloned()
                            .collect(),
                    })
                    .collect();
                let covered_bindings = every_binding(&fixed, &covered);
                let last = covered_bindings.len().saturating_sub(1);
                let mut ts = Some(ts);
                for (i, b) in covered_bindings.into_iter().enumerate() {
                    let values: BTreeMap<String, String> = open
                        .iter()
                        .map(|s| (s.variable.clone(), b[&s.variable].clone()))
                        .collect();
                    // The last binding takes the run's own traces instead of copies.
                    let own = if i == last { ts.take() } else { ts.clone() };
                    let traces = own.unwrap_or_default();
                    out.push((
                        b,
                        traces
                            .into_iter()
                            .map(|t| instantiate(t, &values))
                            .collect(),
                    ));
                }
                // The rest, split by the first variable that takes a compared value: the
                // variables before it keep to their covered values, the ones after are free.
                for (i, s) in open.iter().enumerate() {
                    for value in except.get(&s.variable).into_iter().flatten() {
                        let mut apart = fixed.clone();
                        apart.insert(s.variable.clone(), value.clone());
                        let rest: Vec<Symbol> =
                            covered[..i].iter().chain(&open[i + 1..]).cloned().collect();
                        runs += self.explore(apart, rest, out)?;
                    }
                }
            }
            Verdict::Opaque { .. } => {
                for b in every_binding(&fixed, &open) {
                    let ts = simulate_shared(
                        self.task,
                        self.args,
                        &run_bindings(&b),
                        self.view,
                        self.opts,
                    )?;
                    out.push((b, ts));
                    runs += 1;
                }
            }
        }
        Ok(runs)
    }
}

/// `fixed` extended by every combination of the open variables' values.
fn every_binding(fixed: &Binding, open: &[Symbol]) -> Vec<Binding> {
    let mut all = vec![fixed.clone()];
    for s in open {
        all = all
            .into_iter()
            .flat_map(|b| {
                s.domain.iter().map(move |v| {
                    let mut b = b.clone();
                    b.insert(s.variable.clone(), v.clone());
                    b
                })
            })
            .collect();
    }
    all
}

/// Simulates the unfolded task for every binding and builds the combinations.
/// `variables`: the free variables with the locations to simulate (see [`domains_of`]).
pub fn paths(
    call: &TaskCall,
    task: &std::sync::Arc<TaskGraph>,
    args: &BTreeMap<String, Value>,
    kb: &KnowledgeBase,
    variables: Vec<(String, Vec<String>)>,
) -> Result<Paths, Refusal> {
    paths_by(call, task, args, kb, variables, Exploration::Symbolic)
}

/// [`paths`], simulating the free variables as `how` says.
pub fn paths_by(
    call: &TaskCall,
    task: &std::sync::Arc<TaskGraph>,
    args: &BTreeMap<String, Value>,
    kb: &KnowledgeBase,
    variables: Vec<(String, Vec<String>)>,
    how: Exploration,
) -> Result<Paths, Refusal> {
    let mut bindings = 1usize;
    for (_, dom) in &variables {
        bindings = bindings.saturating_mul(dom.len());
        if bindings > MAX_BINDINGS {
            return Err(refusal(
                Stage::Simulate,
                "too_many_bindings",
                format!("The free variables can be placed in more than {MAX_BINDINGS} ways; I cannot try them all."),
                format!("Die freien Variablen lassen sich auf mehr als {MAX_BINDINGS} Arten belegen; so viele kann ich nicht prüfen."),
            ));
        }
    }
    let base = OntologyView(kb);
    let view = Recording::new(&base);
    let opts = SimOptions {
        run: skillmesh_world::run_options(call),
        ..Default::default()
    };
    let mut groups: Vec<Vec<(Binding, Trace)>> = Vec::new();
    let mut index: foldhash::HashMap<Shape, usize> = Default::default();
    let mut failures: Vec<(String, String, Binding, Trace)> = Vec::new();
    let mut traces = 0;
    let sim = Simulation {
        task,
        args,
        view: &view,
        opts: &opts,
        how,
    };
    let mut simulated = Vec::with_capacity(bindings);
    let open: Vec<Symbol> = variables
        .iter()
        .map(|(name, dom)| Symbol {
            variable: name.clone(),
            domain: dom.clone(),
        })
        .collect();
    let runs = sim
        .explore(Binding::new(), open, &mut simulated)
        .map_err(|e| {
            refusal(
                Stage::Simulate,
                "simulation",
                format!("The task cannot be simulated: {e}."),
                format!("Die Aufgabe lässt sich nicht simulieren: {e}."),
            )
        })?;
    // The order of the per-binding simulation (first variable outermost), so that groups,
    // labels and explanations do not depend on how the bindings were simulated.
    let position = |b: &Binding| -> Vec<usize> {
        variables
            .iter()
            .map(|(name, dom)| {
                b.get(name)
                    .and_then(|v| dom.iter().position(|d| d == v))
                    .unwrap_or(usize::MAX)
            })
            .collect()
    };
    simulated.sort_by_cached_key(|(b, _)| position(b));
    let reads = view.into_reads();
    for (b, ts) in simulated {
        for t in ts {
            traces += 1;
            match &t.end {
                TraceEnd::Done => {}
                TraceEnd::Exception { message, .. } | TraceEnd::Error { message } => {
                    failures.push((t.label(), message.clone(), b.clone(), t));
                    continue;
                }
            }
            let next = groups.len();
            let i = *index.entry(shape(&t)).or_insert(next);
            if i == next {
                groups.push(Vec::new());
            }
            groups[i].push((b.clone(), t));
        }
    }
    if groups.is_empty() {
        return Err(simulation_refusal(call, task, args, kb, &failures));
    }
    // In the order of their shapes, so that combinations are numbered the same every time.
    let mut order: Vec<(Shape, usize)> = index.into_iter().collect();
    order.sort_unstable_by(|a, b| a.0.cmp(&b.0));
    let mut combinations = Vec::new();
    for group in order
        .into_iter()
        .map(|(_, i)| std::mem::take(&mut groups[i]))
    {
        match symbolic(&group) {
            Some(req) => combinations.push(combination(group, req)),
            None => {
                for one in group {
                    let single = vec![one];
                    let req = symbolic(&single).expect("a single trace is always expressible");
                    combinations.push(combination(single, req));
                }
            }
        }
    }
    for (i, c) in combinations.iter_mut().enumerate() {
        let choices: Vec<String> = c.choices.iter().map(|(k, v)| format!("{k}={v}")).collect();
        c.id = format!("#{}", i + 1);
        c.label = format!("{} {}", c.id, choices.join(" "));
        // A turnover splits the path: the robot may change there or not
        // (Definition 9 lets one robot serve both sides), so that alternative stays "open"
        // until the assignment; the plan's explanation says how each was resolved.
        let turnovers: Vec<String> = c.traces[0]
            .1
            .segments
            .iter()
            .filter_map(|s| match &s.start {
                SegmentStart::Turnover { node } => Some(format!("turnover {node}")),
                _ => None,
            })
            .collect();
        for t in turnovers {
            c.choices.insert(t, "open".into());
        }
    }
    let why = explain_counts(&combinations, &variables, bindings, traces);
    Ok(Paths {
        combinations,
        variables,
        bindings,
        traces,
        simulation_runs: runs,
        reads,
        failures: failures.into_iter().map(|(l, m, _, _)| (l, m)).collect(),
        why,
    })
}

/// Why there are as many combinations as there are: the alternatives per call site
/// (selectors grouped by the scope of the inlined call they belong to) multiply.
fn explain_counts(
    combinations: &[Combination],
    variables: &[(String, Vec<String>)],
    bindings: usize,
    traces: usize,
) -> Vec<String> {
    let mut scopes: BTreeMap<String, BTreeSet<Vec<(String, String)>>> = BTreeMap::new();
    for c in combinations {
        let mut per: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
        for (k, v) in &c.traces[0].1.choices {
            let (scope, local) = match k.rfind('/') {
                Some(i) => (k[..i].to_string(), k[i + 1..].to_string()),
                None => ("(task)".to_string(), k.clone()),
            };
            per.entry(scope).or_default().push((local, v.clone()));
        }
        for (s, tuple) in per {
            scopes.entry(s).or_default().insert(tuple);
        }
    }
    let mut out = Vec::new();
    let mut factors = Vec::new();
    for (scope, alts) in &scopes {
        factors.push(alts.len().to_string());
        let list: Vec<String> = alts
            .iter()
            .map(|t| {
                t.iter()
                    .map(|(k, v)| format!("{k}={v}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect();
        out.push(format!(
            "call site `{scope}`: {} alternative(s) through its skill selectors: {}",
            alts.len(),
            list.join("; ")
        ));
    }
    let product: usize = scopes.values().map(|a| a.len()).product();
    let vars: Vec<String> = variables
        .iter()
        .map(|(v, d)| format!("{v} ∈ {{{}}}", d.join(", ")))
        .collect();
    out.push(format!(
        "{} task-requirement combination(s) = {} (alternatives per call site multiplied{}); free variables stay symbolic{}; {} binding(s) × combinations = {} simulated execution path(s)",
        combinations.len(),
        if factors.is_empty() { "1".to_string() } else { factors.join(" × ") },
        if product == combinations.len() { "" } else { ", some split per binding or ruled out" },
        if vars.is_empty() { String::new() } else { format!(" ({})", vars.join(", ")) },
        bindings,
        traces
    ));
    out
}

/// Replays one execution path (its choices, its binding) in `language` up to its exception;
/// returns the exception and the run (for the variables at that point).
fn replay(
    task: &TaskGraph,
    args: &BTreeMap<String, Value>,
    binding: &Binding,
    choices: &BTreeMap<String, String>,
    options: RunOptions,
    kb: &KnowledgeBase,
) -> Option<(ExceptionContext, Run)> {
    let mut run = Run::new(task.clone(), args.clone(), run_bindings(binding), options).ok()?;
    run.choose_all(choices).ok()?;
    let view = OntologyView(kb);
    let mut world = Overlay::new(&view);
    for _ in 0..100_000 {
        match run.step(&world) {
            Step::Robot { actions } => {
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
                    for e in run.complete(a.action_id, c).ok()? {
                        world.apply(&e).ok()?;
                    }
                }
            }
            Step::Exception(ctx) => return Some((ctx, run)),
            Step::Choose { .. } | Step::Waiting { .. } | Step::Done | Step::Error { .. } => {
                return None
            }
            Step::Say { .. } | Step::Log { .. } => {}
        }
    }
    None
}

/// Names interpolated in a text (`{object}` → `object`), identifiers only.
fn named(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find('{') {
        let after = &rest[open + 1..];
        let Some(close) = after.find('}') else { break };
        let name = after[..close].trim();
        if !name.is_empty()
            && name.chars().all(|c| c.is_alphanumeric() || c == '_')
            && !out.iter().any(|n| n == name)
        {
            out.push(name.to_string());
        }
        rest = &after[close + 1..];
    }
    out
}

/// The top-level parameter a scoped variable is a copy of (through call arguments and
/// plain assignments), if any.
fn parameter_of(task: &TaskGraph, scoped: &str) -> Option<String> {
    for p in &task.parameters {
        let mut aliases = BTreeSet::from([p.name.clone()]);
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
                    for (k, v) in args {
                        if aliases.contains(&format!("{}{}", n.scope, v.trim())) {
                            aliases.insert(format!("{callee_scope}{k}"));
                        }
                    }
                }
                _ => {}
            });
            if aliases.len() == before {
                break;
            }
        }
        if aliases.contains(scoped) {
            return Some(p.name.clone());
        }
    }
    None
}

/// A refusal for a task whose every path fails in the simulation. An exception node's id
/// (its last part) is the cause, its sentence the message (English and German), and the
/// values it names are the data; when it names `expected`, the parameter that value came
/// from is the one at fault.
fn simulation_refusal(
    call: &TaskCall,
    task: &TaskGraph,
    args: &BTreeMap<String, Value>,
    kb: &KnowledgeBase,
    failures: &[(String, String, Binding, Trace)],
) -> Refusal {
    let Some((label, message, binding, trace)) = failures
        .iter()
        .find(|f| matches!(f.3.end, TraceEnd::Exception { .. }))
        .or_else(|| failures.first())
    else {
        return refusal(
            Stage::Simulate,
            "no_path",
            "The task has no execution path.",
            "Die Aufgabe hat keinen Ausführungspfad.",
        );
    };
    let TraceEnd::Exception { node, .. } = &trace.end else {
        return refusal(
            Stage::Simulate,
            "simulation_failed",
            format!("The simulation of the task failed: {message}."),
            format!("Die Simulation der Aufgabe ist gescheitert: {message}."),
        )
        .with_data("path", label.clone());
    };
    let cause = node.rsplit('/').next().unwrap_or(node).to_string();
    let options = |lang: &str| RunOptions {
        language: lang.into(),
        ..skillmesh_world::run_options(call)
    };
    let en = replay(task, args, binding, &trace.choices, options("en"), kb);
    let de = replay(task, args, binding, &trace.choices, options("de"), kb);
    let en_text = en
        .as_ref()
        .map(|(c, _)| c.message.clone())
        .unwrap_or_else(|| message.clone());
    let de_text = de
        .as_ref()
        .map(|(c, _)| c.message.clone())
        .unwrap_or_else(|| message.clone());
    let mut r = refusal(Stage::Simulate, &cause, en_text, de_text)
        .with_data("node", node.clone())
        .with_data("path", label.clone());
    if let (Some((_, run)), Some(n)) = (&en, task.find(node)) {
        if let Kind::Exception { text, .. } = &n.kind {
            let mut names: Vec<String> = Vec::new();
            for t in text.values() {
                for name in named(t) {
                    if !names.contains(&name) {
                        names.push(name);
                    }
                }
            }
            for name in &names {
                if let Some(v) = run.variable(&format!("{}{name}", n.scope)) {
                    r.data.insert(name.clone(), v.clone());
                }
            }
            let fault = if names.iter().any(|n| n == "expected") {
                parameter_of(task, &format!("{}expected", n.scope))
            } else {
                names
                    .iter()
                    .find_map(|name| parameter_of(task, &format!("{}{name}", n.scope)))
            };
            r.parameter = fault;
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_in_texts_are_identifiers_once() {
        assert_eq!(
            named("The {object} is not in the {expected}, it is at the {actual}. {object} {a + b}"),
            vec!["object", "expected", "actual"]
        );
        assert!(named("no names").is_empty());
    }
}
