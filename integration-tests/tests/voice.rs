//! Voice over the real mesh (issue 9): the §7.5 watch session driven from audio. Sentences are
//! spoken by espeak-ng, sent to `skillmesh service voice`, recognized against the grammar the
//! running NLU exports, and handed to the dialogue session like typed input. A second set has
//! white noise at 10 dB SNR. Off-command speech must not reach the dialogue.
//!
//! Needs `espeak-ng pocketsphinx pocketsphinx-en-us` (Debian); without them the test says so
//! and passes, unless SKILLMESH_VOICE_REQUIRE=1 (CI) makes that a failure.

use skillmesh_integration_tests::*;
use skillmesh_proto::dialogue::{SystemKind, SystemUtterance};
use skillmesh_proto::keys;
use skillmesh_voice::bench::{add_noise, Voice};
use skillmesh_voice::wire::RecognizeReply;
use skillmesh_voice::{client, wav, ModelPaths};
use std::path::{Path, PathBuf};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

fn tools_present() -> bool {
    let ok = Voice::EspeakUs.available() && ModelPaths::en_us().check().is_ok();
    if !ok {
        assert!(
            std::env::var_os("SKILLMESH_VOICE_REQUIRE").is_none(),
            "espeak-ng or pocketsphinx-en-us missing and SKILLMESH_VOICE_REQUIRE is set"
        );
        eprintln!("skipped: install espeak-ng pocketsphinx pocketsphinx-en-us");
    }
    ok
}

/// `text` spoken by espeak-ng into `dir/name.wav`, with 10 dB white noise when `noisy`.
fn clip(dir: &Path, name: &str, text: &str, noisy: bool) -> PathBuf {
    let p = dir.join(format!("{name}.wav"));
    Voice::EspeakUs.synthesize(text, &p).unwrap();
    if noisy {
        let a = wav::for_model(&std::fs::read(&p).unwrap(), name).unwrap();
        std::fs::write(&p, wav::encode(&add_noise(&a, 10.0, name.len() as u64))).unwrap();
    }
    p
}

/// One turn: the file goes to the voice service with dispatch; returns its reply and the
/// system lines of the session until the dialogue awaits the worker again or a job ended.
async fn turn(
    bus: &skillmesh_bus::Bus,
    sys: &skillmesh_bus::Subscription<SystemUtterance>,
    session: &str,
    path: &Path,
) -> (RecognizeReply, Vec<SystemUtterance>) {
    let r = client::say_file(bus, path, session, Some("en"), Some("workbench"))
        .await
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = vec![];
    if !r.dispatched {
        return (r, lines);
    }
    let deadline = tokio::time::Instant::now() + Duration::from_secs(90);
    loop {
        let next = tokio::time::timeout_at(deadline, sys.recv()).await;
        let Ok(Some(i)) = next else {
            panic!("no end of the turn for {}: {lines:?}", path.display())
        };
        let Ok(u) = i.msg else { continue };
        let end = u.awaiting_input || matches!(u.kind, SystemKind::Done | SystemKind::Failure);
        lines.push(u);
        if end {
            return (r, lines);
        }
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn the_watch_session_runs_from_speech_clean_and_with_noise() {
    if !tools_present() {
        return;
    }
    // `skillmesh up` starts the voice service itself where the recognizer is installed.
    let mesh = Mesh::start(BIN.as_ref(), "voice", "mrk40", 100.0);
    let bus = mesh.bus().await;
    wait_service(&bus, "voice", Duration::from_secs(90)).await;
    let dir = scratch("voice-clips");
    let yes = clip(&dir, "yes", "yes", false);

    // §7.5 steps 1 and 2 clean, steps 3 and 6 with noise; each must end in a finished job.
    let steps = [
        (
            "clean",
            false,
            "please bring me the edelgold b minus",
            "EdelGold B-",
        ),
        (
            "clean",
            false,
            "i need a precise clock a3",
            "Precise Clock A3",
        ),
        ("noisy", true, "hand me the appropriate screws", "screw"),
        (
            "noisy",
            true,
            "supply me with a set of brown leather band",
            "leather",
        ),
    ];
    for (i, (set, noisy, text, object)) in steps.iter().enumerate() {
        let session = format!("voice-{set}");
        let sys = bus
            .subscribe::<SystemUtterance>(&keys::dialogue_system(&session))
            .await
            .unwrap();
        let p = clip(&dir, &format!("step{i}"), text, *noisy);
        let (r, mut lines) = turn(&bus, &sys, &session, &p).await;
        assert!(r.accepted && r.dispatched, "{set} {text:?}: {r:?}");
        assert!(r.confidence > 0.0 && r.confidence <= 1.0, "{r:?}");
        if lines.last().map(|l| l.kind) == Some(SystemKind::Confirm) {
            // The dialogue asks "You want me to ...?": answered by voice, heard as yes/no only.
            let (ry, more) = turn(&bus, &sys, &session, &yes).await;
            assert_eq!(
                (ry.text.as_str(), ry.search.as_str()),
                ("yes", "answer"),
                "{ry:?}"
            );
            lines.extend(more);
        }
        let all: Vec<String> = lines
            .iter()
            .map(|l| format!("{:?}: {}", l.kind, l.text))
            .collect();
        assert!(
            lines.iter().any(|l| l.kind == SystemKind::Done),
            "{set} {text:?} heard as {:?} did not finish a job: {all:#?}",
            r.text
        );
        assert!(
            all.iter()
                .any(|l| l.to_lowercase().contains(&object.to_lowercase())),
            "{text:?}: no line names {object}: {all:#?}"
        );
    }

    // A question narrows recognition: "bring me" typed, the object answered by voice.
    let session = "voice-narrow";
    let (events, ok) = mesh.chat(session, None, &["bring me"]);
    assert!(ok, "{events:?}");
    assert!(
        events.iter().any(|e| e["awaiting_parameter"] == "object"),
        "no question for the object: {events:?}"
    );
    let sys = bus
        .subscribe::<SystemUtterance>(&keys::dialogue_system(session))
        .await
        .unwrap();
    let p = clip(&dir, "answer", "the berger classic housing", false);
    let (r, lines) = turn(&bus, &sys, session, &p).await;
    assert_eq!(r.search, "parameter:object", "{r:?}");
    assert!(r.text.contains("berger classic"), "{r:?}");
    assert!(
        lines.iter().any(|l| matches!(
            l.kind,
            SystemKind::Announce | SystemKind::Done | SystemKind::Confirm
        )),
        "{lines:?}"
    );

    // Off-command speech is rejected and never reaches the dialogue.
    let session = "voice-off";
    let sys = bus
        .subscribe::<SystemUtterance>(&keys::dialogue_system(session))
        .await
        .unwrap();
    let p = clip(&dir, "off", "what time is it", false);
    let (r, _) = turn(&bus, &sys, session, &p).await;
    assert!(!r.accepted && !r.dispatched && r.text.is_empty(), "{r:?}");
    let heard = tokio::time::timeout(Duration::from_secs(3), sys.recv()).await;
    assert!(
        heard.is_err(),
        "the dialogue answered a rejected clip: {heard:?}"
    );

    // `skillmesh listen` prints the transcript and confidence.
    let v = mesh.cli_json(&["listen", dir.join("step1.wav").to_str().unwrap(), "--json"]);
    assert_eq!(v["accepted"], true, "{v}");
    assert!(
        v["text"].as_str().unwrap_or("").contains("precise clock"),
        "{v}"
    );
}
