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
pub mod session;
pub mod taskphrase;
pub mod text;
pub mod values;

pub use ctx::{DialogueContext, TaskSpec, WorkGrid};
pub use event::{Action, Event, Expectation, Say};
pub use lang::Lang;
pub use session::{Session, SessionConfig};
