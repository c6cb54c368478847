//! skillmesh-ontology: the knowledge base of thesis §4.1–4.4 as a pure library.
//!
//! TBox concepts with multiple inheritance (same-named inherited properties kept
//! apart, addressable as `Parent.property`), ABox instances, built-in system
//! concepts (locations, robots, skills, manipulation markers, interfaces),
//! robot skillsets, queries, interface fit checks, atomic change sets with
//! revisions and snapshots. YAML is read from `(file name, text)` sources; only
//! [`fs`] touches the file system.
//!
//! ```
//! use skillmesh_ontology::{Change, ChangeSet, KnowledgeBase};
//! let concepts = "Screw:\n  parents: [Object, ScrewableEntity]\n  properties:\n    head: null\n";
//! let instances = "bench: {concepts: [Location], properties: {x: 0, y: 0}}\n\
//!                  s1: {concepts: [Screw], properties: {location: bench, head: Torx}}\n";
//! let mut kb = KnowledgeBase::from_sources(&[("concepts.yaml", concepts), ("instances.yaml", instances)])
//!     .map_err(|e| e[0].to_string())?;
//! assert!(kb.isa("s1", "LocationEntity"));
//! assert_eq!(kb.value("s1", "Screw.head").unwrap(), "Torx");
//! let set = ChangeSet {
//!     expected_revision: Some(0),
//!     changes: vec![Change::SetProperty { id: "s1".into(), property: "head".into(), value: "hex".into() }],
//! };
//! assert_eq!(kb.apply(&set), Ok(1));
//! # Ok::<(), String>(())
//! ```

pub mod builtin;
mod change;
pub mod error;
mod find;
pub mod fit;
pub mod fs;
pub mod grid;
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
