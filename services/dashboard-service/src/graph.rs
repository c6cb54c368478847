//! A job's unfolded task graph laid out for the page: nodes in layers from the entry
//! (longest path over forward edges), branches of selectors and parallels side by side,
//! edges as the DOT drawing of the task model has them. The page draws it as SVG; no
//! layout engine is needed in the browser.

use serde::Serialize;
use skillmesh_taskmodel::model::{Graph, Kind, Node};
use skillmesh_taskmodel::TaskGraph;
use std::collections::{BTreeMap, HashMap, VecDeque};

pub const NODE_W: f64 = 180.0;
pub const NODE_H: f64 = 44.0;
const GAP_X: f64 = 30.0;
const GAP_Y: f64 = 36.0;

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct DrawnNode {
    pub id: String,
    /// Node type as in the task files (`robot`, `selector`, `say`...), or `join`.
    pub kind: &'static str,
    pub label: String,
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct DrawnEdge {
    pub from: String,
    pub to: String,
    #[serde(skip_serializing_if = "String::is_empty")]
    pub label: String,
    /// `next`, `branch` (into a selector/parallel branch) or `join` (out of one).
    pub style: &'static str,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Drawing {
    pub task: String,
    pub nodes: Vec<DrawnNode>,
    pub edges: Vec<DrawnEdge>,
    pub width: f64,
    pub height: f64,
}

fn join_id(id: &str) -> String {
    format!("{id}::join")
}

fn label(n: &Node) -> String {
    match &n.kind {
        Kind::Robot(r) => format!("{} @ {}", r.skill, r.location.trim_matches('\'')),
        Kind::Say { text, .. } => text
            .get("en")
            .or_else(|| text.values().next())
            .cloned()
            .unwrap_or_default(),
        Kind::If { condition, .. } => condition.clone(),
        Kind::Enter { task, .. } => format!("enter {task}"),
        Kind::Call { task, .. } => format!("call {task}"),
        Kind::Exception { text, .. } => text.get("en").cloned().unwrap_or_default(),
        Kind::Log { message, .. } => message.clone(),
        Kind::Fail { message } => message.clone(),
        _ => String::new(),
    }
}

/// Flattens the nested graphs into one node list and edge list.
fn flatten(g: &Graph, join: Option<&str>, nodes: &mut Vec<DrawnNode>, edges: &mut Vec<DrawnEdge>) {
    for n in g.nodes.values() {
        nodes.push(DrawnNode {
            id: n.id.clone(),
            kind: n.kind.type_name(),
            label: label(n),
            x: 0.0,
            y: 0.0,
            w: NODE_W,
            h: NODE_H,
        });
        let from = match &n.kind {
            Kind::Selector { branches, .. } | Kind::Parallel { branches, .. } => {
                let j = join_id(&n.id);
                for b in branches {
                    edges.push(DrawnEdge {
                        from: n.id.clone(),
                        to: b.graph.start.clone(),
                        label: b.name.clone(),
                        style: "branch",
                    });
                    flatten(&b.graph, Some(&j), nodes, edges);
                }
                nodes.push(DrawnNode {
                    id: j.clone(),
                    kind: "join",
                    label: String::new(),
                    x: 0.0,
                    y: 0.0,
                    w: 24.0,
                    h: 24.0,
                });
                j
            }
            _ => n.id.clone(),
        };
        for (l, t) in n.kind.successors() {
            if t.is_empty() {
                continue;
            }
            edges.push(DrawnEdge {
                from: from.clone(),
                to: t,
                label: if l == "next" { String::new() } else { l },
                style: "next",
            });
        }
        if let (Kind::End, Some(j)) = (&n.kind, join) {
            edges.push(DrawnEdge {
                from: n.id.clone(),
                to: j.to_string(),
                label: String::new(),
                style: "join",
            });
        }
    }
}

/// Lays out an unfolded task graph.
pub fn layout(task: &TaskGraph) -> Drawing {
    let mut nodes = Vec::new();
    let mut edges = Vec::new();
    flatten(&task.root, None, &mut nodes, &mut edges);
    let index: HashMap<&str, usize> = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.id.as_str(), i))
        .collect();
    let mut out: Vec<Vec<usize>> = vec![vec![]; nodes.len()];
    for e in &edges {
        if let (Some(&a), Some(&b)) = (index.get(e.from.as_str()), index.get(e.to.as_str())) {
            out[a].push(b);
        }
    }
    // Depth-first order from the start marks back edges (loops); layers follow the rest.
    let start = index.get(task.root.start.as_str()).copied().unwrap_or(0);
    let n = nodes.len();
    let mut order = Vec::with_capacity(n);
    let mut state = vec![0u8; n]; // 0 new, 1 on stack, 2 done
    let mut forward: Vec<Vec<usize>> = vec![vec![]; n];
    let mut roots: Vec<usize> = vec![start];
    roots.extend(0..n);
    for r in roots {
        if state[r] != 0 {
            continue;
        }
        let mut stack: Vec<(usize, usize)> = vec![(r, 0)];
        state[r] = 1;
        while let Some(&mut (v, ref mut i)) = stack.last_mut() {
            if *i < out[v].len() {
                let w = out[v][*i];
                *i += 1;
                match state[w] {
                    0 => {
                        forward[v].push(w);
                        state[w] = 1;
                        stack.push((w, 0));
                    }
                    2 => forward[v].push(w),
                    _ => {} // back edge: a loop, drawn but not layered
                }
            } else {
                state[v] = 2;
                order.push(v);
                stack.pop();
            }
        }
    }
    order.reverse(); // topological order of the forward edges
    let mut layer = vec![0usize; n];
    for &v in &order {
        for &w in &forward[v] {
            layer[w] = layer[w].max(layer[v] + 1);
        }
    }
    // Within a layer, keep the order in which a breadth-first walk from the start meets
    // the nodes, so branches stay side by side.
    let mut seen_at = vec![usize::MAX; n];
    let mut queue = VecDeque::from([start]);
    let mut k = 0;
    seen_at[start] = 0;
    while let Some(v) = queue.pop_front() {
        for &w in &out[v] {
            if seen_at[w] == usize::MAX {
                k += 1;
                seen_at[w] = k;
                queue.push_back(w);
            }
        }
    }
    let mut layers: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (v, &l) in layer.iter().enumerate() {
        layers.entry(l).or_default().push(v);
    }
    for vs in layers.values_mut() {
        vs.sort_by_key(|&v| (seen_at[v], v));
    }
    reduce_crossings(&mut layers, &forward, n);
    let widest = layers.values().map(Vec::len).max().unwrap_or(1) as f64;
    let width = widest * (NODE_W + GAP_X) + GAP_X;
    let mut height = GAP_Y;
    for (depth, vs) in layers.iter() {
        let row_w = vs.len() as f64 * (NODE_W + GAP_X) - GAP_X;
        let x0 = (width - row_w) / 2.0;
        let y = GAP_Y + *depth as f64 * (NODE_H + GAP_Y);
        for (i, &v) in vs.iter().enumerate() {
            let node = &mut nodes[v];
            let cx = x0 + i as f64 * (NODE_W + GAP_X) + NODE_W / 2.0;
            node.x = cx - node.w / 2.0;
            node.y = y + (NODE_H - node.h) / 2.0;
        }
        height = height.max(y + NODE_H + GAP_Y);
    }
    Drawing {
        task: task.id.clone(),
        nodes,
        edges,
        width,
        height,
    }
}

