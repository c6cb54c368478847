//! Validation of a task library: every problem, each as `file: node <id>: message`.

use crate::expr::{self, Expr};
use crate::library::TaskLibrary;
use crate::model::{Graph, Kind, Problem, TaskGraph};
use petgraph::visit::{Dfs, Reversed};
use serde_json::Value;
use skillmesh_proto::task::{ParamKind, ParameterDef, SkillDef};
use std::collections::{BTreeMap, BTreeSet};

/// Outcome key of a robot node that catches every outcome not named explicitly.
pub const OTHER_OUTCOME: &str = "other";
/// Languages every callable task must speak.
pub const LANGUAGES: &[&str] = &["en", "de"];

/// What validation needs from outside the library.
pub struct Checks<'a> {
    /// Whether a concept name exists in the KB (e.g. `|c| kb.concept_exists(c)`).
    pub concept_exists: &'a dyn Fn(&str) -> bool,
    /// Slot names of a sentence template, or a syntax error.
    pub template_slots: &'a dyn Fn(&str) -> Result<Vec<String>, String>,
}

/// Validates every task of the library (load problems included), sorted by file and node.
pub fn validate_library(lib: &TaskLibrary, checks: &Checks) -> Vec<Problem> {
    let mut out = lib.load_problems.clone();
    for t in lib.tasks.values() {
        out.extend(validate_task(t, lib, checks));
    }
    out
}

/// Checks the skill declarations of a scenario.
pub fn check_skills(file: &str, skills: &BTreeMap<String, SkillDef>) -> Vec<Problem> {
    let mut out = Vec::new();
    for (name, s) in skills {
        let mut p = |m: String| out.push(Problem::new(file, None, format!("skill `{name}`: {m}")));
        if s.outcomes.is_empty() {
            p("declares no outcomes".into());
        }
        let mut known: BTreeSet<&str> = ["robot", "location"].into();
        known.extend(s.inputs.keys().map(String::as_str));
        known.extend(s.outputs.keys().map(String::as_str));
        for (outcome, effects) in &s.effects {
            if !s.outcomes.contains(outcome) {
                p(format!("effects for undeclared outcome `{outcome}`"));
            }
            for (i, e) in effects.iter().enumerate() {
                let ops = [
                    e.set.is_some(),
                    e.add_concept.is_some(),
                    e.remove_concept.is_some(),
                ];
                if ops.iter().filter(|x| **x).count() != 1 {
                    p(format!("effect {} of `{outcome}` needs exactly one of set, add_concept, remove_concept", i + 1));
                }
                if e.set.is_some() != e.value.is_some() {
                    p(format!(
                        "effect {} of `{outcome}`: `set` and `value` go together",
                        i + 1
                    ));
                }
                for (field, src) in [
                    ("instance", Some(&e.instance)),
                    ("value", e.value.as_ref()),
                    ("when", e.when.as_ref()),
                ] {
                    let Some(src) = src else { continue };
                    match expr::parse(src) {
                        Err(err) => p(format!("effect {} of `{outcome}`, {field}: {err}", i + 1)),
                        Ok(x) => {
                            for v in x.vars() {
                                if !known.contains(v.as_str()) {
                                    p(format!("effect {} of `{outcome}` reads `{v}`, which is neither robot, location nor an input/output", i + 1));
                                }
                            }
                        }
                    }
                }
            }
        }
        for (input, d) in &s.inputs {
            if d.kind == ParamKind::Choice && d.values.is_empty() {
                p(format!("choice input `{input}` lists no values"));
            }
        }
    }
    out
}

struct Cx<'a> {
    task: &'a TaskGraph,
    lib: &'a TaskLibrary,
    checks: &'a Checks<'a>,
    out: Vec<Problem>,
    /// Node id → (graph path description) for locating cross-branch edges.
    home: BTreeMap<String, Vec<(String, String)>>,
}

