//! The in-memory task graph: nodes keyed by id, selector/parallel branches as nested graphs.
//!
//! One type serves both a task as written (it may contain `call` nodes) and an unfolded task
//! (calls replaced by `enter` + the callee's nodes, §6.2.2). Every node carries the variable
//! scope it runs in (`""` for the task itself, `"<call id>/"` for an inlined call), so an
//! unfolded graph needs no rewriting of expressions: variable `x` of a node with scope `s`
//! lives in the run's memory as `s` + `x`.

use serde::{Deserialize, Serialize};
use skillmesh_proto::task::{Assignment, ParameterDef, RobotNode, SkillDef, Texts};
use std::collections::BTreeMap;
use std::fmt;

/// A problem found while loading, validating or unfolding; displays as `file: node <id>: message`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Problem {
    pub file: String,
    pub node: Option<String>,
    pub message: String,
}

impl Problem {
    pub fn new(file: &str, node: Option<&str>, message: impl Into<String>) -> Self {
        Problem {
            file: file.into(),
            node: node.map(str::to_string),
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.node {
            Some(n) => write!(f, "{}: node {}: {}", self.file, n, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

/// A list of problems that is also an error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problems(pub Vec<Problem>);

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Problems {}

/// A free variable: scoped name, the task that declared it, concept constraints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FreeVariable {
    pub name: String,
    pub declared_in: String,
    pub concepts: Vec<String>,
}

/// A task graph (as written or unfolded).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskGraph {
    pub id: String,
    /// File the task came from (for messages).
    pub source: String,
    pub callable: bool,
    pub description: String,
    pub parameters: Vec<ParameterDef>,
    pub templates: BTreeMap<String, Vec<String>>,
    pub free_variables: Vec<FreeVariable>,
    pub root: Graph,
    /// Skill declarations the graph's robot nodes refer to (copied in, so a run is
    /// self-contained when journaled).
    pub skills: BTreeMap<String, SkillDef>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Graph {
    pub start: String,
    pub nodes: BTreeMap<String, Node>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    pub id: String,
    /// Variable scope prefix.
    pub scope: String,
    pub kind: Kind,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    pub name: String,
    pub graph: Graph,
}

/// Where an exception raised inside a call continues: `target` in the graph at nesting
/// `depth` (number of branch levels from the root) with the text stored in `var` (scoped).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Handler {
    pub target: String,
    pub depth: usize,
    pub var: Option<String>,
}

/// Node kinds. Transition targets are node ids of the same graph; `""` marks a missing one
/// (already reported when the task was loaded).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Kind {
    Entry {
        next: String,
    },
    End,
    Robot(RobotNode),
    Turnover {
        next: String,
    },
    Say {
        text: Texts,
        next: String,
    },
    Compute {
        assign: Vec<Assignment>,
        next: String,
    },
    If {
        condition: String,
        then: String,
        otherwise: String,
    },
    Selector {
        branches: Vec<Branch>,
        next: String,
    },
    Parallel {
        branches: Vec<Branch>,
        continues: Option<String>,
        inherits: Option<String>,
        next: String,
    },
    Call {
        task: String,
        args: BTreeMap<String, String>,
        next: String,
        on_exception: Option<Handler>,
    },
    Exception {
        text: Texts,
        /// Set by unfolding when an enclosing call handles exceptions.
        #[serde(default)]
        handler: Option<Handler>,
    },
    Log {
        message: String,
        next: String,
    },
    /// Start of an inlined call: clears the callee scope, evaluates `args` in this node's scope
    /// into the callee scope, applies defaults of absent optional parameters and the bindings of
    /// the callee's free variables.
    Enter {
        task: String,
        callee_scope: String,
        args: BTreeMap<String, String>,
        parameters: Vec<ParameterDef>,
        free: Vec<String>,
        next: String,
        on_exception: Option<Handler>,
    },
    /// No-op (an inlined subtask's end, continuing after the call).
    Pass {
        next: String,
    },
    /// Reaching it is an error (a call beyond the recursion bound of unfolding).
    Fail {
        message: String,
    },
}

impl Kind {
    /// Type name as in the task files (plus the unfolding-only kinds).
    pub fn type_name(&self) -> &'static str {
        match self {
            Kind::Entry { .. } => "entry",
            Kind::End => "end",
            Kind::Robot(_) => "robot",
            Kind::Turnover { .. } => "turnover",
            Kind::Say { .. } => "say",
            Kind::Compute { .. } => "compute",
            Kind::If { .. } => "if",
            Kind::Selector { .. } => "selector",
            Kind::Parallel { .. } => "parallel",
            Kind::Call { .. } => "call",
            Kind::Exception { .. } => "exception",
            Kind::Log { .. } => "log",
            Kind::Enter { .. } => "enter",
            Kind::Pass { .. } => "pass",
            Kind::Fail { .. } => "fail",
        }
    }

    /// Outgoing transitions `(label, target)` within the node's graph.
    pub fn successors(&self) -> Vec<(String, String)> {
        let one = |n: &String| vec![("next".to_string(), n.clone())];
        match self {
            Kind::Entry { next }
            | Kind::Turnover { next }
            | Kind::Say { next, .. }
            | Kind::Compute { next, .. }
            | Kind::Selector { next, .. }
            | Kind::Parallel { next, .. }
            | Kind::Log { next, .. }
            | Kind::Pass { next } => one(next),
            Kind::Call {
                next, on_exception, ..
            }
            | Kind::Enter {
                next, on_exception, ..
            } => {
                let mut v = one(next);
                if let Some(h) = on_exception {
                    v.push(("exception".into(), h.target.clone()));
                }
                v
            }
            Kind::Robot(r) => r.on.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
            Kind::If {
                then, otherwise, ..
            } => {
                vec![
                    ("then".into(), then.clone()),
                    ("else".into(), otherwise.clone()),
                ]
            }
            Kind::End | Kind::Exception { .. } | Kind::Fail { .. } => vec![],
        }
    }

    /// Mutable access to every transition target (for renaming when unfolding).
    pub fn targets_mut(&mut self) -> Vec<&mut String> {
        match self {
            Kind::Entry { next }
            | Kind::Turnover { next }
            | Kind::Say { next, .. }
            | Kind::Compute { next, .. }
            | Kind::Selector { next, .. }
            | Kind::Parallel { next, .. }
            | Kind::Log { next, .. }
            | Kind::Pass { next } => vec![next],
            Kind::Call {
                next, on_exception, ..
            }
            | Kind::Enter {
                next, on_exception, ..
            } => {
                let mut v = vec![next];
                if let Some(h) = on_exception {
                    v.push(&mut h.target);
                }
                v
            }
            Kind::Robot(r) => r.on.values_mut().collect(),
            Kind::If {
                then, otherwise, ..
            } => vec![then, otherwise],
            Kind::End | Kind::Exception { .. } | Kind::Fail { .. } => vec![],
        }
    }

    pub fn branches(&self) -> &[Branch] {
        match self {
            Kind::Selector { branches, .. } | Kind::Parallel { branches, .. } => branches,
            _ => &[],
        }
    }
}

impl Graph {
    /// Visits every node of this graph and of all nested branch graphs, depth first.
    pub fn walk<'a>(&'a self, f: &mut dyn FnMut(&'a Node)) {
        for n in self.nodes.values() {
            f(n);
            for b in n.kind.branches() {
                b.graph.walk(f);
            }
        }
    }

