//! skillmesh-taskmodel: task graphs (thesis §4.5), their loading and validation, unfolding of
//! subtask calls (§6.2.2), a resumable interpreter, simulation into execution paths for the
//! planner, iTax classification (§4.5.10) and Graphviz drawing.

pub mod eval;
pub mod expr;
pub mod kb;
pub mod library;
pub mod model;
pub mod validate;

pub use kb::{Effect, KbView, KbWorld, Overlay};
pub use library::TaskLibrary;
pub use model::{Problem, Problems, TaskGraph};
pub mod classify;
pub mod dot;
pub mod run;
pub mod simulate;
pub mod unfold;

pub use classify::{classify, ITax};
pub use dot::to_dot;
pub use run::{Completion, RobotAction, Run, RunOptions, Step};
pub use simulate::{simulate, simulate_all, SimOptions, Trace};
pub use unfold::unfold;
