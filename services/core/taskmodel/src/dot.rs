//! Graphviz drawing of a task graph: one shape and colour per node type (after Fig. 60),
//! selector and parallel branches as clusters joined at the node's join point, and optionally
//! the state of a run (waiting / running / finished / failed / disabled).

use crate::model::{Graph, Kind, Node, TaskGraph};
use crate::run::{NodeStatus, Run};
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace('\n', "\\n")
}

/// Shape and fill colour per node type.
fn style(kind: &Kind) -> (&'static str, &'static str) {
    match kind {
        Kind::Entry { .. } => ("house", "palegreen"),
        Kind::End => ("doublecircle", "gray80"),
        Kind::Robot(_) => ("box", "lightskyblue"),
        Kind::Turnover { .. } => ("invtriangle", "orange"),
        Kind::Say { .. } => ("note", "lightyellow"),
        Kind::Compute { .. } => ("component", "lavender"),
        Kind::If { .. } => ("diamond", "khaki"),
        Kind::Selector { .. } => ("hexagon", "plum"),
        Kind::Parallel { .. } => ("parallelogram", "lightcyan"),
        Kind::Call { .. } | Kind::Enter { .. } => ("cds", "wheat"),
        Kind::Exception { .. } => ("octagon", "tomato"),
        Kind::Log { .. } => ("tab", "white"),
        Kind::Pass { .. } => ("point", "black"),
        Kind::Fail { .. } => ("octagon", "firebrick"),
    }
}

fn status_fill(s: NodeStatus) -> &'static str {
    match s {
        NodeStatus::Waiting => "white",
        NodeStatus::Running => "gold",
        NodeStatus::Finished => "palegreen",
        NodeStatus::Failed => "salmon",
        NodeStatus::Disabled => "gray85",
    }
}

fn label(n: &Node) -> String {
    let detail = match &n.kind {
        Kind::Robot(r) => format!("{} @ {}", r.skill, r.location),
        Kind::Say { text, .. } => text
            .get("en")
            .or_else(|| text.values().next())
            .cloned()
            .unwrap_or_default(),
        Kind::Compute { assign, .. } => assign
            .iter()
            .map(|a| format!("{} := {}", a.var, a.value))
            .collect::<Vec<_>>()
            .join("\n"),
        Kind::If { condition, .. } => condition.clone(),
        Kind::Call { task, .. } => format!("call {task}"),
        Kind::Enter { task, .. } => format!("enter {task}"),
        Kind::Exception { text, .. } => text
            .get("en")
            .cloned()
            .unwrap_or_else(|| "exception".into()),
        Kind::Log { message, .. } => message.clone(),
        Kind::Fail { message } => message.clone(),
        Kind::Selector { .. } => "skill selector".into(),
        Kind::Parallel { .. } => "parallel".into(),
        Kind::Turnover { .. } => "turnover".into(),
        _ => String::new(),
    };
    if detail.is_empty() {
        n.id.clone()
    } else {
        format!("{}\n{}", n.id, detail)
    }
}

fn join_id(id: &str) -> String {
    format!("{id}::join")
}

struct Out<'a> {
    s: String,
    run: Option<&'a Run>,
    clusters: usize,
}

fn draw(g: &Graph, out: &mut Out, indent: usize, join: Option<&str>) {
    let pad = " ".repeat(indent);
    for n in g.nodes.values() {
        let (shape, fill) = style(&n.kind);
        let (fill, extra) = match out.run {
            Some(r) => {
                let st = r.node_status(&n.id);
                let dashed = if st == NodeStatus::Disabled {
                    ", style=\"filled,dashed\", fontcolor=gray50"
                } else {
                    ""
                };
                (status_fill(st), dashed)
            }
            None => (fill, ""),
        };
        let _ = writeln!(
            out.s,
            "{pad}\"{}\" [label=\"{}\", shape={shape}, style=filled, fillcolor={fill}{extra}];",
            esc(&n.id),
            esc(&label(n))
        );
        if let Kind::Selector { branches, .. } | Kind::Parallel { branches, .. } = &n.kind {
            let colour = if matches!(n.kind, Kind::Selector { .. }) {
                "purple"
            } else {
                "teal"
            };
            for b in branches {
                out.clusters += 1;
                let _ = writeln!(out.s, "{pad}subgraph \"cluster_{}\" {{", out.clusters);
                let _ = writeln!(
                    out.s,
                    "{pad}  label=\"{}: {}\"; style=dashed; color={colour};",
                    esc(&n.id),
                    esc(&b.name)
                );
                draw(&b.graph, out, indent + 2, Some(&join_id(&n.id)));
                let _ = writeln!(out.s, "{pad}}}");
                let _ = writeln!(
                    out.s,
                    "{pad}\"{}\" -> \"{}\" [style=dashed, color={colour}, label=\"{}\"];",
                    esc(&n.id),
                    esc(&b.graph.start),
                    esc(&b.name)
                );
            }
            let _ = writeln!(out.s, "{pad}\"{}\" [label=\"join\", shape=circle, width=0.3, fixedsize=true, fontsize=8];", esc(&join_id(&n.id)));
        }
    }
    for n in g.nodes.values() {
        let from = match &n.kind {
            Kind::Selector { .. } | Kind::Parallel { .. } => join_id(&n.id),
            _ => n.id.clone(),
        };
        for (l, t) in n.kind.successors() {
            if t.is_empty() {
                continue;
            }
            let lab = if l == "next" {
                String::new()
            } else {
                format!(" [label=\"{}\"]", esc(&l))
            };
            let _ = writeln!(out.s, "{pad}\"{}\" -> \"{}\"{lab};", esc(&from), esc(&t));
        }
        if let (Kind::End, Some(j)) = (&n.kind, join) {
            let _ = writeln!(
                out.s,
                "{pad}\"{}\" -> \"{}\" [style=dotted];",
                esc(&n.id),
                esc(j)
            );
        }
    }
}

/// DOT text of a task graph, coloured by the state of `run` when given.
pub fn to_dot(task: &TaskGraph, run: Option<&Run>) -> String {
    let mut out = Out {
        s: String::new(),
        run,
        clusters: 0,
    };
    let _ = writeln!(out.s, "digraph \"{}\" {{", esc(&task.id));
    let _ = writeln!(out.s, "  rankdir=TB;\n  node [fontname=\"Helvetica\", fontsize=10];\n  edge [fontname=\"Helvetica\", fontsize=9];");
    draw(&task.root, &mut out, 2, None);
    out.s.push_str("}\n");
    out.s
}