impl Cx<'_> {
    fn err(&mut self, node: Option<&str>, m: impl Into<String>) {
        self.out.push(Problem::new(&self.task.source, node, m));
    }
}

/// Validates one task against the library (skills, subtasks) and the KB concept names.
pub fn validate_task(task: &TaskGraph, lib: &TaskLibrary, checks: &Checks) -> Vec<Problem> {
    let mut cx = Cx {
        task,
        lib,
        checks,
        out: Vec::new(),
        home: BTreeMap::new(),
    };
    let mut counts = BTreeMap::new();
    index_homes(&task.root, &mut Vec::new(), &mut cx.home, &mut counts);
    for (id, n) in counts {
        if n > 1 {
            cx.err(Some(&id), format!("duplicate node id ({n} nodes share it)"));
        }
    }
    check_parameters(&mut cx);
    check_graph(&mut cx, &task.root, &[]);
    let mut start: BTreeSet<String> = task.parameters.iter().map(|p| p.name.clone()).collect();
    start.extend(task.free_variables.iter().map(|f| f.name.clone()));
    let mut ins = BTreeMap::new();
    flow(&task.root, start, &mut ins);
    check_reads(&mut cx, &task.root, &ins);
    cx.out
}

fn index_homes(
    g: &Graph,
    path: &mut Vec<(String, String)>,
    home: &mut BTreeMap<String, Vec<(String, String)>>,
    counts: &mut BTreeMap<String, usize>,
) {
    for (id, n) in &g.nodes {
        home.insert(id.clone(), path.clone());
        *counts.entry(id.clone()).or_insert(0) += 1;
        for b in n.kind.branches() {
            path.push((id.clone(), b.name.clone()));
            index_homes(&b.graph, path, home, counts);
            path.pop();
        }
    }
}

fn check_parameters(cx: &mut Cx) {
    let t = cx.task;
    let entry = t.root.start.clone();
    let entry = (!entry.is_empty()).then_some(entry);
    let at = entry.as_deref();
    let mut seen = BTreeSet::new();
    for p in &t.parameters {
        if !seen.insert(p.name.clone()) {
            cx.err(at, format!("parameter `{}` is declared twice", p.name));
        }
        check_param_def(cx, at, p);
        if t.callable {
            for l in LANGUAGES {
                if !p.ask.contains_key(*l) {
                    cx.err(
                        at,
                        format!("parameter `{}` has no question for language `{l}`", p.name),
                    );
                }
            }
        }
    }
    for f in &t.free_variables {
        if !seen.insert(f.name.clone()) {
            cx.err(
                None,
                format!(
                    "free variable `{}` clashes with a parameter or another free variable",
                    f.name
                ),
            );
        }
        for c in &f.concepts {
            if !(cx.checks.concept_exists)(c) {
                cx.err(
                    None,
                    format!("free variable `{}` names unknown concept `{c}`", f.name),
                );
            }
        }
    }
    if t.callable {
        for l in LANGUAGES {
            if t.templates.get(*l).is_none_or(|v| v.is_empty()) {
                cx.err(
                    at,
                    format!("callable task has no sentence templates for language `{l}`"),
                );
            }
        }
    }
    let names: BTreeSet<&str> = t.parameters.iter().map(|p| p.name.as_str()).collect();
    for (lang, ts) in &t.templates {
        for tpl in ts {
            match (cx.checks.template_slots)(tpl) {
                Err(e) => cx.err(at, format!("template ({lang}) `{tpl}`: {e}")),
                Ok(slots) => {
                    for s in slots {
                        if !names.contains(s.as_str()) {
                            cx.err(
                                at,
                                format!("template ({lang}) `{tpl}` names unknown parameter `{s}`"),
                            );
                        }
                    }
                }
            }
        }
    }
}

