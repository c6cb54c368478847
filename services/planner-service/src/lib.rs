//! The planner service: serves `skillmesh/planner/plan` over the bus, asking the robot
//! adapters for their answers between the pure stages of `skillmesh-planner`.

pub mod service;

pub use service::{run, PlannerConfig};
