//! Bus helpers shared by every skillmesh service: open a Zenoh session from a config
//! file, endpoints or the environment; typed JSON query/reply with deadlines and retry
//! until a queryable is discovered; typed publish/subscribe; liveliness.
//!
//! Zenoh panics on a current-thread Tokio runtime: everything here assumes the
//! multi-thread runtime (`#[tokio::main]`, `#[tokio::test(flavor = "multi_thread")]`).

mod alive;
mod config;
mod presence;
mod session;

pub use alive::AliveSet;
pub use config::{BusConfig, Mode, DEFAULT_ENDPOINT};
pub use presence::{announce, Presence};
pub use session::{
    decode, encode, free_tcp_endpoint, Bus, BusError, Incoming, QueryCtx, Served, Subscription,
    MAX_PAYLOAD,
};
pub use zenoh;