fn check_param_def(cx: &mut Cx, at: Option<&str>, p: &ParameterDef) {
    for c in &p.concepts {
        if !(cx.checks.concept_exists)(c) {
            cx.err(
                at,
                format!("parameter `{}` names unknown concept `{c}`", p.name),
            );
        }
    }
    match p.kind {
        ParamKind::Choice if p.values.is_empty() => {
            cx.err(at, format!("choice parameter `{}` lists no values", p.name))
        }
        ParamKind::Instance | ParamKind::Location => {}
        _ if !p.concepts.is_empty() => cx.err(
            at,
            format!(
                "parameter `{}`: concepts only apply to instance and location parameters",
                p.name
            ),
        ),
        _ => {}
    }
    if let Some(d) = &p.default {
        if let Some(m) = literal_mismatch(p, d) {
            cx.err(at, format!("default of parameter `{}`: {m}", p.name));
        }
    }
}

/// Why a literal value cannot be given to a parameter, if it cannot.
pub fn literal_mismatch(p: &ParameterDef, v: &Value) -> Option<String> {
    match (p.kind, v) {
        (_, Value::Null) => None,
        (ParamKind::Number, Value::Number(_)) => None,
        (ParamKind::Boolean, Value::Bool(_)) => None,
        (ParamKind::Choice, Value::String(s)) if p.values.contains(s) => None,
        (ParamKind::Choice, Value::String(s)) => {
            Some(format!("`{s}` is not one of {}", p.values.join(", ")))
        }
        (ParamKind::Instance | ParamKind::Location | ParamKind::Text, Value::String(_)) => None,
        (k, v) => Some(format!("{v} is not a {k:?} value").to_lowercase()),
    }
}

fn parse_in(cx: &mut Cx, node: &str, field: &str, src: &str) -> Option<Expr> {
    match expr::parse(src) {
        Ok(e) => {
            check_concept_literals(cx, node, &e);
            Some(e)
        }
        Err(e) => {
            cx.err(Some(node), format!("{field} `{src}`: {e}"));
            None
        }
    }
}

/// Concept names written literally in `isa`, `nearest` and `instances_of` must exist.
fn check_concept_literals(cx: &mut Cx, node: &str, e: &Expr) {
    let mut names = Vec::new();
    fn walk(e: &Expr, names: &mut Vec<String>) {
        match e {
            Expr::Call(f, args) => {
                let concept_arg = match f.as_str() {
                    "isa" => Some(1),
                    "nearest" | "instances_of" | "fitting" => Some(0),
                    _ => None,
                };
                if let Some(i) = concept_arg {
                    match args.get(i) {
                        Some(Expr::Lit(Value::String(s))) => names.push(s.clone()),
                        Some(Expr::List(xs)) => xs.iter().for_each(|x| {
                            if let Expr::Lit(Value::String(s)) = x {
                                names.push(s.clone())
                            }
                        }),
                        _ => {}
                    }
                }
                args.iter().for_each(|a| walk(a, names));
            }
            Expr::List(xs) => xs.iter().for_each(|x| walk(x, names)),
            Expr::Map(kv) => kv.iter().for_each(|(_, x)| walk(x, names)),
            Expr::Prop(x, _) | Expr::Not(x) | Expr::Neg(x) => walk(x, names),
            Expr::Bin(_, a, b) => {
                walk(a, names);
                walk(b, names)
            }
            Expr::Lit(_) | Expr::Var(_) => {}
        }
    }
    walk(e, &mut names);
    for c in names {
        if !(cx.checks.concept_exists)(&c) {
            cx.err(Some(node), format!("names unknown concept `{c}`"));
        }
    }
}

fn check_texts(
    cx: &mut Cx,
    node: &str,
    field: &str,
    texts: &BTreeMap<String, String>,
    need_languages: bool,
) {
    if need_languages {
        for l in LANGUAGES {
            if !texts.contains_key(*l) {
                cx.err(
                    Some(node),
                    format!("{field} has no text for language `{l}`"),
                );
            }
        }
    }
    for (l, t) in texts {
        if let Err(e) = expr::parse_interpolated(t) {
            cx.err(Some(node), format!("{field} ({l}): {e}"));
        }
    }
}

