//! What the dialogue needs to know about the world. The service implements this over its KB
//! mirror and task catalogue; tests fake it. Kept small and read-only so a session stays pure.

use crate::lang::Lang;
use serde_json::Value;
use skillmesh_proto::task::{NodeDef, ParameterDef, TaskFile, Texts};
use std::collections::BTreeMap;

/// A callable task as the dialogue sees it: its entry parameters and how to say it.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSpec {
    pub id: String,
    pub description: String,
    pub parameters: Vec<ParameterDef>,
    /// Optional verb phrase per language with `{param}` placeholders ("bring the {object} to
    /// you"); when empty the dialogue uses its own phrase book, then a generic phrase.
    pub phrases: Texts,
}

impl TaskSpec {
    /// The entry parameters of a callable task file; `None` when the task is not callable or
    /// has no entry node (internal subtasks cannot be requested by a worker).
    pub fn from_task_file(task: &TaskFile) -> Option<TaskSpec> {
        if !task.callable {
            return None;
        }
        let entry = task.nodes.iter().find_map(|n| match n {
            NodeDef::Entry(e) => Some(e),
            _ => None,
        })?;
        Some(TaskSpec {
            id: task.id.clone(),
            description: task.description.trim().to_string(),
            parameters: entry.parameters.clone(),
            phrases: Texts::new(),
        })
    }

    pub fn parameter(&self, name: &str) -> Option<&ParameterDef> {
        self.parameters.iter().find(|p| p.name == name)
    }
}

/// The study workpiece on the workbench grid (Appendix A.1): which cells are taken and where
/// the piece added last sits.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct WorkGrid {
    /// Cell → piece id.
    pub occupied: BTreeMap<(i64, i64), String>,
    /// Cell of the piece added last (the start piece at first).
    pub last_added: Option<(i64, i64)>,
}

/// Read access to the KB mirror and the task catalogue.
pub trait DialogueContext {
    /// A callable task by id (the NLU intent names a task).
    fn task(&self, id: &str) -> Option<TaskSpec>;
    /// The names of the properties an instance has of its own (not inherited).
    fn own_properties(&self, _id: &str) -> Vec<String> {
        vec![]
    }
    /// Ids of the tasks a worker may call (for "what can you do?").
    fn callable_tasks(&self) -> Vec<String> {
        vec![]
    }
    /// Display label of an instance or concept in a language (`None` when it has none).
    fn label(&self, id: &str, lang: Lang) -> Option<String>;
    /// Whether `id` is an instance of the KB.
    fn is_instance(&self, id: &str) -> bool;
    /// Whether `name` is a concept of the KB (built-in or defined).
    fn is_concept(&self, name: &str) -> bool;
    /// Whether instance (or concept) `id` is (transitively) a `concept`.
    fn isa(&self, id: &str, concept: &str) -> bool;
    /// The concepts an instance is declared with (most specific first is not required).
    fn concepts_of(&self, id: &str) -> Vec<String>;
    /// Instances of a concept, transitively, sorted.
    fn instances_of(&self, concept: &str) -> Vec<String>;
    /// A resolved property value (inherited ones included).
    fn property(&self, id: &str, name: &str) -> Option<Value>;

    /// The grid of a study workpiece. The default reads the KB conventions of both the
    /// ontology (`attached_to` + `grid_x`/`grid_y`, `last_added` on the workpiece) and the
    /// study skills' effects (`location` = workpiece + `cell` = "x,y"); the start piece sits
    /// at (0, 0). Override it when the service has a faster index.
    fn grid(&self, workpiece: &str) -> WorkGrid {
        let mut grid = WorkGrid::default();
        for id in self.instances_of("ObjectEntity") {
            if id == workpiece {
                continue;
            }
            let on =
                |p: &str| matches!(self.property(&id, p), Some(Value::String(w)) if w == workpiece);
            if !(on("attached_to") || on("location")) {
                continue;
            }
            if let Some(cell) = cell_of(self, &id) {
                grid.occupied.insert(cell, id.clone());
            }
        }
        grid.last_added = self
            .property(workpiece, "last_added")
            .and_then(|v| v.as_str().map(str::to_string))
            .and_then(|piece| cell_of(self, &piece));
        grid
    }
}

/// The grid cell of a piece, from `grid_x`/`grid_y` or `cell` ("x,y").
pub fn cell_of<C: DialogueContext + ?Sized>(ctx: &C, piece: &str) -> Option<(i64, i64)> {
    let x = ctx.property(piece, "grid_x").and_then(|v| v.as_i64());
    let y = ctx.property(piece, "grid_y").and_then(|v| v.as_i64());
    if let (Some(x), Some(y)) = (x, y) {
        return Some((x, y));
    }
    parse_cell(ctx.property(piece, "cell")?.as_str()?)
}

/// "x,y" → (x, y).
pub fn parse_cell(text: &str) -> Option<(i64, i64)> {
    let (x, y) = text.split_once(',')?;
    Some((x.trim().parse().ok()?, y.trim().parse().ok()?))
}

/// (x, y) → "x,y", the form the study tasks take in their `cell` parameter.
pub fn format_cell((x, y): (i64, i64)) -> String {
    format!("{x},{y}")
}
