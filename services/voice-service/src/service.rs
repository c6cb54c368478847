//! The voice service: audio in, text to the dialogue session out (thesis §5.2.2).
//!
//! One recognizer lives on its own thread for the life of the service (the decoder is not
//! thread-safe, and its model loads once). The grammar is the NLU's JSGF export, fetched at
//! start and again on every `skillmesh/nlu/model` event (the NLU retrains when the KB changes,
//! so new products become speakable). The service follows every session's system lines and
//! narrows recognition to the parameter a session awaits.

use std::collections::HashMap;
use std::future::Future;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use base64::Engine as _;
use skillmesh_bus::{Bus, QueryCtx};
use skillmesh_proto::dialogue::{SystemKind, SystemUtterance, UserUtterance};
use skillmesh_proto::envelope::{ErrorCode, ErrorReply};
use skillmesh_proto::keys;
use skillmesh_proto::nlu::{ExportReply, ExportRequest, ModelEvent};
use tokio::sync::{mpsc, oneshot};

use crate::wire::{RecognizeReply, RecognizeRequest, VOICE_RECOGNIZE};
use crate::{wav, Listen, ModelPaths, Recognition, Recognizer, VoiceError};

#[derive(Clone, Debug)]
pub struct VoiceConfig {
    pub model: ModelPaths,
    /// Language of the grammar asked from the NLU (speech input is English; see README).
    pub lang: String,
    /// Largest WAV accepted, bytes.
    pub max_wav_bytes: usize,
}

impl Default for VoiceConfig {
    fn default() -> Self {
        VoiceConfig {
            model: ModelPaths::en_us(),
            lang: "en".into(),
            max_wav_bytes: 8 * 1024 * 1024,
        }
    }
}

enum Job {
    Grammar(String, u64),
    Recognize(
        wav::Audio,
        Listen,
        oneshot::Sender<Result<(Recognition, u64), VoiceError>>,
    ),
}

/// The recognizer thread: grammars and audio come in order over one channel.
fn spawn_recognizer(model: ModelPaths) -> Result<mpsc::UnboundedSender<Job>, VoiceError> {
    let mut rec = Recognizer::new(&model)?;
    let (tx, mut rx) = mpsc::unbounded_channel::<Job>();
    std::thread::Builder::new()
        .name("recognizer".into())
        .spawn(move || {
            let mut version = 0;
            while let Some(job) = rx.blocking_recv() {
                match job {
                    Job::Grammar(g, v) => match rec.set_grammar(&g) {
                        Ok(()) => {
                            version = v;
                            tracing::info!(
                                version = v,
                                words = rec.entries().len(),
                                "voice grammar loaded"
                            );
                        }
                        Err(e) => tracing::error!(version = v, "voice grammar refused: {e}"),
                    },
                    Job::Recognize(audio, listen, reply) => {
                        let _ = reply.send(rec.recognize(&audio, &listen).map(|r| (r, version)));
                    }
                }
            }
        })
        .map_err(|e| VoiceError::Engine(format!("cannot start the recognizer thread: {e}")))?;
    Ok(tx)
}

async fn fetch_grammar(bus: &Bus, lang: &str, deadline: Duration) -> anyhow::Result<ExportReply> {
    let req = ExportRequest {
        lang: Some(lang.to_string()),
    };
    Ok(bus.query(&keys::nlu_export("jsgf"), &req, deadline).await?)
}

fn err(code: ErrorCode, msg: impl Into<String>) -> ErrorReply {
    ErrorReply::new(code, msg)
}

