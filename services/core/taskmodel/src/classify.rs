//! iTax classification of a task (§4.5.10, after Korsah et al.): ID without turnover, parallel
//! and selector nodes; XD with a turnover or parallel node; CD with a skill selector. Subtasks
//! count, so classify an unfolded graph (or use [`classify_in`]).

use crate::library::TaskLibrary;
use crate::model::{Kind, Problem, TaskGraph};
use serde::{Deserialize, Serialize};

/// iTax dependency class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ITax {
    /// In-schedule dependencies only.
    ID,
    /// Cross-schedule dependencies: several robots may have to synchronise.
    XD,
    /// Complex dependencies: several alternative decompositions.
    CD,
}

/// Classifies a graph; call nodes still in it are not looked into (unfold first).
pub fn classify(task: &TaskGraph) -> ITax {
    let mut class = ITax::ID;
    task.root.walk(&mut |n| {
        let c = match n.kind {
            Kind::Selector { .. } => ITax::CD,
            Kind::Turnover { .. } | Kind::Parallel { .. } => ITax::XD,
            _ => ITax::ID,
        };
        class = class.max(c);
    });
    class
}

/// Classifies task `id` with its subtasks.
pub fn classify_in(lib: &TaskLibrary, id: &str) -> Result<ITax, Problem> {
    Ok(classify(&crate::unfold::unfold(lib, id)?))
}
