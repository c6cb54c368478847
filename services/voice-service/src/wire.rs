//! The voice service's messages live in `skillmesh-proto`; re-exported here for the crate's callers.

pub use skillmesh_proto::keys::VOICE_RECOGNIZE;
pub use skillmesh_proto::voice::{RecognizeReply, RecognizeRequest};
