//! Unfolding (§6.2.2, Fig. 66): every subtask call is replaced by the callee's graph.
//!
//! The call node becomes an `enter` node (same id, so incoming edges stay valid) that opens the
//! callee's own variable scope `"<call id>/"`; the callee's nodes are inserted with ids
//! `"<call id>/<node id>"` and that scope; its top-level end nodes continue after the call.
//! Recursion is bounded by [`MAX_CALL_DEPTH`]: a deeper call becomes a `fail` node, so a run
//! that actually recurses that deep stops with a clear error.

use crate::library::TaskLibrary;
use crate::model::{FreeVariable, Graph, Handler, Kind, Node, Problem, TaskGraph};

/// Nesting depth of calls that unfolding inlines.
pub const MAX_CALL_DEPTH: usize = 8;

/// Unfolds task `id` of the library.
pub fn unfold(lib: &TaskLibrary, id: &str) -> Result<TaskGraph, Problem> {
    let task = lib
        .tasks
        .get(id)
        .ok_or_else(|| Problem::new("<library>", None, format!("unknown task `{id}`")))?;
    unfold_task(task, lib)
}

/// Unfolds a task graph against a library of callees.
pub fn unfold_task(task: &TaskGraph, lib: &TaskLibrary) -> Result<TaskGraph, Problem> {
    let mut out = task.clone();
    let mut free = out.free_variables.clone();
    let mut problems = Vec::new();
    expand(
        &mut out.root,
        0,
        0,
        lib,
        &mut free,
        &mut problems,
        &task.source,
    );
    if let Some(p) = problems.into_iter().next() {
        return Err(p);
    }
    out.free_variables = free;
    for s in &lib.skills {
        out.skills.entry(s.0.clone()).or_insert_with(|| s.1.clone());
    }
    Ok(out)
}

fn rename(g: &Graph, prefix: &str) -> Graph {
    let mut out = Graph {
        start: format!("{prefix}{}", g.start),
        nodes: Default::default(),
    };
    for n in g.nodes.values() {
        let mut kind = n.kind.clone();
        for t in kind.targets_mut() {
            if !t.is_empty() {
                *t = format!("{prefix}{t}");
            }
        }
        match &mut kind {
            Kind::Selector { branches, .. } | Kind::Parallel { branches, .. } => {
                for b in branches.iter_mut() {
                    b.graph = rename(&b.graph, prefix);
                }
            }
            Kind::Robot(r) => r.id = format!("{prefix}{}", r.id),
            Kind::Enter {
                callee_scope, free, ..
            } => {
                *callee_scope = format!("{prefix}{callee_scope}");
                for f in free.iter_mut() {
                    *f = format!("{prefix}{f}");
                }
            }
            _ => {}
        }
        let id = format!("{prefix}{}", n.id);
        out.nodes.insert(
            id.clone(),
            Node {
                id,
                scope: format!("{prefix}{}", n.scope),
                kind,
            },
        );
    }
    out
}

fn set_handlers(g: &mut Graph, h: &Handler) {
    for n in g.nodes.values_mut() {
        if let Kind::Exception {
            handler: handler @ None,
            ..
        } = &mut n.kind
        {
            *handler = Some(h.clone());
        }
        if let Kind::Selector { branches, .. } | Kind::Parallel { branches, .. } = &mut n.kind {
            for b in branches.iter_mut() {
                set_handlers(&mut b.graph, h);
            }
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn expand(
    g: &mut Graph,
    depth: usize,
    level: usize,
    lib: &TaskLibrary,
    free: &mut Vec<FreeVariable>,
    problems: &mut Vec<Problem>,
    file: &str,
) {
    for n in g.nodes.values_mut() {
        if let Kind::Selector { branches, .. } | Kind::Parallel { branches, .. } = &mut n.kind {
            for b in branches.iter_mut() {
                expand(&mut b.graph, depth, level + 1, lib, free, problems, file);
            }
        }
    }
    let calls: Vec<String> = g
        .nodes
        .values()
        .filter(|n| matches!(n.kind, Kind::Call { .. }))
        .map(|n| n.id.clone())
        .collect();
    for cid in calls {
        let Some(node) = g.nodes.remove(&cid) else {
            continue;
        };
        let Kind::Call {
            task,
            args,
            next,
            on_exception,
        } = node.kind
        else {
            continue;
        };
        let on_exception = on_exception.map(|h| Handler {
            target: h.target,
            depth: level,
            var: h.var.map(|v| format!("{}{v}", node.scope)),
        });
        let fail = |message: String| Node {
            id: cid.clone(),
            scope: node.scope.clone(),
            kind: Kind::Fail { message },
        };
        if depth >= MAX_CALL_DEPTH {
            g.nodes.insert(
                cid.clone(),
                fail(format!(
                    "call of `{task}` exceeds the recursion bound of {MAX_CALL_DEPTH} nested calls"
                )),
            );
            continue;
        }
        let Some(callee) = lib.tasks.get(&task) else {
            problems.push(Problem::new(
                file,
                Some(&cid),
                format!("calls unknown task `{task}`"),
            ));
            g.nodes
                .insert(cid.clone(), fail(format!("unknown task `{task}`")));
            continue;
        };
        let prefix = format!("{cid}/");
        let mut sub = rename(&callee.root, &prefix);
        expand(
            &mut sub,
            depth + 1,
            level,
            lib,
            free,
            problems,
            &callee.source,
        );
        if let Some(h) = &on_exception {
            set_handlers(&mut sub, h);
        }
        let entry_next = match sub.nodes.remove(&sub.start).map(|n| n.kind) {
            Some(Kind::Entry { next }) => next,
            _ => {
                problems.push(Problem::new(
                    &callee.source,
                    None,
                    "the task has no entry node",
                ));
                String::new()
            }
        };
        for n in sub.nodes.values_mut() {
            if matches!(n.kind, Kind::End) {
                n.kind = Kind::Pass { next: next.clone() };
            }
        }
        let callee_free: Vec<String> = callee
            .free_variables
            .iter()
            .map(|f| format!("{prefix}{}", f.name))
            .collect();
        free.extend(callee.free_variables.iter().map(|f| FreeVariable {
            name: format!("{prefix}{}", f.name),
            declared_in: f.declared_in.clone(),
            concepts: f.concepts.clone(),
        }));
        g.nodes.insert(
            cid.clone(),
            Node {
                id: cid.clone(),
                scope: node.scope.clone(),
                kind: Kind::Enter {
                    task: task.clone(),
                    callee_scope: prefix.clone(),
                    args,
                    parameters: callee.parameters.clone(),
                    free: callee_free,
                    next: entry_next,
                    on_exception,
                },
            },
        );
        g.nodes.extend(sub.nodes);
    }
}
