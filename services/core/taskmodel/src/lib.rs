//! skillmesh-taskmodel: task graphs (thesis §4.5), their loading and validation, unfolding of
//! subtask calls (§6.2.2), a resumable interpreter, simulation into execution paths for the
//! planner, iTax classification (§4.5.10) and Graphviz drawing.
//!
//! Life cycle as the planner and executor use it:
//! 1. [`TaskLibrary::load_dir`] reads `tasks/<scenario>/skills.yaml` and every top-level
//!    `*.yaml` task (subfolders are ignored); [`validate::validate_library`] reports every
//!    problem as `file: node <id>: message`.
//! 2. [`unfold()`] inlines subtask calls (own variable scope per call site, bounded recursion).
//! 3. [`simulate()`] / [`simulate_all`] run the unfolded task on an [`Overlay`] of the KB once per
//!    free-variable binding, forking at every skill selector; each [`Trace`] lists the robot
//!    actions with skill, location term and value, inputs and robot segment (a new segment
//!    after every turnover and for every parallel branch), labelled with the choices made.
//! 4. The executor runs the same graph with [`Run`]: `step` → robot actions → `complete` →
//!    effects to apply to the KB → `step` …; a `Run` serializes whole for the journal.
//!
//! The KB is reached only through the small [`KbView`] trait (and [`KbWorld`] to apply
//! [`Effect`]s, which convert 1:1 into `skillmesh_proto::kb::ChangeSet`).
//!
//! A task file (format types in `skillmesh_proto::task`):
//! ```yaml
//! id: bring_object
//! callable: true
//! nodes:
//!   - id: start
//!     type: entry
//!     parameters:
//!       - {name: object, type: instance, concepts: [GraspableEntity],
//!          ask: {en: "What should I bring you?", de: "Was soll ich dir bringen?"}}
//!     templates: {en: ["bring me [the] {object}"], de: ["bring mir {object}"]}
//!     next: locate
//!   - {id: locate, type: compute, assign: [{var: A, value: "location_of(object)"}], next: check}
//!   - {id: check, type: if, condition: "A != null", then: fetch, else: empty}
//!   - {id: empty, type: say, text: {en: "{object} is out of stock."}, next: done}
//!   - {id: fetch, type: call, task: move_object, args: {object: object, destination: "'workbench'"}, next: done}
//!   - {id: done, type: end}
//! ```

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
pub mod reads;
pub mod run;
pub mod simulate;
pub mod symbolic;
pub mod unfold;

pub use classify::{classify, ITax};
pub use dot::to_dot;
pub use run::{Completion, RobotAction, Run, RunOptions, Step};
pub use simulate::{simulate, simulate_all, simulate_shared, SimOptions, Trace};
pub use unfold::unfold;