fn audio_of(req: &RecognizeRequest, max: usize) -> Result<wav::Audio, ErrorReply> {
    let (bytes, what) = match (&req.wav_base64, &req.path) {
        (Some(b), None) => (
            base64::engine::general_purpose::STANDARD
                .decode(b.trim())
                .map_err(|e| err(ErrorCode::BadRequest, format!("wav_base64: {e}")))?,
            "wav_base64".to_string(),
        ),
        (None, Some(p)) => (
            std::fs::read(p).map_err(|e| err(ErrorCode::NotFound, format!("path {p}: {e}")))?,
            p.clone(),
        ),
        _ => {
            return Err(err(
                ErrorCode::BadRequest,
                "give exactly one of `wav_base64` and `path`",
            ))
        }
    };
    if bytes.len() > max {
        return Err(err(
            ErrorCode::Invalid,
            format!(
                "{what}: {} bytes, more than the {max} accepted",
                bytes.len()
            ),
        ));
    }
    wav::for_model(&bytes, &what).map_err(|e| err(ErrorCode::Invalid, e.to_string()))
}

/// Runs the voice service until `shutdown` resolves.
pub async fn run(
    cfg: VoiceConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    let jobs = spawn_recognizer(cfg.model.clone())?;
    let first = fetch_grammar(&bus, &cfg.lang, Duration::from_secs(60)).await?;
    let _ = jobs.send(Job::Grammar(first.content, first.model_version));

    // Grammar follows the NLU model.
    let models = bus.subscribe::<ModelEvent>(keys::NLU_MODEL).await?;
    let (b, j, lang) = (bus.clone(), jobs.clone(), cfg.lang.clone());
    let _grammar_task = tokio::spawn(async move {
        while let Some(ev) = models.recv().await {
            let Ok(ev) = ev.msg else { continue };
            match fetch_grammar(&b, &lang, Duration::from_secs(10)).await {
                Ok(g) => {
                    let _ = j.send(Job::Grammar(g.content, g.model_version.max(ev.version)));
                }
                Err(e) => {
                    tracing::warn!(version = ev.version, "could not fetch the new grammar: {e}")
                }
            }
        }
    });

    // What each session awaits.
    let awaiting: Arc<Mutex<HashMap<String, Listen>>> = Default::default();
    let system = bus
        .subscribe::<SystemUtterance>("skillmesh/dialogue/*/system")
        .await?;
    let aw = awaiting.clone();
    let _system_task = tokio::spawn(async move {
        while let Some(i) = system.recv().await {
            let Ok(u) = i.msg else { continue };
            if let Ok(mut m) = aw.lock() {
                m.insert(u.session.clone(), listen_after(&u));
            }
        }
    });

    let (b, max) = (bus.clone(), cfg.max_wav_bytes);
    let _served = bus
        .serve(
            VOICE_RECOGNIZE,
            move |_ctx: QueryCtx, req: RecognizeRequest| {
                let (jobs, awaiting, bus) = (jobs.clone(), awaiting.clone(), b.clone());
                async move {
                    let audio = audio_of(&req, max)?;
                    let seconds = audio.seconds();
                    let listen = match (&req.parameter, &req.session) {
                        (Some(p), _) => Listen::Parameter(p.clone()),
                        (None, Some(s)) => awaiting
                            .lock()
                            .ok()
                            .and_then(|m| m.get(s).cloned())
                            .unwrap_or(Listen::Command),
                        (None, None) => Listen::Command,
                    };
                    let (tx, rx) = oneshot::channel();
                    jobs.send(Job::Recognize(audio, listen, tx))
                        .map_err(|_| err(ErrorCode::Unavailable, "the recognizer stopped"))?;
                    let (r, version) = rx
                        .await
                        .map_err(|_| err(ErrorCode::Unavailable, "the recognizer stopped"))?
                        .map_err(|e| err(ErrorCode::Unavailable, e.to_string()))?;
                    let mut dispatched = false;
                    if req.dispatch && r.accepted {
                        let Some(session) = &req.session else {
                            return Err(err(ErrorCode::BadRequest, "`dispatch` needs a `session`"));
                        };
                        let u = utterance(
                            &r,
                            req.lang.clone(),
                            req.worker_location.clone(),
                            req.utterance_id,
                        );
                        bus.publish(&keys::dialogue_user(session), &u)
                            .await
                            .map_err(|e| err(ErrorCode::Unavailable, e.to_string()))?;
                        dispatched = true;
                    }
                    Ok(RecognizeReply {
                        text: r.text,
                        confidence: r.confidence,
                        accepted: r.accepted,
                        search: r.search,
                        decode_ms: r.decode_ms,
                        audio_seconds: seconds,
                        grammar_version: version,
                        dispatched,
                    })
                }
            },
        )
        .await?;
    let _presence = skillmesh_bus::announce(&bus, "voice", || {
        let mut m = serde_json::Map::new();
        m.insert("recognize".into(), VOICE_RECOGNIZE.into());
        m
    })
    .await?;
    tracing::info!("voice service ready on {VOICE_RECOGNIZE}");
    shutdown.await;
    Ok(())
}

