//! Loading a scenario's task folder: `skills.yaml` plus one task per top-level `*.yaml` file
//! (subfolders such as `eval/` are ignored). Loading is lenient: every node is parsed on its
//! own so that one bad node does not hide the problems of the others.

use crate::model::{Branch, FreeVariable, Graph, Kind, Node, Problem, Problems, TaskGraph};
use serde_yaml::Value as Yaml;
use skillmesh_proto::task::{BranchDef, NodeDef, SkillDef, SkillLibraryFile, TaskFile, NODE_TYPES};
use std::collections::BTreeMap;
use std::path::Path;

/// Marker of placeholder nodes for nodes that could not be parsed.
const BROKEN: &str = "\u{0}broken";

/// File name of the skill declarations inside a scenario folder.
pub const SKILLS_FILE: &str = "skills.yaml";

/// The tasks and skills of one scenario.
#[derive(Clone, Debug, Default)]
pub struct TaskLibrary {
    pub skills: BTreeMap<String, SkillDef>,
    pub tasks: BTreeMap<String, TaskGraph>,
    /// Problems found while loading (parse errors, duplicate ids, missing transitions...).
    pub load_problems: Vec<Problem>,
}

impl TaskLibrary {
    /// Reads `dir/skills.yaml` and every other top-level `*.yaml` file of `dir` as a task.
    pub fn load_dir(dir: &Path) -> Result<TaskLibrary, Problems> {
        let here = dir.display().to_string();
        let entries = std::fs::read_dir(dir).map_err(|e| {
            Problems(vec![Problem::new(
                &here,
                None,
                format!("cannot read folder: {e}"),
            )])
        })?;
        let mut files: Vec<_> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
            .collect();
        files.sort();
        let mut skills = None;
        let mut tasks = Vec::new();
        let mut problems = Vec::new();
        for p in files {
            let name = p.display().to_string();
            match std::fs::read_to_string(&p) {
                Err(e) => problems.push(Problem::new(&name, None, format!("cannot read: {e}"))),
                Ok(text) if p.file_name().is_some_and(|f| f == SKILLS_FILE) => {
                    skills = Some((name, text))
                }
                Ok(text) => tasks.push((name, text)),
            }
        }
        if skills.is_none() {
            problems.push(Problem::new(&here, None, format!("missing {SKILLS_FILE}")));
        }
        let refs: Vec<(&str, &str)> = tasks
            .iter()
            .map(|(a, b)| (a.as_str(), b.as_str()))
            .collect();
        let mut lib = TaskLibrary::from_sources(
            skills.as_ref().map(|(a, b)| (a.as_str(), b.as_str())),
            &refs,
        );
        problems.append(&mut lib.load_problems);
        lib.load_problems = problems;
        Ok(lib)
    }

    /// Builds a library from texts: `(file name, YAML)`.
    pub fn from_sources(skills: Option<(&str, &str)>, tasks: &[(&str, &str)]) -> TaskLibrary {
        let mut lib = TaskLibrary::default();
        if let Some((file, text)) = skills {
            match serde_yaml::from_str::<SkillLibraryFile>(text) {
                Ok(s) => {
                    lib.load_problems
                        .extend(crate::validate::check_skills(file, &s.skills));
                    lib.skills = s.skills;
                }
                Err(e) => lib
                    .load_problems
                    .push(Problem::new(file, None, e.to_string())),
            }
        }
        for (file, text) in tasks {
            let (task, mut problems) = parse_task(file, text);
            lib.load_problems.append(&mut problems);
            if let Some(mut t) = task {
                if let Some(old) = lib.tasks.get(&t.id) {
                    lib.load_problems.push(Problem::new(
                        file,
                        None,
                        format!("task id `{}` is already defined in {}", t.id, old.source),
                    ));
                    continue;
                }
                t.skills = lib.skills.clone();
                lib.tasks.insert(t.id.clone(), t);
            }
        }
        lib
    }

    pub fn get(&self, id: &str) -> Option<&TaskGraph> {
        self.tasks.get(id)
    }
}

