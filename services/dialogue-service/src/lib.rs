//! The dialogue manager as a service (thesis §5.2). Each worker session is an actor that
//! owns one `skillmesh_dialogue::Session` (pure) and carries out its actions on the bus:
//! NLU parses, planner queries, executor submissions and controls, KB reports, and
//! system lines on `skillmesh/dialogue/{session}/system`. Sessions never share memory.

mod context;
mod service;

pub use context::{task_specs, KbContext};
pub use service::{run, DialogueConfig};
