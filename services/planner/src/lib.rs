//! The task generator and assigner (thesis §6.1–6.3, Fig. 65).
//!
//! [`pipeline`] is pure: initialize → unfold → simulate per free-variable binding on a KB
//! copy → requirements per execution path → the robot questions to ask → match, check,
//! cost and assign. [`service`] asks the adapters those questions over the bus in
//! between and serves `skillmesh/planner/plan`.

pub mod pipeline;
pub mod service;

pub use pipeline::{Answers, Prepared};
pub use service::{run, PlannerConfig};
