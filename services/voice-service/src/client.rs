//! What front ends call: `skillmesh listen`, `skillmesh chat --wav/--speak`, the bench.

use std::path::Path;
use std::time::Duration;

use base64::Engine as _;
use skillmesh_bus::Bus;
use skillmesh_proto::dialogue::{SystemUtterance, UserUtterance};

use crate::wire::{RecognizeReply, RecognizeRequest, VOICE_RECOGNIZE};
use crate::{tts, wav, Listen, ModelPaths, Recognition, Recognizer, VoiceError};

/// Sends a WAV file's bytes to the voice service. With `session`, recognition is narrowed to
/// the parameter that session awaits.
pub async fn recognize_file(
    bus: &Bus,
    path: &Path,
    session: Option<&str>,
    deadline: Duration,
) -> anyhow::Result<RecognizeReply> {
    let bytes = std::fs::read(path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    // Check locally first: a bad file gets its name in the error, not a remote one.
    wav::parse(&bytes, &path.display().to_string())?;
    let req = RecognizeRequest {
        wav_base64: Some(base64::engine::general_purpose::STANDARD.encode(&bytes)),
        session: session.map(str::to_string),
        ..Default::default()
    };
    Ok(bus.query(VOICE_RECOGNIZE, &req, deadline).await?)
}

/// Push-to-talk style: the voice service recognizes the file and, when accepted, hands the
/// transcript to `session` itself (as a `UserUtterance` with `asr_confidence`).
pub async fn say_file(
    bus: &Bus,
    path: &Path,
    session: &str,
    lang: Option<&str>,
    worker_location: Option<&str>,
) -> anyhow::Result<RecognizeReply> {
    let bytes = std::fs::read(path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    wav::parse(&bytes, &path.display().to_string())?;
    let req = RecognizeRequest {
        wav_base64: Some(base64::engine::general_purpose::STANDARD.encode(&bytes)),
        session: Some(session.to_string()),
        dispatch: true,
        lang: lang.map(str::to_string),
        worker_location: worker_location.map(str::to_string),
        ..Default::default()
    };
    Ok(bus
        .query(VOICE_RECOGNIZE, &req, Duration::from_secs(30))
        .await?)
}

/// `chat --wav A.wav B.wav ...`: each file one utterance, in order, for `session`. Call it
/// once per turn (when the dialogue awaits input) so narrowing sees the latest question.
pub async fn transcribe_files(
    bus: &Bus,
    paths: &[std::path::PathBuf],
    session: Option<&str>,
) -> anyhow::Result<Vec<RecognizeReply>> {
    let mut out = vec![];
    for p in paths {
        out.push(recognize_file(bus, p, session, Duration::from_secs(30)).await?);
    }
    Ok(out)
}

/// The dialogue input for a recognized file: None when it was rejected as off-command.
pub fn to_utterance(
    r: &RecognizeReply,
    lang: Option<String>,
    worker_location: Option<String>,
) -> Option<UserUtterance> {
    r.accepted.then(|| UserUtterance {
        text: r.text.clone(),
        lang,
        asr_confidence: Some(r.confidence),
        worker_location,
        utterance_id: Some(uuid::Uuid::new_v4()),
    })
}

/// Recognizes a WAV file here, without a mesh, against a JSGF grammar text.
pub fn listen_local(
    path: &Path,
    jsgf: &str,
    parameter: Option<&str>,
) -> Result<Recognition, VoiceError> {
    let bytes =
        std::fs::read(path).map_err(|e| VoiceError::Audio(format!("{}: {e}", path.display())))?;
    let audio = wav::for_model(&bytes, &path.display().to_string())?;
    let mut r = Recognizer::new(&ModelPaths::en_us())?;
    r.set_grammar(jsgf)?;
    let listen = parameter
        .map(|p| Listen::Parameter(p.to_string()))
        .unwrap_or(Listen::Command);
    r.recognize(&audio, &listen)
}

/// `chat --speak`: says a system line in its session's language (blocking; call it from
/// `tokio::task::spawn_blocking`).
pub fn speak_system(u: &SystemUtterance) -> Result<(), VoiceError> {
    tts::speak(
        &u.text,
        &u.lang,
        &tts::Voice::default(),
        &tts::Output::Device,
    )
}
