//! The interpreter: a resumable, serializable state machine over an unfolded task.
//!
//! The caller drives it: [`Run::step`] advances until something needs the outside world —
//! robot actions to execute ([`Step::Robot`], several at once inside parallel nodes), speech,
//! a log line, a skill-selector choice nobody fixed yet, or the end. Robot actions are finished
//! with [`Run::complete`], which returns the KB effects the caller applies to its world (the
//! real KB for the executor, an [`crate::Overlay`] for simulation). A `Run` serializes whole
//! (task included), so the executor can journal it and resume after a crash.

use crate::eval::{self, Ctx};
use crate::expr::{self, Expr};
use crate::kb::{Effect, KbView, CARRIER_CONCEPT};
use crate::model::{Graph, Kind, Node, TaskGraph};
use crate::validate::{literal_mismatch, OTHER_OUTCOME};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use skillmesh_proto::task::ParameterDef;
use std::collections::{BTreeMap, BTreeSet};

/// Default bound on executed nodes (turns endless loops into an error).
pub const DEFAULT_MAX_STEPS: u64 = 10_000;

/// A variable's value and, when it is (a copy of) a free variable, that variable's name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Slot {
    pub value: Value,
    pub origin: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunOptions {
    pub max_steps: u64,
    /// Language of speech output and labels.
    pub language: String,
    /// Values of the call's context that expressions read with `context('name')`, e.g.
    /// `worker_location` of the task call.
    #[serde(default)]
    pub context: BTreeMap<String, Value>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            max_steps: DEFAULT_MAX_STEPS,
            language: "en".into(),
            context: BTreeMap::new(),
        }
    }
}

/// A robot node's location as written and as resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LocationTerm {
    /// The expression as written in the task (`location_B`, `destination`, `'shipping'`).
    pub term: String,
    pub value: Value,
    /// The free variable the value comes from, if any (scoped name, e.g. `inspect/location_B`).
    pub free_variable: Option<String>,
}

/// One robot command the caller must execute.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotAction {
    pub action_id: u64,
    pub node_id: String,
    pub skill: String,
    pub location: LocationTerm,
    /// Inputs, evaluated (and skill defaults filled in).
    pub inputs: BTreeMap<String, Value>,
    /// The robot segment: actions of one segment form one robot requirement (§4.2.2).
    pub segment: u32,
}

/// Why a segment began (a turnover, a parallel branch, after a join, or the task start).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SegmentStart {
    TaskStart,
    Turnover { node: String },
    ParallelBranch { node: String, branch: String },
    AfterJoin { node: String },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SegmentInfo {
    pub id: u32,
    pub start: SegmentStart,
}

/// The result of a robot action, reported by the caller.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Completion {
    pub outcome: String,
    /// The robot that acted; `None` in simulation (a placeholder `robot#<segment>` is used).
    pub robot: Option<String>,
    pub outputs: BTreeMap<String, Value>,
}