    /// The node `id` in this graph or any nested one (ids are unique in an unfolded task).
    pub fn find(&self, id: &str) -> Option<&Node> {
        self.nodes.get(id).or_else(|| {
            self.nodes
                .values()
                .flat_map(|n| n.kind.branches())
                .find_map(|b| b.graph.find(id))
        })
    }

    /// The graph reached by following `(container node id, branch index)` steps.
    pub fn nested(&self, path: &[(String, usize)]) -> Option<&Graph> {
        let mut g = self;
        for (id, i) in path {
            g = &g.nodes.get(id)?.kind.branches().get(*i)?.graph;
        }
        Some(g)
    }

    /// This graph as a petgraph graph: node weights are node ids, edge weights transition labels.
    pub fn to_petgraph(
        &self,
    ) -> (
        petgraph::graph::DiGraph<String, String>,
        BTreeMap<String, petgraph::graph::NodeIndex>,
    ) {
        let mut g = petgraph::graph::DiGraph::new();
        let mut idx = BTreeMap::new();
        for id in self.nodes.keys() {
            idx.insert(id.clone(), g.add_node(id.clone()));
        }
        for (id, n) in &self.nodes {
            for (label, t) in n.kind.successors() {
                if let Some(ti) = idx.get(&t) {
                    g.add_edge(idx[id], *ti, label);
                }
            }
        }
        (g, idx)
    }
}

impl TaskGraph {
    /// Finds a node anywhere in the graph (branches included).
    pub fn find(&self, id: &str) -> Option<&Node> {
        self.root.find(id)
    }
}