fn check_graph(cx: &mut Cx, g: &Graph, path: &[(String, String)]) {
    let in_branch = !path.is_empty();
    if in_branch && !g.nodes.contains_key(&g.start) {
        let (c, b) = path.last().cloned().unwrap_or_default();
        cx.err(
            Some(&c),
            format!("branch `{b}` starts at unknown node `{}`", g.start),
        );
    }
    for (id, n) in &g.nodes {
        // transitions
        for (label, t) in n.kind.successors() {
            if t.is_empty() {
                continue;
            }
            if g.nodes.contains_key(&t) {
                if t == cx.task.root.start && !in_branch {
                    cx.err(
                        Some(&t),
                        format!("the entry node has an incoming edge (`{label}` of node `{id}`)"),
                    );
                }
                continue;
            }
            match cx.home.get(&t).cloned() {
                None => cx.err(
                    Some(id),
                    format!(
                        "transition `{label}` targets unknown node `{t}` (the path ends nowhere)"
                    ),
                ),
                Some(other) => {
                    let msg = cross_message(path, &other);
                    cx.err(Some(id), format!("transition `{label}` to `{t}` {msg}"));
                }
            }
        }
        match &n.kind {
            Kind::Robot(r) => check_robot(cx, id, r),
            Kind::Say { text, .. } => check_texts(cx, id, "text", text, cx.task.callable),
            Kind::Exception { text, .. } => check_texts(cx, id, "text", text, false),
            Kind::Log { message, .. } => {
                if let Err(e) = expr::parse_interpolated(message) {
                    cx.err(Some(id), format!("message: {e}"));
                }
            }
            Kind::Compute { assign, .. } => {
                if assign.is_empty() {
                    cx.err(Some(id), "computation node assigns nothing");
                }
                for a in assign {
                    if expr::parse(&a.var)
                        .ok()
                        .and_then(|e| e.as_var().map(str::to_string))
                        .as_deref()
                        != Some(a.var.as_str())
                    {
                        cx.err(Some(id), format!("`{}` is not a variable name", a.var));
                    }
                    parse_in(cx, id, &format!("value of `{}`", a.var), &a.value);
                }
            }
            Kind::If { condition, .. } => {
                parse_in(cx, id, "condition", condition);
            }
            Kind::Call { task, args, .. } => check_call(cx, id, task, args),
            Kind::Selector { branches, .. } | Kind::Parallel { branches, .. } => {
                let mut names = BTreeSet::new();
                for b in branches {
                    if !names.insert(b.name.clone()) {
                        cx.err(Some(id), format!("two branches are named `{}`", b.name));
                    }
                    let mut p = path.to_vec();
                    p.push((id.clone(), b.name.clone()));
                    check_graph(cx, &b.graph, &p);
                    if !b.graph.nodes.values().any(|n| matches!(n.kind, Kind::End)) {
                        cx.err(Some(id), format!("branch `{}` has no end node", b.name));
                    }
                }
                if let Kind::Parallel {
                    continues,
                    inherits,
                    ..
                } = &n.kind
                {
                    for (field, v) in [("continues", continues), ("inherits", inherits)] {
                        if let Some(c) = v {
                            if !names.contains(c) {
                                cx.err(Some(id), format!("`{field}` names unknown branch `{c}`"));
                            }
                        }
                    }
                }
            }
            _ => {}
        }
    }
    check_reachability(cx, g, path);
}

fn cross_message(from: &[(String, String)], to: &[(String, String)]) -> String {
    let common = from.iter().zip(to).take_while(|(a, b)| a == b).count();
    match (from.get(common), to.get(common)) {
        (Some((c1, b1)), Some((c2, b2))) if c1 == c2 => format!(
            "is an edge between branches `{b1}` and `{b2}` of node `{c1}`; edges between branches are not allowed"
        ),
        (Some((c, b)), _) => format!("leaves branch `{b}` of node `{c}`; a branch ends with its own end node"),
        (None, Some((c, b))) => format!("enters branch `{b}` of node `{c}` from outside; a branch is entered only through its node"),
        _ => "crosses graphs".into(),
    }
}

