//! Every message that crosses the skillmesh bus, and every data format that is
//! shared between services (knowledge-base definitions, task graphs).
//!
//! One Rust type per message; JSON Schemas under `proto-schemas/schemas/` are
//! generated from these types (`cargo run -p skillmesh-proto --bin gen-schemas`)
//! and a test fails when the committed files drift from the code.

pub mod call;
pub mod dialogue;
pub mod envelope;
pub mod executor;
pub mod kb;
pub mod keys;
pub mod nlu;
pub mod planner;
pub mod robot;
pub mod schemas;
pub mod service;
pub mod skill;
pub mod task;
pub mod template;
pub mod voice;

pub use call::TaskCall;
pub use envelope::{Empty, Envelope, ErrorCode, ErrorReply, SCHEMA_VERSION};
pub use skill::{Skill, SkillSet};
