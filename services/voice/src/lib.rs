//! skillmesh-voice: offline speech in and out (thesis §5.2.2).
//!
//! - [`tts`]: system lines spoken by `espeak-ng`, to the sound device or a WAV file, in the
//!   session's language.
//! - [`recognizer`]: pocketsphinx ([`sphinx`], our own binding of the library Debian ships)
//!   constrained by the NLU's JSGF grammar ([`grammar`]), with generated pronunciations for
//!   product names ([`pron`]) and a calibrated rejection score.
//! - [`wav`]: WAV parsing and resampling to the model's 16 kHz.

pub mod fsg;
pub mod grammar;
pub mod pron;
pub mod recognizer;
pub mod sphinx;
pub mod tts;
pub mod wav;

pub use recognizer::{Calibration, Listen, Recognition, Recognizer};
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
