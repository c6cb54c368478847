//! The NLU gateway (thesis §5.1): [`service`] trains the engine on the corpus that
//! `skillmesh-world` generates from the callable tasks and the KB, serves parse/export
//! over the bus and retrains when the KB changes.

pub mod service;

pub use service::{run, NluConfig};
