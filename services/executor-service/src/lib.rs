//! The execution queue (thesis §6.4): accepts plans, journals them, and drives the robot
//! adapters one high-level command at a time per robot, handling their outcomes and
//! failures. It is the only component that sends robot commands.

pub mod commit;
mod handlers;
pub mod job;
pub mod robots;
pub mod service;

pub use commit::journal_stats;
pub use service::{run, ExecutorConfig};