impl Completion {
    pub fn outcome(name: &str) -> Self {
        Completion {
            outcome: name.into(),
            ..Default::default()
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExceptionContext {
    pub node_id: String,
    pub message: String,
    /// Actions still running when the exception happened.
    pub pending: Vec<RobotAction>,
}

/// What the caller must do next.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "step", rename_all = "snake_case")]
pub enum Step {
    /// Newly issued robot actions; complete each with [`Run::complete`].
    Robot {
        actions: Vec<RobotAction>,
    },
    Say {
        node_id: String,
        text: String,
    },
    Log {
        node_id: String,
        message: String,
    },
    /// A skill selector without a fixed alternative: call [`Run::choose`].
    Choose {
        selector: String,
        alternatives: Vec<String>,
    },
    /// Nothing to do until a pending action completes.
    Waiting {
        pending: Vec<u64>,
    },
    Exception(ExceptionContext),
    Done,
    Error {
        message: String,
    },
}

/// Display status of a node (for drawing and events).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeStatus {
    Waiting,
    Running,
    Finished,
    Failed,
    Disabled,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RunStatus {
    Running,
    Done,
    Exception(ExceptionContext),
    Error(String),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum ThreadState {
    Ready,
    Action(u64),
    Join { children: Vec<usize> },
    Finished,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Thread {
    /// Shared: a thread is copied at every step of [`Run::advance`] and every fork of a
    /// simulation, its path changes only at selectors, branches and ends.
    path: std::sync::Arc<Vec<(String, usize)>>,
    node: String,
    segment: u32,
    state: ThreadState,
    parent: Option<usize>,
    /// For a parallel branch: the branch name.
    branch: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Pending {
    thread: usize,
    action: RobotAction,
}

/// A task run. See the module docs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Shared: the simulation forks a run at every skill selector, and the graph never changes.
    task: std::sync::Arc<TaskGraph>,
    options: RunOptions,
    vars: BTreeMap<String, Slot>,
    bindings: BTreeMap<String, Value>,
    choices: BTreeMap<String, String>,
    threads: Vec<Thread>,
    /// Boxed: a B-tree node holds eleven values inline, and an action is large, so every
    /// first insert allocated and copied kilobytes (a quarter of a simulation step).
    pending: BTreeMap<u64, Box<Pending>>,
    unreported: Vec<u64>,
    status: RunStatus,
    next_action: u64,
    segments: Vec<SegmentInfo>,
    steps: u64,
    node_status: BTreeMap<String, NodeStatus>,
    robots_announced: BTreeSet<u32>,
    /// Actions dropped when a handled exception cancelled their branch (see `take_cancelled`).
    #[serde(default)]
    cancelled: Vec<RobotAction>,
    /// Node states are not kept (a simulation only wants the trace; marking every node of
    /// every alternative not taken was a tenth of its time). Never journaled.
    #[serde(skip)]
    untracked: bool,
}

/// The node `id` in the graph nested at `path`. A free function so that callers holding
/// `&mut Run` can borrow a node from their own `Arc` of the graph instead of cloning it
/// (a selector's node holds whole subgraphs).
fn node_in<'g>(
    task: &'g TaskGraph,
    path: &[(String, usize)],
    id: &str,
) -> Result<&'g Node, String> {
    task.root
        .nested(path)
        .and_then(|g| g.nodes.get(id))
        .ok_or_else(|| format!("transition to unknown node `{id}`"))
}

/// A run's state without its task graph: [`Run::state`]'s form. The fields and their
/// names are [`Run`]'s, so the state plus `"task"` deserializes as a `Run`.
#[derive(Serialize)]
struct RunStateRef<'a> {
    options: &'a RunOptions,
    vars: &'a BTreeMap<String, Slot>,
    bindings: &'a BTreeMap<String, Value>,
    choices: &'a BTreeMap<String, String>,
    threads: &'a Vec<Thread>,
    pending: &'a BTreeMap<u64, Box<Pending>>,
    unreported: &'a Vec<u64>,
    status: &'a RunStatus,
    next_action: u64,
    segments: &'a Vec<SegmentInfo>,
    steps: u64,
    node_status: &'a BTreeMap<String, NodeStatus>,
    robots_announced: &'a BTreeSet<u32>,
    cancelled: &'a Vec<RobotAction>,
}

fn has_calls(g: &Graph) -> Option<String> {
    let mut found = None;
    g.walk(&mut |n| {
        if matches!(n.kind, Kind::Call { .. }) && found.is_none() {
            found = Some(n.id.clone());
        }
    });
    found
}

/// Fills defaults and checks arguments against parameter declarations (no KB needed).
pub fn bind_parameters(
    params: &[ParameterDef],
    args: &BTreeMap<String, Value>,
    task: &str,
) -> Result<BTreeMap<String, Value>, String> {
    for k in args.keys() {
        if !params.iter().any(|p| &p.name == k) {
            return Err(format!("task `{task}` has no parameter `{k}`"));
        }
    }
    let mut out = BTreeMap::new();
    for p in params {
        let v = match args.get(&p.name) {
            Some(v) if !v.is_null() => v.clone(),
            _ => match (&p.default, p.required) {
                (Some(d), _) => d.clone(),
                (None, false) => Value::Null,
                (None, true) => return Err(format!("task `{task}` needs parameter `{}`", p.name)),
            },
        };
        if let Some(m) = literal_mismatch(p, &v) {
            return Err(format!("parameter `{}` of `{task}`: {m}", p.name));
        }
        out.insert(p.name.clone(), v);
    }
    Ok(out)
}

/// Checks arguments against the KB: instance parameters must name instances of their concepts.
pub fn check_arguments(
    task: &TaskGraph,
    args: &BTreeMap<String, Value>,
    kb: &dyn KbView,
) -> Vec<String> {
    let mut out = Vec::new();
    let bound = match bind_parameters(&task.parameters, args, &task.id) {
        Ok(b) => b,
        Err(e) => return vec![e],
    };
    for p in &task.parameters {
        let Some(Value::String(id)) = bound.get(&p.name) else {
            continue;
        };
        if p.concepts.is_empty()
            && !matches!(
                p.kind,
                skillmesh_proto::task::ParamKind::Instance
                    | skillmesh_proto::task::ParamKind::Location
            )
        {
            continue;
        }
        if !kb.instance_exists(id) {
            out.push(format!(
                "parameter `{}`: `{id}` is not known to the knowledge base",
                p.name
            ));
            continue;
        }
        for c in &p.concepts {
            if !kb.isa(id, c) {
                out.push(format!("parameter `{}`: `{id}` is not a {c}", p.name));
            }
        }
    }
    out
}

impl Run {
    /// Starts a run of an unfolded task with arguments and free-variable bindings (scoped names).
    pub fn new(
        task: impl Into<std::sync::Arc<TaskGraph>>,
        args: BTreeMap<String, Value>,
        bindings: BTreeMap<String, Value>,
        options: RunOptions,
    ) -> Result<Run, String> {
        let task: std::sync::Arc<TaskGraph> = task.into();
        if let Some(id) = has_calls(&task.root) {
            return Err(format!(
                "task `{}` is not unfolded (call node `{id}`)",
                task.id
            ));
        }
        for b in bindings.keys() {
            if !task.free_variables.iter().any(|f| &f.name == b) {
                return Err(format!(
                    "`{b}` is not a free variable of task `{}`",
                    task.id
                ));
            }
        }
        let params = bind_parameters(&task.parameters, &args, &task.id)?;
        let mut vars: BTreeMap<String, Slot> = params
            .into_iter()
            .map(|(k, v)| {
                (
                    k,
                    Slot {
                        value: v,
                        origin: None,
                    },
                )
            })
            .collect();
        for f in &task.free_variables {
            if !f.name.contains('/') {
                if let Some(v) = bindings.get(&f.name) {
                    vars.insert(
                        f.name.clone(),
                        Slot {
                            value: v.clone(),
                            origin: Some(f.name.clone()),
                        },
                    );
                }
            }
        }
        let start = task.root.start.clone();
        let mut node_status = BTreeMap::new();
        node_status.insert(start.clone(), NodeStatus::Running);
        Ok(Run {
            task,
            options,
            vars,
            bindings,
            choices: BTreeMap::new(),
            threads: vec![Thread {
                path: Default::default(),
                node: start,
                segment: 0,
                state: ThreadState::Ready,
                parent: None,
                branch: None,
            }],
            pending: BTreeMap::new(),
            unreported: vec![],
            status: RunStatus::Running,
            next_action: 1,
            segments: vec![SegmentInfo {
                id: 0,
                start: SegmentStart::TaskStart,
            }],
            steps: 0,
            node_status,
            robots_announced: BTreeSet::new(),
            cancelled: Vec::new(),
            untracked: false,
        })
    }

    /// Stops keeping node states ([`Run::node_status`] then says nothing): for simulations,
    /// which only read the robot actions and the end.
    pub fn without_node_states(mut self) -> Run {
        self.untracked = true;
        self.node_status.clear();
        self
    }

    fn set_status(&mut self, id: &str, status: NodeStatus) {
        if self.untracked {
            return;
        }
        match self.node_status.get_mut(id) {
            Some(s) => *s = status,
            None => {
                self.node_status.insert(id.to_string(), status);
            }
        }
    }

    pub fn task(&self) -> &TaskGraph {
        &self.task
    }
    pub fn status(&self) -> &RunStatus {
        &self.status
    }
    /// The run's state as JSON without the (large, constant) task graph, for journals
    /// that keep the graph once: insert it again under `"task"` to deserialize a `Run`.
    pub fn state(&self) -> Value {
        serde_json::to_value(RunStateRef {
            options: &self.options,
            vars: &self.vars,
            bindings: &self.bindings,
            choices: &self.choices,
            threads: &self.threads,
            pending: &self.pending,
            unreported: &self.unreported,
            status: &self.status,
            next_action: self.next_action,
            segments: &self.segments,
            steps: self.steps,
            node_status: &self.node_status,
            robots_announced: &self.robots_announced,
            cancelled: &self.cancelled,
        })
        .expect("run state serializes")
    }

    pub fn segments(&self) -> &[SegmentInfo] {
        &self.segments
    }
    pub fn choices(&self) -> &BTreeMap<String, String> {
        &self.choices
    }
    pub fn bindings(&self) -> &BTreeMap<String, Value> {
        &self.bindings
    }
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Status of a node (not yet visited nodes are waiting).
    pub fn node_status(&self, id: &str) -> NodeStatus {
        self.node_status
            .get(id)
            .copied()
            .unwrap_or(NodeStatus::Waiting)
    }
    /// Status of every node of the task (for drawing and job events).
    pub fn node_statuses(&self) -> BTreeMap<String, NodeStatus> {
        let mut out = BTreeMap::new();
        self.task.root.walk(&mut |n| {
            out.insert(n.id.clone(), self.node_status(&n.id));
        });
        out
    }

    /// A variable by its scoped name (`x`, or `<call id>/x` inside an inlined call).
    pub fn variable(&self, name: &str) -> Option<&Value> {
        self.vars.get(name).map(|s| &s.value)
    }
    pub fn variables(&self) -> &BTreeMap<String, Slot> {
        &self.vars
    }
    /// Robot actions that a handled exception cancelled (their parallel branches were inside
    /// the failed call); the executor should stop them. Drains the list.
    pub fn take_cancelled(&mut self) -> Vec<RobotAction> {
        std::mem::take(&mut self.cancelled)
    }

    /// Robot actions issued and not yet completed.
    pub fn pending(&self) -> Vec<RobotAction> {
        self.pending.values().map(|p| p.action.clone()).collect()
    }

    /// Fixes the alternative of a skill selector (before or when it is reached).
    pub fn choose(&mut self, selector: &str, branch: &str) -> Result<(), String> {
        let node = self
            .task
            .find(selector)
            .ok_or_else(|| format!("no node `{selector}`"))?;
        let Kind::Selector { branches, .. } = &node.kind else {
            return Err(format!("node `{selector}` is not a skill selector"));
        };
        if !branches.iter().any(|b| b.name == branch) {
            let names: Vec<&str> = branches.iter().map(|b| b.name.as_str()).collect();
            return Err(format!(
                "selector `{selector}` has no alternative `{branch}` (has: {})",
                names.join(", ")
            ));
        }
        self.choices
            .insert(selector.to_string(), branch.to_string());
        Ok(())
    }

    /// Fixes several selector alternatives at once (the planner's `selector_choices`).
    pub fn choose_all(&mut self, choices: &BTreeMap<String, String>) -> Result<(), String> {
        choices.iter().try_for_each(|(s, b)| self.choose(s, b))
    }

    fn node(&self, path: &[(String, usize)], id: &str) -> Result<&Node, String> {
        node_in(&self.task, path, id)
    }

    fn fail(&mut self, message: String) -> Step {
        self.status = RunStatus::Error(message.clone());
        Step::Error { message }
    }

    /// Advances the run; see [`Step`].
    pub fn step(&mut self, kb: &dyn KbView) -> Step {
        match &self.status {
            RunStatus::Running => {}
            RunStatus::Done => return Step::Done,
            RunStatus::Exception(c) => return Step::Exception(c.clone()),
            RunStatus::Error(m) => return Step::Error { message: m.clone() },
        }
        loop {
            let Some(ti) = self
                .threads
                .iter()
                .position(|t| t.state == ThreadState::Ready)
            else {
                if !self.unreported.is_empty() {
                    let ids = std::mem::take(&mut self.unreported);
                    let actions = ids
                        .iter()
                        .filter_map(|i| self.pending.get(i))
                        .map(|p| p.action.clone())
                        .collect();
                    return Step::Robot { actions };
                }
                if !self.pending.is_empty() {
                    return Step::Waiting {
                        pending: self.pending.keys().copied().collect(),
                    };
                }
                if self.threads[0].state == ThreadState::Finished {
                    self.status = RunStatus::Done;
                    return Step::Done;
                }
                return self.fail("no thread can proceed (internal deadlock)".into());
            };
            self.steps += 1;
            if self.steps > self.options.max_steps {
                let m = format!(
                    "simulation did not terminate after {} steps (endless loop or recursion?)",
                    self.options.max_steps
                );
                return self.fail(m);
            }
            match self.advance(ti, kb) {
                Ok(None) => {}
                Ok(Some(step)) => return step,
                Err(e) => {
                    let at = self.threads[ti].node.clone();
                    return self.fail(format!("node {at}: {e}"));
                }
            }
        }
    }

    fn lookup(&self, scope: &str, name: &str) -> Option<Slot> {
        // Not `format!`: this runs for every variable of every expression evaluated.
        let mut key = String::with_capacity(scope.len() + name.len());
        key.push_str(scope);
        key.push_str(name);
        self.vars.get(&key).cloned()
    }

    fn eval(
        &self,
        scope: &str,
        src: &str,
        kb: &dyn KbView,
    ) -> Result<(Value, Option<String>), String> {
        let e = expr::parse_cached(src).map_err(|e| format!("`{src}`: {e}"))?;
        self.eval_expr(scope, &e, kb)
    }

    fn eval_expr(
        &self,
        scope: &str,
        e: &Expr,
        kb: &dyn KbView,
    ) -> Result<(Value, Option<String>), String> {
        if let Some(v) = e.as_var() {
            return match self.lookup(scope, v) {
                Some(s) => Ok((s.value, s.origin)),
                None => Err(self.missing(scope, v)),
            };
        }
        let get = |n: &str| self.lookup(scope, n).map(|s| s.value);
        let cx = Ctx {
            kb,
            lang: &self.options.language,
            var: &get,
            context: &self.options.context,
        };
        eval::eval(e, &cx).map(|v| (v, None))
    }

    fn missing(&self, scope: &str, v: &str) -> String {
        let full = format!("{scope}{v}");
        if self.task.free_variables.iter().any(|f| f.name == full) {
            format!("free variable `{full}` is not bound")
        } else {
            format!("variable `{v}` has no value")
        }
    }

    fn render(
        &self,
        scope: &str,
        texts: &BTreeMap<String, String>,
        kb: &dyn KbView,
    ) -> Result<String, String> {
        let lang = &self.options.language;
        let Some(t) = texts
            .get(lang)
            .or_else(|| texts.get("en"))
            .or_else(|| texts.values().next())
        else {
            return Ok(String::new());
        };
        self.render_one(scope, t, kb)
    }

    fn render_one(&self, scope: &str, t: &str, kb: &dyn KbView) -> Result<String, String> {
        let pieces = expr::parse_interpolated_cached(t).map_err(|e| e.to_string())?;
        let get = |n: &str| self.lookup(scope, n).map(|s| s.value);
        let cx = Ctx {
            kb,
            lang: &self.options.language,
            var: &get,
            context: &self.options.context,
        };
        eval::render(&pieces, &cx)
    }

    fn goto(&mut self, ti: usize, target: &str) -> Result<(), String> {
        self.node(&self.threads[ti].path, target)?;
        let from = std::mem::replace(&mut self.threads[ti].node, target.to_string());
        if let Some(s) = self.node_status.get_mut(&from) {
            if *s == NodeStatus::Running {
                *s = NodeStatus::Finished
            }
        }
        self.set_status(target, NodeStatus::Running);
        Ok(())
    }

    fn new_segment(&mut self, start: SegmentStart) -> u32 {
        let id = self.segments.len() as u32;
        self.segments.push(SegmentInfo { id, start });
        id
    }

    fn set_var(&mut self, name: String, value: Value, origin: Option<String>) {
        self.vars.insert(name, Slot { value, origin });
    }

    fn advance(&mut self, ti: usize, kb: &dyn KbView) -> Result<Option<Step>, String> {
        let t = self.threads[ti].clone();
        let task = self.task.clone();
        let node = node_in(&task, &t.path, &t.node)?;
        let scope = node.scope.as_str();
        match &node.kind {
            Kind::Entry { next } | Kind::Pass { next } => self.goto(ti, next)?,
            Kind::Turnover { next } => {
                let s = self.new_segment(SegmentStart::Turnover {
                    node: node.id.clone(),
                });
                self.threads[ti].segment = s;
                self.goto(ti, next)?;
            }
            Kind::Say { text, next } => {
                let text = self.render(scope, text, kb)?;
                self.goto(ti, next)?;
                return Ok(Some(Step::Say {
                    node_id: node.id.clone(),
                    text,
                }));
            }
            Kind::Log { message, next } => {
                let message = self.render_one(scope, message, kb)?;
                self.goto(ti, next)?;
                return Ok(Some(Step::Log {
                    node_id: node.id.clone(),
                    message,
                }));
            }
            Kind::Compute { assign, next } => {
                for a in assign {
                    let (v, origin) = self.eval(scope, &a.value, kb)?;
                    self.set_var(format!("{scope}{}", a.var), v, origin);
                }
                self.goto(ti, next)?;
            }
            Kind::If {
                condition,
                then,
                otherwise,
            } => {
                let (v, _) = self.eval(scope, condition, kb)?;
                let Some(b) = v.as_bool() else {
                    return Err(format!(
                        "condition `{condition}` gave `{v}`, not true/false"
                    ));
                };
                self.goto(ti, if b { then } else { otherwise })?;
            }
            Kind::Robot(r) => {
                let skill = self
                    .task
                    .skills
                    .get(&r.skill)
                    .ok_or_else(|| format!("unknown skill `{}`", r.skill))?;
                let (loc, origin) = self.eval(scope, &r.location, kb)?;
                if !loc.is_string() {
                    return Err(format!(
                        "location `{}` of skill `{}` is {}, not a location id",
                        r.location,
                        r.skill,
                        if loc.is_null() {
                            "unknown (null)".to_string()
                        } else {
                            format!("`{loc}`")
                        }
                    ));
                }
                let mut inputs = BTreeMap::new();
                for (k, d) in &skill.inputs {
                    if let Some(d) = &d.default {
                        inputs.insert(k.clone(), d.clone());
                    }
                }
                for (k, src) in &r.inputs {
                    inputs.insert(k.clone(), self.eval(scope, src, kb)?.0);
                }
                let id = self.next_action;
                self.next_action += 1;
                let action = RobotAction {
                    action_id: id,
                    node_id: node.id.clone(),
                    skill: r.skill.clone(),
                    location: LocationTerm {
                        term: r.location.clone(),
                        value: loc,
                        free_variable: origin,
                    },
                    inputs,
                    segment: t.segment,
                };
                self.pending
                    .insert(id, Box::new(Pending { thread: ti, action }));
                self.unreported.push(id);
                self.threads[ti].state = ThreadState::Action(id);
            }
            Kind::Selector { branches, .. } => {
                let Some(choice) = self.choices.get(&node.id).cloned() else {
                    self.steps -= 1;
                    return Ok(Some(Step::Choose {
                        selector: node.id.clone(),
                        alternatives: branches.iter().map(|b| b.name.clone()).collect(),
                    }));
                };
                let idx = branches
                    .iter()
                    .position(|b| b.name == choice)
                    .ok_or_else(|| format!("no alternative `{choice}`"))?;
                for (i, b) in branches.iter().enumerate() {
                    if i != idx && !self.untracked {
                        b.graph.walk(&mut |n| {
                            self.node_status.insert(n.id.clone(), NodeStatus::Disabled);
                        });
                    }
                }
                let start = branches[idx].graph.start.clone();
                std::sync::Arc::make_mut(&mut self.threads[ti].path).push((node.id.clone(), idx));
                self.set_status(&start, NodeStatus::Running);
                self.threads[ti].node = start;
            }
            Kind::Parallel {
                branches, inherits, ..
            } => {
                let mut children = Vec::new();
                for (i, b) in branches.iter().enumerate() {
                    let seg = if inherits.as_deref() == Some(b.name.as_str()) {
                        t.segment
                    } else {
                        self.new_segment(SegmentStart::ParallelBranch {
                            node: node.id.clone(),
                            branch: b.name.clone(),
                        })
                    };
                    let mut path = (*t.path).clone();
                    path.push((node.id.clone(), i));
                    let path = std::sync::Arc::new(path);
                    self.set_status(&b.graph.start, NodeStatus::Running);
                    self.threads.push(Thread {
                        path,
                        node: b.graph.start.clone(),
                        segment: seg,
                        state: ThreadState::Ready,
                        parent: Some(ti),
                        branch: Some(b.name.clone()),
                    });
                    children.push(self.threads.len() - 1);
                }
                self.threads[ti].state = ThreadState::Join { children };
            }
            Kind::Enter {
                task,
                callee_scope,
                args,
                parameters,
                free,
                next,
                ..
            } => {
                self.vars
                    .retain(|k, _| !k.starts_with(callee_scope.as_str()));
                let mut given = BTreeMap::new();
                for (k, src) in args {
                    let (v, origin) = self.eval(scope, src, kb)?;
                    given.insert(k.clone(), (v, origin));
                }
                let plain: BTreeMap<String, Value> = given
                    .iter()
                    .map(|(k, (v, _))| (k.clone(), v.clone()))
                    .collect();
                let bound = bind_parameters(parameters, &plain, task)?;
                for (k, v) in bound {
                    let origin = given.get(&k).and_then(|(_, o)| o.clone());
                    self.set_var(format!("{callee_scope}{k}"), v, origin);
                }
                for f in free {
                    if let Some(v) = self.bindings.get(f).cloned() {
                        self.set_var(f.clone(), v, Some(f.clone()));
                    }
                }
                self.goto(ti, next)?;
            }
            Kind::End => self.end(ti)?,
            Kind::Exception { text, handler } => {
                let message = self.render(scope, text, kb)?;
                self.set_status(&node.id, NodeStatus::Failed);
                if let Some(h) = handler {
                    self.unwind(ti, h, message)?;
                    return Ok(None);
                }
                let ctx = ExceptionContext {
                    node_id: node.id.clone(),
                    message,
                    pending: self.pending(),
                };
                self.status = RunStatus::Exception(ctx.clone());
                return Ok(Some(Step::Exception(ctx)));
            }
            Kind::Fail { message } => return Err(message.clone()),
            Kind::Call { task, .. } => return Err(format!("call of `{task}` was not unfolded")),
        }
        Ok(None)
    }

    /// An exception handled by an enclosing call: cancels the threads started inside the call
    /// and continues at the handler in the caller's graph.
    fn unwind(
        &mut self,
        ti: usize,
        h: &crate::model::Handler,
        message: String,
    ) -> Result<(), String> {
        let mut owner = ti;
        while let Some(p) = self.threads[owner].parent {
            if self.threads[p].path.len() >= h.depth {
                owner = p;
            } else {
                break;
            }
        }
        let descends = |threads: &[Thread], mut t: usize| loop {
            match threads[t].parent {
                Some(p) if p == owner => return true,
                Some(p) => t = p,
                None => return false,
            }
        };
        let cancelled: Vec<usize> = (0..self.threads.len())
            .filter(|t| descends(&self.threads, *t))
            .collect();
        for t in &cancelled {
            self.threads[*t].state = ThreadState::Finished;
        }
        let dropped: Vec<RobotAction> = self
            .pending
            .values()
            .filter(|p| cancelled.contains(&p.thread))
            .map(|p| p.action.clone())
            .collect();
        self.cancelled.extend(dropped);
        self.pending.retain(|_, p| !cancelled.contains(&p.thread));
        let pending = &self.pending;
        self.unreported.retain(|i| pending.contains_key(i));
        if let Some(v) = &h.var {
            self.set_var(v.clone(), Value::String(message), None);
        }
        let th = &mut self.threads[owner];
        std::sync::Arc::make_mut(&mut th.path).truncate(h.depth);
        th.node = h.target.clone();
        th.state = ThreadState::Ready;
        self.node(&self.threads[owner].path, &h.target)?;
        self.set_status(&h.target, NodeStatus::Running);
        Ok(())
    }

    /// An end node: the task's end, a selector branch's end (continue after the selector) or a
    /// parallel branch's end (join when all siblings are done).
    fn end(&mut self, ti: usize) -> Result<(), String> {
        let t = self.threads[ti].clone();
        self.set_status(&t.node, NodeStatus::Finished);
        let Some((container, _)) = t.path.last().cloned() else {
            self.threads[ti].state = ThreadState::Finished;
            return Ok(());
        };
        let parent_path = &t.path[..t.path.len() - 1];
        let task = self.task.clone();
        let cnode = node_in(&task, parent_path, &container)?;
        match &cnode.kind {
            Kind::Selector { next, .. } => {
                std::sync::Arc::make_mut(&mut self.threads[ti].path).pop();
                self.threads[ti].node = container.clone();
                self.goto(ti, next)?;
            }
            Kind::Parallel {
                next, continues, ..
            } => {
                self.threads[ti].state = ThreadState::Finished;
                let parent = t.parent.ok_or("parallel branch without parent thread")?;
                let ThreadState::Join { children } = self.threads[parent].state.clone() else {
                    return Err("parallel join without waiting parent".into());
                };
                if children
                    .iter()
                    .all(|c| self.threads[*c].state == ThreadState::Finished)
                {
                    let seg = match continues {
                        Some(b) => children
                            .iter()
                            .map(|c| &self.threads[*c])
                            .find(|c| c.branch.as_deref() == Some(b.as_str()))
                            .map(|c| c.segment)
                            .ok_or_else(|| format!("`continues` names unknown branch `{b}`"))?,
                        None => self.new_segment(SegmentStart::AfterJoin {
                            node: container.clone(),
                        }),
                    };
                    self.threads[parent].segment = seg;
                    self.threads[parent].state = ThreadState::Ready;
                    self.goto(parent, next)?;
                }
            }
            _ => return Err(format!("`{container}` has no branches")),
        }
        Ok(())
    }

    /// Finishes a robot action with its outcome; returns the skill's effects for that outcome,
    /// which the caller applies to its world before stepping on.
    pub fn complete(&mut self, action_id: u64, c: Completion) -> Result<Vec<Effect>, String> {
        let Some(p) = self.pending.get(&action_id).cloned() else {
            return Err(format!("no pending action {action_id}"));
        };
        let t = &self.threads[p.thread];
        let task = self.task.clone();
        let node = node_in(&task, &t.path, &p.action.node_id)?;
        let Kind::Robot(r) = &node.kind else {
            return Err("action of a non-robot node".into());
        };
        let skill = task
            .skills
            .get(&r.skill)
            .ok_or_else(|| format!("unknown skill `{}`", r.skill))?;
        if !skill.outcomes.contains(&c.outcome) {
            return Err(format!(
                "skill `{}` has no outcome `{}` (declared: {})",
                r.skill,
                c.outcome,
                skill.outcomes.join(", ")
            ));
        }
        let target =
            r.on.get(&c.outcome)
                .or_else(|| r.on.get(OTHER_OUTCOME))
                .cloned()
                .ok_or_else(|| {
                    format!(
                        "node {} has no transition for outcome `{}`",
                        node.id, c.outcome
                    )
                })?;
        // effects
        let mut effects = Vec::new();
        let robot = match &c.robot {
            Some(r) => r.clone(),
            None => {
                let id = format!("robot#{}", p.action.segment);
                if self.robots_announced.insert(p.action.segment) {
                    effects.push(Effect::AddConcept {
                        instance: id.clone(),
                        concept: CARRIER_CONCEPT.into(),
                    });
                }
                id
            }
        };
        // What an effect sees: the inputs, the outputs over them, the robot and the location.
        let robot = Value::String(robot);
        let get = |n: &str| match n {
            "location" => Some(p.action.location.value.clone()),
            "robot" => Some(robot.clone()),
            _ => c.outputs.get(n).or_else(|| p.action.inputs.get(n)).cloned(),
        };
        let no_kb = NoKb;
        let cx = Ctx {
            kb: &no_kb,
            lang: &self.options.language,
            var: &get,
            context: &self.options.context,
        };
        let ev = |src: &str| -> Result<Value, String> {
            let e = expr::parse_cached(src).map_err(|e| format!("effect `{src}`: {e}"))?;
            eval::eval(&e, &cx).map_err(|e| format!("effect `{src}`: {e}"))
        };
        for d in skill.effects.get(&c.outcome).into_iter().flatten() {
            if let Some(w) = &d.when {
                if ev(w)? != Value::Bool(true) {
                    continue;
                }
            }
            let inst = match ev(&d.instance)? {
                Value::String(s) => s,
                Value::Null => continue, // nothing to change (e.g. an optional input left out)
                other => {
                    return Err(format!(
                        "effect instance `{}` gave {other}, not an id",
                        d.instance
                    ))
                }
            };
            if let (Some(prop), Some(v)) = (&d.set, &d.value) {
                effects.push(Effect::SetProperty {
                    instance: inst.clone(),
                    property: prop.clone(),
                    value: ev(v)?,
                });
            }
            if let Some(cn) = &d.add_concept {
                effects.push(Effect::AddConcept {
                    instance: inst.clone(),
                    concept: cn.clone(),
                });
            }
            if let Some(cn) = &d.remove_concept {
                effects.push(Effect::RemoveConcept {
                    instance: inst,
                    concept: cn.clone(),
                });
            }
        }
        // outputs into variables
        for (o, var) in &r.outputs {
            let v = c.outputs.get(o).cloned().unwrap_or(Value::Null);
            self.set_var(format!("{}{var}", node.scope), v, None);
        }
        self.pending.remove(&action_id);
        self.unreported.retain(|i| *i != action_id);
        let ti = p.thread;
        self.threads[ti].state = ThreadState::Ready;
        // a non-success outcome marks the robot node failed (its error transition is taken)
        let status = if c.outcome == "success" {
            NodeStatus::Finished
        } else {
            NodeStatus::Failed
        };
        self.set_status(&node.id, status);
        self.goto(ti, &target)?;
        Ok(effects)
    }
}

/// Effects are computed from the action's own values; they never query the KB.
struct NoKb;
impl KbView for NoKb {
    fn concept_exists(&self, _: &str) -> bool {
        false
    }
    fn instance_exists(&self, _: &str) -> bool {
        false
    }
    fn isa(&self, _: &str, _: &str) -> bool {
        false
    }
    fn property(&self, _: &str, _: &str) -> Option<Value> {
        None
    }
    fn instances_of(&self, _: &str) -> Vec<String> {
        vec![]
    }
    fn label(&self, _: &str, _: &str) -> Option<String> {
        None
    }
}
