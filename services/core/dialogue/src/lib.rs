//! The dialogue manager of skillmesh (thesis §5.2): one [`Session`] per worker, a pure state
//! machine. The service feeds it [`Event`]s (what the worker said, as parsed by the NLU; the
//! planner's answer; the executor's answers and job events) and carries out the [`Action`]s
//! it returns (say a line, ask the planner, submit, cancel a job, report manual work to the
//! KB). Everything it knows about the world it reads through [`DialogueContext`].
//!
//! - confidence bands (§5.2.3): [`confidence`]
//! - further enquiry and validation (§5.2.4): [`values`]
//! - grounding, discourse memory, snake rule (§5.2.5): [`grounding`]
//! - job speech, end of jobs, status, cancel (§5.2.6): [`Session`], [`jobs`]
//! - manual work of the worker (§7.5 steps 4, 7): [`manual`]
//!
//! Decisions worth knowing when wiring it:
//! - the NLU confidence is multiplied by the speech recognizer's (typed text counts as 1);
//! - an answer to a parameter question is read through its entities, whatever the intent;
//! - `@it` is the most recent object of an accepted request that fits the parameter;
//!   `@workpiece` is the first housing of a finished job (MRK4.0) or the `Workpiece` at the
//!   worker's place (study); an optional instance parameter without default gets the
//!   workpiece when it fits (`hand_screws.target`);
//! - study joins get `grid_x`/`grid_y` (or `cell` "x,y", or `cell_x`/`cell_y` when a task
//!   declares those) by the snake rule, with cells of this session's unfinished jobs taken;
//! - manual joins are reported as `joined_to`/`location` = workpiece, `joined_by: hand`, and
//!   the finished concept is added once housing, clockwork, glass and band are joined;
//! - `Event::Submitted`/`SubmitFailed` answer the oldest outstanding `Action::Submit`;
//! - every utterance is parsed without an intent filter, also while confirming: a worker may
//!   answer "You want me to ...?" with a corrected request, which a yes/no-only parse hides;
//! - objects are `LocationEntity`s too (they have a location, §4.1): what the memory keeps
//!   and the announcement names is anything that is not a `Location`, `Zone` or `Robot`;
//! - an instance parameter cannot take a part built into something (its `location` is
//!   another object): the dialogue says where it is and asks again (§5.2.3);
//! - a manual join is only noted for a part at hand (at the worker's place, or with the
//!   workpiece); otherwise the dialogue says where the part is and the KB stays as it is.
//!
//! service wiring: lead (`service.rs` will connect sessions to the bus).

pub mod announce;
pub mod confidence;
pub mod ctx;
pub mod event;
pub mod grounding;
pub mod jobs;
pub mod lang;
pub mod manual;
pub mod phrases;
pub mod questions;
pub mod session;
pub mod taskphrase;
pub mod text;
pub mod values;

pub use ctx::{DialogueContext, TaskSpec, WorkGrid};
pub use event::{Action, Event, Expectation, Say};
pub use lang::Lang;
pub use session::{Session, SessionConfig};
