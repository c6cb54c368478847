//! The knowledge-base service (thesis §4.1–4.4): one process that owns the running
//! KB, serves it over the bus, journals every change set before acknowledging it,
//! and publishes applied change sets with their revisions.
//!
//! The model itself (inheritance, validation, queries) is `skillmesh-ontology`; this
//! crate adds durability (a `skillmesh-journal` of change sets) and the bus wiring.

pub mod service;

pub use service::{run, KbServiceConfig};