/// Orders each layer by the mean position of its neighbours in the layer above, then in
/// the layer below (a few barycentre sweeps): fewer crossing edges.
fn reduce_crossings(layers: &mut BTreeMap<usize, Vec<usize>>, forward: &[Vec<usize>], n: usize) {
    let mut up: Vec<Vec<usize>> = vec![vec![]; n];
    for (v, ws) in forward.iter().enumerate() {
        for &w in ws {
            up[w].push(v);
        }
    }
    let depths: Vec<usize> = layers.keys().copied().collect();
    let mut pos = vec![0f64; n];
    let index = |layers: &BTreeMap<usize, Vec<usize>>, pos: &mut Vec<f64>| {
        for vs in layers.values() {
            for (i, &v) in vs.iter().enumerate() {
                pos[v] = i as f64;
            }
        }
    };
    index(layers, &mut pos);
    for sweep in 0..4 {
        let order: Vec<usize> = if sweep % 2 == 0 {
            depths.iter().skip(1).copied().collect()
        } else {
            depths.iter().rev().skip(1).copied().collect()
        };
        for d in order {
            let neighbours = if sweep % 2 == 0 { &up } else { forward };
            let vs = layers.get_mut(&d).expect("a layer");
            let mut keyed: Vec<(f64, usize)> = vs
                .iter()
                .map(|&v| {
                    let ns = &neighbours[v];
                    let k = if ns.is_empty() {
                        pos[v]
                    } else {
                        ns.iter().map(|&u| pos[u]).sum::<f64>() / ns.len() as f64
                    };
                    (k, v)
                })
                .collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(pos[a.1].total_cmp(&pos[b.1])));
            *vs = keyed.into_iter().map(|(_, v)| v).collect();
            for (i, &v) in vs.iter().enumerate() {
                pos[v] = i as f64;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skillmesh_taskmodel::TaskLibrary;

    #[test]
    fn every_task_of_mrk40_lays_out_with_its_nodes_in_layers() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks/mrk40");
        let lib = TaskLibrary::load_dir(&dir).expect("tasks/mrk40 loads");
        let mut drawn = 0;
        for id in lib.tasks.keys() {
            let Ok(task) = skillmesh_taskmodel::unfold(&lib, id) else {
                continue;
            };
            let d = layout(&task);
            drawn += 1;
            assert!(!d.nodes.is_empty(), "{id}");
            let ids: std::collections::HashSet<&str> =
                d.nodes.iter().map(|n| n.id.as_str()).collect();
            assert_eq!(ids.len(), d.nodes.len(), "{id}: node ids are unique");
            let start = d.nodes.iter().find(|n| n.id == task.root.start).unwrap();
            assert!(
                d.nodes.iter().all(|n| n.y >= start.y),
                "{id}: the entry is on top"
            );
            for n in &d.nodes {
                assert!(n.x >= 0.0 && n.x + n.w <= d.width + 0.1, "{id}: {n:?}");
                assert!(n.y + n.h <= d.height, "{id}: {n:?}");
            }
            for e in &d.edges {
                if e.style == "next" && !e.to.is_empty() {
                    assert!(ids.contains(e.to.as_str()), "{id}: edge to {}", e.to);
                }
            }
        }
        assert!(drawn >= 3, "{drawn}");
    }
}