/// Parses one task file leniently into a graph plus the problems found.
pub fn parse_task(file: &str, text: &str) -> (Option<TaskGraph>, Vec<Problem>) {
    let mut problems = Vec::new();
    let mut doc: Yaml = match serde_yaml::from_str(text) {
        Ok(v) => v,
        Err(e) => return (None, vec![Problem::new(file, None, e.to_string())]),
    };
    let Some(map) = doc.as_mapping_mut() else {
        return (
            None,
            vec![Problem::new(file, None, "a task file must be a mapping")],
        );
    };
    let nodes = map.insert(Yaml::from("nodes"), Yaml::Sequence(vec![]));
    let header: TaskFile = match serde_yaml::from_value(doc) {
        Ok(h) => h,
        Err(e) => return (None, vec![Problem::new(file, None, e.to_string())]),
    };
    let node_values = match nodes {
        Some(Yaml::Sequence(s)) => s,
        Some(_) => {
            return (
                None,
                vec![Problem::new(file, None, "`nodes` must be a list")],
            )
        }
        None => return (None, vec![Problem::new(file, None, "missing `nodes`")]),
    };
    let defs = parse_nodes(file, node_values, &mut problems);
    let (graph, entry) = compile(file, &defs, true, None, &mut problems);
    let (parameters, templates) = match entry {
        Some(e) => (e.parameters, e.templates),
        None => (vec![], BTreeMap::new()),
    };
    let task = TaskGraph {
        id: header.id.clone(),
        source: file.to_string(),
        callable: header.callable,
        description: header.description,
        parameters,
        templates,
        free_variables: header
            .free_variables
            .iter()
            .map(|f| FreeVariable {
                name: f.name.clone(),
                declared_in: header.id.clone(),
                concepts: f.concepts.clone(),
            })
            .collect(),
        root: graph,
        skills: BTreeMap::new(),
    };
    (Some(task), problems)
}

fn node_label(v: &Yaml, index: usize) -> String {
    v.get("id")
        .and_then(Yaml::as_str)
        .map(str::to_string)
        .unwrap_or_else(|| format!("#{}", index + 1))
}

/// Parses node values one by one; branches of selector/parallel nodes recursively.
fn parse_nodes(file: &str, values: Vec<Yaml>, problems: &mut Vec<Problem>) -> Vec<NodeDef> {
    // A node that cannot be parsed stays in the graph as a placeholder (an exception node
    // marked broken), so that edges to it resolve and it does not cause follow-up problems.
    let broken = |id: &str| {
        NodeDef::Exception(skillmesh_proto::task::ExceptionNode {
            id: id.to_string(),
            text: [(BROKEN.to_string(), String::new())].into(),
        })
    };
    let mut out = Vec::new();
    for (i, mut v) in values.into_iter().enumerate() {
        let label = node_label(&v, i);
        let ty = v.get("type").and_then(Yaml::as_str).map(str::to_string);
        let Some(ty) = ty else {
            problems.push(Problem::new(file, Some(&label), "missing node `type`"));
            out.push(broken(&label));
            continue;
        };
        if !NODE_TYPES.contains(&ty.as_str()) {
            problems.push(Problem::new(
                file,
                Some(&label),
                format!(
                    "unknown node type `{ty}` (known: {})",
                    NODE_TYPES.join(", ")
                ),
            ));
            out.push(broken(&label));
            continue;
        }
        let mut branches = Vec::new();
        if ty == "selector" || ty == "parallel" {
            if let Some(m) = v.as_mapping_mut() {
                if let Some(Yaml::Sequence(bs)) =
                    m.insert(Yaml::from("branches"), Yaml::Sequence(vec![]))
                {
                    for (bi, mut b) in bs.into_iter().enumerate() {
                        let bname = b
                            .get("name")
                            .and_then(Yaml::as_str)
                            .map(str::to_string)
                            .unwrap_or_else(|| format!("#{}", bi + 1));
                        let inner = b
                            .as_mapping_mut()
                            .and_then(|m| m.insert(Yaml::from("nodes"), Yaml::Sequence(vec![])));
                        match serde_yaml::from_value::<BranchDef>(b) {
                            Ok(mut bd) => {
                                if let Some(Yaml::Sequence(ns)) = inner {
                                    bd.nodes = parse_nodes(file, ns, problems);
                                }
                                branches.push(bd);
                            }
                            Err(e) => problems.push(Problem::new(
                                file,
                                Some(&label),
                                format!("branch `{bname}`: {e}"),
                            )),
                        }
                    }
                }
            }
        }
        match serde_yaml::from_value::<NodeDef>(v) {
            Ok(mut n) => {
                match &mut n {
                    NodeDef::Selector(s) => s.branches = branches,
                    NodeDef::Parallel(p) => p.branches = branches,
                    _ => {}
                }
                out.push(n)
            }
            Err(e) => {
                problems.push(Problem::new(file, Some(&label), e.to_string()));
                out.push(broken(&label));
            }
        }
    }
    out
}

