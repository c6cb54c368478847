//! skillmesh-ontology: the knowledge base of thesis §4.1–4.4 as a pure library.
//!
//! TBox concepts with multiple inheritance (same-named inherited properties kept
//! apart, addressable as `Parent.property`), ABox instances, built-in system
//! concepts (locations, robots, skills, manipulation markers, interfaces),
//! robot skillsets, queries, interface fit checks, atomic change sets with
//! revisions and snapshots. YAML is read from `(file name, text)` sources; only
//! [`fs`] touches the file system.

pub mod builtin;
mod change;
pub mod error;
mod find;
pub mod fit;
pub mod fs;
mod index;
mod kb;
mod parse;
pub mod value;
mod yaml;

pub use error::{EntityKind, LoadError, QueryError};
pub use fit::FitError;
pub use fs::load_dir;
pub use kb::KnowledgeBase;
pub use skillmesh_proto::kb::*;
pub use skillmesh_proto::SkillSet;
