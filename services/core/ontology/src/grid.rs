//! The study workpiece (Appendix A.1): pieces attached on a grid, placed next to
//! the piece added last and skipping occupied cells, like the snake game.
//! Only property names are fixed here; the concepts live in `kb/study/`.

use crate::error::QueryError;
use crate::kb::KnowledgeBase;
use serde_json::{json, Value};
use skillmesh_proto::kb::Change;
use std::collections::BTreeMap;

pub const ATTACHED_TO: &str = "attached_to";
pub const GRID_X: &str = "grid_x";
pub const GRID_Y: &str = "grid_y";
pub const JOINED_BY: &str = "joined_by";
pub const LAST_ADDED: &str = "last_added";
pub const DX: &str = "dx";
pub const DY: &str = "dy";

fn int(kb: &KnowledgeBase, id: &str, key: &str) -> Result<i64, QueryError> {
    kb.value(id, key)?
        .as_i64()
        .ok_or_else(|| QueryError(format!("`{id}` has no integer `{key}`")))
}

/// Cell → piece for every piece attached to `workpiece`.
pub fn occupied_cells(
    kb: &KnowledgeBase,
    workpiece: &str,
) -> Result<BTreeMap<(i64, i64), String>, QueryError> {
    kb.instance(workpiece)
        .ok_or_else(|| QueryError(format!("unknown instance `{workpiece}`")))?;
    let mut out = BTreeMap::new();
    for id in kb.instance_ids() {
        if matches!(kb.value(id, ATTACHED_TO), Ok(Value::String(w)) if w == workpiece) {
            out.insert((int(kb, id, GRID_X)?, int(kb, id, GRID_Y)?), id.to_string());
        }
    }
    Ok(out)
}

/// The (dx, dy) of a direction instance (`left` = (-1, 0), `top` = (0, 1)).
pub fn direction(kb: &KnowledgeBase, direction: &str) -> Result<(i64, i64), QueryError> {
    let d = (int(kb, direction, DX)?, int(kb, direction, DY)?);
    if d == (0, 0) {
        return Err(QueryError(format!("direction `{direction}` does not move")));
    }
    Ok(d)
}

/// Where a new piece goes: next to `last_added` in `direction`, skipping occupied cells.
pub fn snake_cell(
    kb: &KnowledgeBase,
    workpiece: &str,
    direction_id: &str,
) -> Result<(i64, i64), QueryError> {
    let (dx, dy) = direction(kb, direction_id)?;
    let last = kb
        .value(workpiece, LAST_ADDED)?
        .as_str()
        .ok_or_else(|| QueryError(format!("`{workpiece}` has no `{LAST_ADDED}`")))?
        .to_string();
    let occupied = occupied_cells(kb, workpiece)?;
    let (mut x, mut y) = (int(kb, &last, GRID_X)?, int(kb, &last, GRID_Y)?);
    loop {
        x += dx;
        y += dy;
        if !occupied.contains_key(&(x, y)) {
            return Ok((x, y));
        }
    }
}

/// The KB changes that attach `piece` to `workpiece` in `direction`.
pub fn attach_changes(
    kb: &KnowledgeBase,
    workpiece: &str,
    piece: &str,
    direction_id: &str,
    joined_by: &str,
) -> Result<Vec<Change>, QueryError> {
    let (x, y) = snake_cell(kb, workpiece, direction_id)?;
    let set = |id: &str, property: &str, value: Value| Change::SetProperty {
        id: id.into(),
        property: property.into(),
        value,
    };
    Ok(vec![
        set(piece, ATTACHED_TO, json!(workpiece)),
        set(piece, GRID_X, json!(x)),
        set(piece, GRID_Y, json!(y)),
        set(piece, JOINED_BY, json!(joined_by)),
        // Attached pieces travel with the workpiece.
        set(piece, crate::builtin::LOCATION_PROPERTY, json!(workpiece)),
        set(workpiece, LAST_ADDED, json!(piece)),
    ])
}