fn target(
    file: &str,
    id: &str,
    field: &str,
    t: &Option<String>,
    problems: &mut Vec<Problem>,
) -> String {
    match t {
        Some(t) => t.clone(),
        None => {
            problems.push(Problem::new(
                file,
                Some(id),
                format!("missing transition `{field}` (the path ends nowhere)"),
            ));
            String::new()
        }
    }
}

/// Turns node definitions into a graph; `top` is the task's own graph (with the entry node),
/// otherwise a branch with `start`.
fn compile(
    file: &str,
    defs: &[NodeDef],
    top: bool,
    start: Option<&str>,
    problems: &mut Vec<Problem>,
) -> (Graph, Option<skillmesh_proto::task::EntryNode>) {
    let mut g = Graph::default();
    let mut entry = None;
    for d in defs {
        let id = d.id().to_string();
        let p = &mut *problems;
        let kind = match d {
            NodeDef::Entry(e) => {
                if !top {
                    p.push(Problem::new(
                        file,
                        Some(&id),
                        "an entry node may only appear at the top of a task, not in a branch",
                    ));
                } else if entry.is_some() {
                    p.push(Problem::new(
                        file,
                        Some(&id),
                        "a task has exactly one entry node; this is a second one",
                    ));
                } else {
                    entry = Some(e.clone());
                    g.start = id.clone();
                }
                Kind::Entry {
                    next: target(file, &id, "next", &e.next, p),
                }
            }
            NodeDef::End(_) => Kind::End,
            NodeDef::Robot(r) => {
                if r.on.is_empty() {
                    p.push(Problem::new(
                        file,
                        Some(&id),
                        "robot node has no outcome transitions (`on`)",
                    ));
                }
                Kind::Robot(r.clone())
            }
            NodeDef::Turnover(t) => Kind::Turnover {
                next: target(file, &id, "next", &t.next, p),
            },
            NodeDef::Say(s) => Kind::Say {
                text: s.text.clone(),
                next: target(file, &id, "next", &s.next, p),
            },
            NodeDef::Compute(c) => Kind::Compute {
                assign: c.assign.clone(),
                next: target(file, &id, "next", &c.next, p),
            },
            NodeDef::If(i) => Kind::If {
                condition: i.condition.clone(),
                then: target(file, &id, "then", &i.then, p),
                otherwise: target(file, &id, "else", &i.otherwise, p),
            },
            NodeDef::Selector(s) => Kind::Selector {
                branches: compile_branches(file, &id, &s.branches, p),
                next: target(file, &id, "next", &s.next, p),
            },
            NodeDef::Parallel(s) => Kind::Parallel {
                branches: compile_branches(file, &id, &s.branches, p),
                continues: s.continues.clone(),
                inherits: s.inherits.clone(),
                next: target(file, &id, "next", &s.next, p),
            },
            NodeDef::Call(c) => Kind::Call {
                task: c.task.clone(),
                args: c.args.clone(),
                next: target(file, &id, "next", &c.next, p),
                on_exception: c.on_exception.as_ref().map(|t| crate::model::Handler {
                    target: t.clone(),
                    depth: 0,
                    var: c.exception_var.clone(),
                }),
            },
            NodeDef::Exception(e) if e.text.contains_key(BROKEN) => Kind::Fail {
                message: "this node could not be loaded".into(),
            },
            NodeDef::Exception(e) => Kind::Exception {
                text: e.text.clone(),
                handler: None,
            },
            NodeDef::Log(l) => Kind::Log {
                message: l.message.clone(),
                next: target(file, &id, "next", &l.next, p),
            },
        };
        if g.nodes.contains_key(&id) {
            problems.push(Problem::new(file, Some(&id), "duplicate node id"));
            continue;
        }
        g.nodes.insert(
            id.clone(),
            Node {
                id,
                scope: String::new(),
                kind,
            },
        );
    }
    if top {
        if entry.is_none() {
            problems.push(Problem::new(file, None, "the task has no entry node"));
        }
    } else if let Some(s) = start {
        g.start = s.to_string();
    }
    (g, entry)
}

fn compile_branches(
    file: &str,
    id: &str,
    defs: &[BranchDef],
    problems: &mut Vec<Problem>,
) -> Vec<Branch> {
    if defs.is_empty() {
        problems.push(Problem::new(file, Some(id), "needs at least one branch"));
    }
    defs.iter()
        .map(|b| Branch {
            name: b.name.clone(),
            graph: compile(file, &b.nodes, false, Some(&b.start), problems).0,
        })
        .collect()
}
