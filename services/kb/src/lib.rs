//! The knowledge-base service (thesis §4.1–4.4): one process that owns the running
//! KB, serves it over the bus, journals every change set before acknowledging it,
//! and publishes applied change sets with their revisions.
//!
//! The model itself (inheritance, validation, queries) is `skillmesh-ontology`; this
//! crate adds only durability ([`journal`]) and the bus wiring ([`service`]).

pub mod journal;
pub mod service;

pub use service::{run, KbServiceConfig};
