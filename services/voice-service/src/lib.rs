//! skillmesh-voice: offline speech in and out (thesis §5.2.2).
//!
//! - [`tts`]: system lines spoken by `espeak-ng`, to the sound device or a WAV file, in the
//!   session's language.
//! - [`recognizer`]: pocketsphinx (through [`sphinx`], our own binding of the library Debian
//!   ships) constrained by the NLU's JSGF grammar ([`grammar`], compiled to a compact word
//!   network by [`fsg`]), with generated pronunciations for product names ([`pron`]) and a
//!   garbage-loop rejection of off-command speech; `fastgmm` scores the decoders' senones
//!   (bit for bit the library's scores; the phone loop's in a third of the time).
//! - [`service`]: the voice service on the bus; [`client`]: what `listen`, `chat --wav` and
//!   `chat --speak` call; [`push_to_talk`]: Enter opens and closes the microphone.
//! - [`bench`](mod@bench): synthetic test sets and their figures; [`offline`]: the NLU's
//!   grammar and parser built from the KB and task folders.
//! - [`wav`]: WAV parsing and resampling to the model's 16 kHz.

pub mod bench;
pub mod client;
#[cfg(target_arch = "x86_64")]
pub mod fastgmm;
pub mod fsg;
pub mod grammar;
pub mod offline;
pub mod pron;
pub mod push_to_talk;
pub mod recognizer;
pub mod service;
pub mod sphinx;
pub mod tts;
pub mod wav;
pub mod wire;

pub use recognizer::{Calibration, Listen, Recognition, Recognizer};
pub use service::{run, VoiceConfig};
pub use sphinx::ModelPaths;

/// Everything that can go wrong with speech, each naming what and where.
#[derive(Debug, thiserror::Error)]
pub enum VoiceError {
    #[error("audio: {0}")]
    Audio(String),
    #[error("grammar: {0}")]
    Grammar(String),
    #[error("speech engine: {0}")]
    Engine(String),
    #[error("speech output: {0}")]
    Output(String),
}
