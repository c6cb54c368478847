//! The NLU gateway (thesis §5.1). [`corpus`] turns the callable tasks and the KB into the
//! engine's corpus spec (pure); [`service`] trains, serves parse/export over the bus and
//! retrains when the KB changes.

pub mod corpus;
pub mod service;

pub use corpus::corpus_spec;
pub use service::{run, NluConfig};