fn check_robot(cx: &mut Cx, id: &str, r: &skillmesh_proto::task::RobotNode) {
    parse_in(cx, id, "location", &r.location);
    for (k, v) in &r.inputs {
        parse_in(cx, id, &format!("input `{k}`"), v);
    }
    let Some(skill) = cx
        .task
        .skills
        .get(&r.skill)
        .or_else(|| cx.lib.skills.get(&r.skill))
        .cloned()
    else {
        let known: Vec<&str> = cx.lib.skills.keys().map(String::as_str).collect();
        cx.err(
            Some(id),
            format!(
                "unknown skill `{}` (declared: {})",
                r.skill,
                known.join(", ")
            ),
        );
        return;
    };
    for k in r.inputs.keys() {
        if !skill.inputs.contains_key(k) {
            cx.err(Some(id), format!("skill `{}` has no input `{k}`", r.skill));
        }
    }
    for (k, d) in &skill.inputs {
        if d.required && d.default.is_none() && !r.inputs.contains_key(k) {
            cx.err(
                Some(id),
                format!("missing input `{k}` of skill `{}`", r.skill),
            );
        }
        // a literal input must suit the declared input type
        if let Some(Ok(Expr::Lit(v))) = r.inputs.get(k).map(|src| expr::parse(src)) {
            let as_param = ParameterDef {
                name: k.clone(),
                kind: d.kind,
                concepts: vec![],
                values: d.values.clone(),
                required: d.required,
                default: None,
                ask: Default::default(),
                description: String::new(),
            };
            if let Some(m) = literal_mismatch(&as_param, &v) {
                cx.err(Some(id), format!("input `{k}` of skill `{}`: {m}", r.skill));
            }
        }
    }
    for (o, var) in &r.outputs {
        if !skill.outputs.contains_key(o) {
            cx.err(Some(id), format!("skill `{}` has no output `{o}`", r.skill));
        }
        if expr::parse(var)
            .ok()
            .and_then(|e| e.as_var().map(str::to_string))
            .as_deref()
            != Some(var.as_str())
        {
            cx.err(
                Some(id),
                format!("output `{o}` must go to a variable name, not `{var}`"),
            );
        }
    }
    for o in r.on.keys() {
        if o != OTHER_OUTCOME && !skill.outcomes.contains(o) {
            cx.err(
                Some(id),
                format!(
                    "outcome `{o}` is not declared by skill `{}` (declared: {})",
                    r.skill,
                    skill.outcomes.join(", ")
                ),
            );
        }
    }
    if !r.on.contains_key(OTHER_OUTCOME) {
        for o in &skill.outcomes {
            if !r.on.contains_key(o) {
                cx.err(
                    Some(id),
                    format!(
                        "missing transition for outcome `{o}` of skill `{}`",
                        r.skill
                    ),
                );
            }
        }
    }
}

