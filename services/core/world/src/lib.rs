//! The knowledge base seen by the other core crates: the task model's read view over
//! the ontology (`OntologyView`), skill effects as KB changes, the interpreter inputs a
//! task call runs with, the NLU training corpus generated from tasks and KB (thesis
//! §5.1.2), and what a KB lacks for its robots to be planned for. Pure functions over
//! values; no IO.

pub mod corpus;
mod gaps;
mod run;
mod view;

pub use corpus::{concept_value_id, corpus_spec};
pub use gaps::planning_gaps;
pub use run::{run_bindings, run_options};
pub use view::{action_objects, effects_to_changes, OntologyView};
