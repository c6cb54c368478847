//! Grounding (thesis §5.2.5): a per-session discourse memory of the objects the worker and the
//! robots dealt with, the session's workpiece, and the study's relative positions resolved by
//! the snake rule of Appendix A.1.

use crate::ctx::{DialogueContext, WorkGrid};
use std::collections::BTreeSet;
use uuid::Uuid;

/// How many objects the memory keeps.
const MEMORY_SIZE: usize = 32;

/// A piece this session asked to attach to a study workpiece, until the job says otherwise.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Attachment {
    pub workpiece: String,
    pub piece: String,
    pub cell: (i64, i64),
    /// Set once the executor accepted the job.
    pub job: Option<Uuid>,
    /// Plan id until the job id is known.
    pub ticket: u64,
}

/// What one session remembers. Sessions never share it.
#[derive(Clone, Debug, Default)]
pub struct DiscourseMemory {
    /// Objects dealt with, most recent last.
    recent: Vec<String>,
    /// The session's current workpiece once known (MRK4.0: the first housing delivered).
    pub workpiece: Option<String>,
    /// Study attachments requested by this session, oldest first.
    pub attachments: Vec<Attachment>,
    /// (part, workpiece) joined while this session watched (manual work, gluing jobs).
    pub joined: BTreeSet<(String, String)>,
    /// (instance, concept) this session reported to the KB (the mirror may lag).
    pub added_concepts: BTreeSet<(String, String)>,
}

impl DiscourseMemory {
    /// `id` is now the object last dealt with.
    pub fn note(&mut self, id: &str) {
        self.recent.retain(|r| r != id);
        self.recent.push(id.to_string());
        if self.recent.len() > MEMORY_SIZE {
            self.recent.remove(0);
        }
    }

    /// Objects, most recent first.
    pub fn recent(&self) -> impl Iterator<Item = &str> {
        self.recent.iter().rev().map(String::as_str)
    }

    pub fn last(&self) -> Option<&str> {
        self.recent.last().map(String::as_str)
    }

    pub fn forget_attachment(&mut self, ticket: u64, job: Option<Uuid>) {
        self.attachments
            .retain(|a| !(a.ticket == ticket || (job.is_some() && a.job == job)));
    }

    /// The KB's grid with this session's outstanding attachments laid over it: their cells are
    /// taken, and the newest one is the piece added last (the task effects do not record
    /// `last_added`).
    pub fn grid(&self, ctx: &dyn DialogueContext, workpiece: &str) -> WorkGrid {
        let mut grid = ctx.grid(workpiece);
        for a in self.attachments.iter().filter(|a| a.workpiece == workpiece) {
            grid.occupied.insert(a.cell, a.piece.clone());
            grid.last_added = Some(a.cell);
        }
        grid
    }
}

/// The unit step of a direction: from the KB's `dx`/`dy` when the direction is an instance,
/// else the built-in words (x grows to the right, y upwards).
pub fn direction_step(ctx: &dyn DialogueContext, direction: &str) -> Option<(i64, i64)> {
    let dx = ctx.property(direction, "dx").and_then(|v| v.as_i64());
    let dy = ctx.property(direction, "dy").and_then(|v| v.as_i64());
    if let (Some(dx), Some(dy)) = (dx, dy) {
        return ((dx, dy) != (0, 0)).then_some((dx, dy));
    }
    match direction.to_lowercase().as_str() {
        "left" | "links" => Some((-1, 0)),
        "right" | "rechts" => Some((1, 0)),
        "top" | "up" | "above" | "oben" => Some((0, 1)),
        "bottom" | "down" | "below" | "unten" => Some((0, -1)),
        _ => None,
    }
}

/// The snake rule: from the piece added last (the start piece at (0, 0) when none) step in
/// the direction until a free cell.
pub fn snake_cell(grid: &WorkGrid, step: (i64, i64)) -> Option<(i64, i64)> {
    if step == (0, 0) {
        return None;
    }
    let (mut x, mut y) = grid.last_added.unwrap_or((0, 0));
    // At most every occupied cell can be in the way.
    for _ in 0..=grid.occupied.len() {
        x += step.0;
        y += step.1;
        if !grid.occupied.contains_key(&(x, y)) {
            return Some((x, y));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn grid(cells: &[(i64, i64)], last: Option<(i64, i64)>) -> WorkGrid {
        WorkGrid {
            occupied: cells
                .iter()
                .enumerate()
                .map(|(i, c)| (*c, format!("p{i}")))
                .collect::<BTreeMap<_, _>>(),
            last_added: last,
        }
    }

    #[test]
    fn snake_rule_skips_occupied_cells() {
        // Start piece at 0,0; pieces at 1,0 and 2,0; last added is 0,1 (above the start).
        let g = grid(&[(0, 0), (1, 0), (2, 0), (0, 1)], Some((0, 1)));
        assert_eq!(snake_cell(&g, (1, 0)), Some((1, 1)));
        assert_eq!(snake_cell(&g, (0, 1)), Some((0, 2)));
        // Down from 0,1: 0,0 is the start piece, so 0,-1.
        assert_eq!(snake_cell(&g, (0, -1)), Some((0, -1)));
        assert_eq!(snake_cell(&g, (-1, 0)), Some((-1, 1)));
        // From the start piece to the right: skip 1,0 and 2,0.
        let g = grid(&[(0, 0), (1, 0), (2, 0)], Some((0, 0)));
        assert_eq!(snake_cell(&g, (1, 0)), Some((3, 0)));
        assert_eq!(snake_cell(&g, (0, 0)), None);
        // Nothing known: start piece at the origin.
        assert_eq!(snake_cell(&WorkGrid::default(), (0, -1)), Some((0, -1)));
    }

    #[test]
    fn memory_keeps_recency_without_duplicates() {
        let mut m = DiscourseMemory::default();
        m.note("a");
        m.note("b");
        m.note("a");
        assert_eq!(m.recent().collect::<Vec<_>>(), vec!["a", "b"]);
        for i in 0..40 {
            m.note(&format!("x{i}"));
        }
        assert_eq!(m.recent().count(), MEMORY_SIZE);
        assert_eq!(m.last(), Some("x39"));
    }
}