/// What to listen for after a system line: its awaited parameter's values, yes/no after a
/// "Did you mean ...?", else any command.
pub fn listen_after(u: &SystemUtterance) -> Listen {
    match (u.awaiting_input, &u.awaiting_parameter, u.kind) {
        (true, Some(p), _) => Listen::Parameter(p.clone()),
        (true, None, SystemKind::Confirm) => Listen::Answer,
        _ => Listen::Command,
    }
}

/// The dialogue input for an accepted recognition: the transcript as if typed, with the
/// recognizer's confidence.
pub fn utterance(
    r: &Recognition,
    lang: Option<String>,
    worker_location: Option<String>,
    utterance_id: Option<uuid::Uuid>,
) -> UserUtterance {
    UserUtterance {
        text: r.text.clone(),
        lang,
        asr_confidence: Some(r.confidence),
        worker_location,
        utterance_id: utterance_id.or_else(|| Some(uuid::Uuid::new_v4())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(kind: SystemKind, awaiting: bool, param: Option<&str>) -> SystemUtterance {
        SystemUtterance {
            session: "s".into(),
            text: "t".into(),
            lang: "en".into(),
            kind,
            awaiting_input: awaiting,
            awaiting_parameter: param.map(str::to_string),
            job_id: None,
            utterance_id: None,
        }
    }

    #[test]
    fn listens_for_what_the_dialogue_awaits() {
        assert_eq!(
            listen_after(&line(SystemKind::Question, true, Some("object"))),
            Listen::Parameter("object".into())
        );
        assert_eq!(
            listen_after(&line(SystemKind::Confirm, true, None)),
            Listen::Answer
        );
        assert_eq!(
            listen_after(&line(SystemKind::Done, false, None)),
            Listen::Command
        );
        // A parameter no longer awaited (the job went on) is not listened for.
        assert_eq!(
            listen_after(&line(SystemKind::Announce, false, Some("object"))),
            Listen::Command
        );
    }

    #[test]
    fn audio_needs_exactly_one_source_and_names_bad_bytes() {
        let none = RecognizeRequest::default();
        assert_eq!(
            audio_of(&none, 100).unwrap_err().code,
            ErrorCode::BadRequest
        );
        let bad = RecognizeRequest {
            wav_base64: Some("bm90IGEgd2F2".into()),
            ..Default::default()
        };
        let e = audio_of(&bad, 100).unwrap_err();
        assert!(
            e.message.contains("wav_base64") && e.message.contains("RIFF"),
            "{}",
            e.message
        );
        let big = RecognizeRequest {
            wav_base64: Some("bm90IGEgd2F2".into()),
            ..Default::default()
        };
        assert_eq!(audio_of(&big, 3).unwrap_err().code, ErrorCode::Invalid);
        let missing = RecognizeRequest {
            path: Some("/nonexistent/x.wav".into()),
            ..Default::default()
        };
        assert_eq!(
            audio_of(&missing, 100).unwrap_err().code,
            ErrorCode::NotFound
        );
    }
}