fn check_call(cx: &mut Cx, id: &str, task: &str, args: &BTreeMap<String, String>) {
    let parsed: BTreeMap<String, Option<Expr>> = args
        .iter()
        .map(|(k, v)| (k.clone(), parse_in(cx, id, &format!("argument `{k}`"), v)))
        .collect();
    let Some(callee) = cx.lib.tasks.get(task) else {
        cx.err(Some(id), format!("calls unknown task `{task}`"));
        return;
    };
    for (k, e) in &parsed {
        let Some(p) = callee.parameters.iter().find(|p| &p.name == k) else {
            let names: Vec<&str> = callee.parameters.iter().map(|p| p.name.as_str()).collect();
            cx.err(
                Some(id),
                format!(
                    "task `{task}` has no parameter `{k}` (parameters: {})",
                    names.join(", ")
                ),
            );
            continue;
        };
        match e {
            Some(Expr::Lit(v)) => {
                if let Some(m) = literal_mismatch(p, v) {
                    cx.err(Some(id), format!("argument `{k}` of `{task}`: {m}"));
                }
            }
            Some(Expr::Var(v)) => {
                if let Some(mine) = cx.task.parameters.iter().find(|q| &q.name == v) {
                    if !kinds_compatible(mine.kind, p.kind) {
                        cx.err(Some(id), format!(
                            "argument `{k}` of `{task}` expects a {:?} value, but `{v}` is a {:?} parameter",
                            p.kind, mine.kind
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    for p in &callee.parameters {
        if p.required && p.default.is_none() && !args.contains_key(&p.name) {
            cx.err(
                Some(id),
                format!("call of `{task}` lacks required parameter `{}`", p.name),
            );
        }
    }
}

fn kinds_compatible(given: ParamKind, wanted: ParamKind) -> bool {
    use ParamKind::*;
    given == wanted
        || matches!(
            (given, wanted),
            (Location, Instance) | (Instance, Location) | (Choice, Text) | (Text, Choice)
        )
}

fn check_reachability(cx: &mut Cx, g: &Graph, path: &[(String, String)]) {
    let (pg, idx) = g.to_petgraph();
    let Some(&start) = idx.get(&g.start) else {
        return;
    };
    let mut reach = BTreeSet::new();
    let mut dfs = Dfs::new(&pg, start);
    while let Some(n) = dfs.next(&pg) {
        reach.insert(pg[n].clone());
    }
    let mut finishes = BTreeSet::new();
    let rev = Reversed(&pg);
    for (id, n) in &g.nodes {
        // a node with a broken transition is already reported; do not blame its predecessors
        let broken = n
            .kind
            .successors()
            .iter()
            .any(|(_, t)| !g.nodes.contains_key(t));
        if broken
            || matches!(
                n.kind,
                Kind::End | Kind::Exception { .. } | Kind::Fail { .. }
            )
        {
            let mut dfs = Dfs::new(rev, idx[id]);
            while let Some(x) = dfs.next(rev) {
                finishes.insert(pg[x].clone());
            }
        }
    }
    let where_ = match path.last() {
        Some((c, b)) => format!("branch `{b}` of node `{c}`"),
        None => "the entry".to_string(),
    };
    for id in g.nodes.keys() {
        if !reach.contains(id) {
            cx.err(Some(id), format!("unreachable from {where_}"));
        } else if !finishes.contains(id) {
            cx.err(
                Some(id),
                "no path from here reaches an end node (the path ends nowhere)",
            );
        }
    }
}

/// Variables a node writes.
fn writes(kind: &Kind) -> Vec<String> {
    match kind {
        Kind::Compute { assign, .. } => assign.iter().map(|a| a.var.clone()).collect(),
        Kind::Robot(r) => r.outputs.values().cloned().collect(),
        Kind::Call {
            on_exception: Some(h),
            ..
        } => h.var.iter().cloned().collect(),
        _ => vec![],
    }
}

/// May-assigned analysis: records for every node the variables some path may have written
/// before it; returns the set at the graph's end nodes.
fn flow(
    g: &Graph,
    start: BTreeSet<String>,
    ins: &mut BTreeMap<String, BTreeSet<String>>,
) -> BTreeSet<String> {
    let mut local: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut ends = BTreeSet::new();
    if !g.nodes.contains_key(&g.start) {
        return ends;
    }
    local.insert(g.start.clone(), start);
    let mut work = vec![g.start.clone()];
    while let Some(id) = work.pop() {
        let Some(n) = g.nodes.get(&id) else { continue };
        let inset = local[&id].clone();
        let mut out = inset.clone();
        out.extend(writes(&n.kind));
        for b in n.kind.branches() {
            out.extend(flow(&b.graph, inset.clone(), ins));
        }
        if matches!(n.kind, Kind::End) {
            ends.extend(out.iter().cloned());
        }
        for (_, t) in n.kind.successors() {
            if !g.nodes.contains_key(&t) {
                continue;
            }
            let fresh = !local.contains_key(&t);
            let e = local.entry(t.clone()).or_default();
            let before = e.len();
            e.extend(out.iter().cloned());
            if fresh || e.len() != before {
                work.push(t);
            }
        }
    }
    for (id, s) in local {
        ins.entry(id).or_default().extend(s);
    }
    ends
}

fn reads_of(src: &str) -> Vec<String> {
    expr::parse(src).map(|e| e.vars()).unwrap_or_default()
}

fn text_reads(t: &str) -> Vec<String> {
    expr::parse_interpolated(t)
        .map(|ps| {
            ps.iter()
                .flat_map(|p| match p {
                    expr::Piece::Expr(e) => e.vars(),
                    _ => vec![],
                })
                .collect()
        })
        .unwrap_or_default()
}

fn check_reads(cx: &mut Cx, g: &Graph, ins: &BTreeMap<String, BTreeSet<String>>) {
    for (id, n) in &g.nodes {
        for b in n.kind.branches() {
            check_reads(cx, &b.graph, ins);
        }
        let Some(have) = ins.get(id) else { continue }; // unreachable: reported elsewhere
        let mut have = have.clone();
        let mut reads: Vec<String> = Vec::new();
        match &n.kind {
            Kind::Robot(r) => {
                reads.extend(reads_of(&r.location));
                r.inputs.values().for_each(|v| reads.extend(reads_of(v)));
            }
            Kind::Say { text, .. } | Kind::Exception { text, .. } => {
                text.values().for_each(|t| reads.extend(text_reads(t)))
            }
            Kind::Log { message, .. } => reads.extend(text_reads(message)),
            Kind::If { condition, .. } => reads.extend(reads_of(condition)),
            Kind::Call { args, .. } => args.values().for_each(|v| reads.extend(reads_of(v))),
            Kind::Compute { assign, .. } => {
                for a in assign {
                    for v in reads_of(&a.value) {
                        if !have.contains(&v) {
                            cx.err(
                                Some(id),
                                format!("reads variable `{v}` before any path writes it"),
                            );
                        }
                    }
                    have.insert(a.var.clone());
                }
            }
            _ => {}
        }
        let mut seen = BTreeSet::new();
        for v in reads {
            if !have.contains(&v) && seen.insert(v.clone()) {
                cx.err(
                    Some(id),
                    format!("reads variable `{v}` before any path writes it"),
                );
            }
        }
    }
}

/// Slot names of a sentence template, parsed by the project's one template parser.
pub fn nlu_template_slots(template: &str) -> Result<Vec<String>, String> {
    if let Some(at) = glued_group(template) {
        return Err(format!(
            "a group is glued to a word at column {at}: groups are whole words, so `gern[e]` \
             expands to \"gern e\"; write `(gern|gerne)`"
        ));
    }
    skillmesh_proto::template::parse(template)
        .map(|t| t.slots())
        .map_err(|e| e.to_string())
}

/// The 1-based column of a `[`/`(` right after a letter or a `]`/`)` right before one.
fn glued_group(template: &str) -> Option<usize> {
    let cs: Vec<char> = template.chars().collect();
    (0..cs.len()).find_map(|i| {
        let glued = match cs[i] {
            '[' | '(' => i > 0 && cs[i - 1].is_alphanumeric(),
            ']' | ')' => cs.get(i + 1).is_some_and(|c| c.is_alphanumeric()),
            _ => false,
        };
        glued.then_some(i + 1)
    })
}

#[cfg(test)]
mod template_tests {
    use super::*;

    #[test]
    fn a_group_glued_to_a_word_is_refused_with_its_column() {
        let e = nlu_template_slots("bring das gern[e] {object}").unwrap_err();
        assert!(e.contains("column 15"), "{e}");
        assert!(nlu_template_slots("zu[m|r] {object}").is_err());
        assert!(nlu_template_slots("(bring|hol) [mir] {object}").is_ok());
    }
}
