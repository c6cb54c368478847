//! Voice over the real mesh (issue 9): the whole §7.5 watch session driven from audio.
//! Sentences are spoken by espeak-ng, sent to the voice service that `skillmesh up` starts,
//! recognized against the grammar the running NLU exports, and handed to the dialogue session
//! like typed input; the KB is checked after every step as in the typed session
//! (`dialogue_sessions.rs`). Steps 1-5 again with white noise at 10 dB SNR: each clip
//! understood, or rejected and said again, never a wrong job. Off-command speech must not reach the dialogue; a
//! question narrows recognition to the awaited parameter.
//!
//! Needs `espeak-ng pocketsphinx pocketsphinx-en-us` (Debian); without them the test says so
//! and passes, unless SKILLMESH_VOICE_REQUIRE=1 (CI) makes that a failure.

use skillmesh_integration_tests::*;
use skillmesh_proto::dialogue::{SystemKind, SystemUtterance};
use skillmesh_proto::keys;
use skillmesh_voice_service::bench::{add_noise, score_words, Voice};
use skillmesh_voice_service::wire::RecognizeReply;
use skillmesh_voice_service::{client, wav, ModelPaths};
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

/// What ends a turn.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Until {
    /// A job's end (done or failure), or a line that awaits the worker without a job running
    /// (a confirmation, a question).
    JobEnd,
    /// The dialogue's first answer (a note, a question, a failure; not job progress).
    Reply,
}

/// One turn: the file goes to the voice service with dispatch; returns its reply and the
/// system lines of the session until the turn ends.
async fn turn(
    bus: &skillmesh_bus::Bus,
    sys: &skillmesh_bus::Subscription<SystemUtterance>,
    session: &str,
    path: &Path,
    until: Until,
) -> (RecognizeReply, Vec<SystemUtterance>) {
    let r = client::say_file(bus, path, session, Some("en"), Some("workbench"))
        .await
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = vec![];
    if !r.dispatched {
        return (r, lines);
    }
    let deadline = tokio::time::Instant::now() + Duration::from_secs(120);
    loop {
        let next = tokio::time::timeout_at(deadline, sys.recv()).await;
        let Ok(Some(i)) = next else {
            panic!(
                "no end of the turn for {} (heard {:?}): {lines:#?}",
                path.display(),
                r.text
            )
        };
        let Ok(u) = i.msg else { continue };
        let end = match until {
            Until::Reply => u.awaiting_input || u.kind != SystemKind::Progress,
            Until::JobEnd => {
                matches!(u.kind, SystemKind::Done | SystemKind::Failure)
                    || matches!(
                        u.kind,
                        SystemKind::Confirm | SystemKind::Question | SystemKind::Rephrase
                    )
            }
        };
        lines.push(u);
        if end {
            return (r, lines);
        }
    }
}

fn text_of(lines: &[SystemUtterance]) -> Vec<String> {
    lines
        .iter()
        .map(|l| format!("{:?}: {}", l.kind, l.text))
        .collect()
}

/// The worker's voice in one session of the mesh.
struct Worker<'a> {
    bus: &'a skillmesh_bus::Bus,
    sys: skillmesh_bus::Subscription<SystemUtterance>,
    session: String,
    dir: PathBuf,
    noisy: bool,
    n: usize,
    /// Noisy clips rejected (and said again without the noise).
    repeated: usize,
    /// Noisy clips understood.
    understood: usize,
}

impl<'a> Worker<'a> {
    async fn new(bus: &'a skillmesh_bus::Bus, session: &str, noisy: bool) -> Worker<'a> {
        Worker {
            bus,
            sys: bus
                .subscribe::<SystemUtterance>(&keys::dialogue_system(session))
                .await
                .unwrap(),
            session: session.to_string(),
            dir: scratch(&format!("voice-{session}")),
            noisy,
            n: 0,
            repeated: 0,
            understood: 0,
        }
    }

    /// Speaks `text` (with the noise of this worker's set). A noisy clip may be rejected —
    /// then nothing reaches the dialogue, and the worker says it again once the noise stops;
    /// one that is accepted must then do the right thing, which the KB checks tell.
    async fn hear(&mut self, text: &str, until: Until) -> (RecognizeReply, Vec<SystemUtterance>) {
        self.n += 1;
        let name = format!("step{}", self.n);
        let p = clip(&self.dir, &name, text, self.noisy);
        let (r, lines) = turn(self.bus, &self.sys, &self.session, &p, until).await;
        if !self.noisy || r.accepted {
            self.understood += usize::from(self.noisy);
            return (r, lines);
        }
        assert!(!r.dispatched && r.text.is_empty(), "{text:?}: {r:?}");
        self.repeated += 1;
        // Said again without the noise — twice at most: the recognizer's front end tracks
        // the noise floor from one utterance to the next, so right after noisy clips a clean
        // one near the bar may be rejected once more.
        let p = clip(&self.dir, &format!("{name}-again"), text, false);
        let (r, lines) = turn(self.bus, &self.sys, &self.session, &p, until).await;
        if r.accepted {
            return (r, lines);
        }
        assert!(!r.dispatched && r.text.is_empty(), "{text:?}: {r:?}");
        let p = clip(&self.dir, &format!("{name}-once-more"), text, false);
        turn(self.bus, &self.sys, &self.session, &p, until).await
    }

    /// Says `text`; the request must be dispatched and end in a finished job (a "You want
    /// me to ...?" confirmation is answered "yes" by voice, heard with the yes/no grammar).
    async fn job(&mut self, text: &str) -> Vec<SystemUtterance> {
        let (r, mut lines) = self.say(text, Until::JobEnd).await;
        if lines.last().map(|l| l.kind) == Some(SystemKind::Confirm) {
            let (ry, more) = self.hear("yes", Until::JobEnd).await;
            // With the yes/no grammar; noise may turn "yes" into "yep" (the job's end, below,
            // shows it was taken as yes).
            assert_eq!(
                ry.search, "answer",
                "a confirmation is heard with the yes/no grammar: {ry:?}"
            );
            assert!(
                self.noisy || ry.text == "yes",
                "clean \"yes\" heard as {ry:?}"
            );
            lines.extend(more);
        }
        let all = text_of(&lines);
        assert!(
            lines.iter().any(|l| l.kind == SystemKind::Announce),
            "{text:?} heard as {:?}: no plan announced: {all:#?}",
            r.text
        );
        assert!(
            lines.iter().any(|l| l.kind == SystemKind::Done)
                && !lines.iter().any(|l| l.kind == SystemKind::Failure),
            "{text:?} heard as {:?} did not finish a job: {all:#?}",
            r.text
        );
        lines
    }

    /// Says `text` and returns the dialogue's reply lines; clean speech must be heard with
    /// every content word of `text` (short function words may differ: "to"/"on", "the"/"a").
    /// A noisy clip that was accepted may use other words for the same thing ("strap" for
    /// "band"); what the words then do is checked in the KB after every step.
    async fn say(&mut self, text: &str, until: Until) -> (RecognizeReply, Vec<SystemUtterance>) {
        let (r, lines) = self.hear(text, until).await;
        assert!(r.accepted && r.dispatched, "{text:?}: {r:?}");
        assert!(r.confidence > 0.0 && r.confidence <= 1.0, "{r:?}");
        if !self.noisy {
            // Codes may be heard either way the grammar writes them ("a3" / "a 3").
            let heard = score_words(&r.text);
            for w in score_words(text).iter().filter(|w| w.len() > 3) {
                assert!(heard.contains(w), "{text:?}: `{w}` not heard: {r:?}");
            }
        }
        (r, lines)
    }
}

fn joined_to(mesh: &Mesh, id: &str) -> String {
    property(&mesh.cli_json(&["kb", "show", id, "--json"]), "joined_to")
        .as_str()
        .unwrap_or_default()
        .to_string()
}

fn is_a(mesh: &Mesh, id: &str, concept: &str) -> bool {
    let v = mesh.cli_json(&["kb", "show", id, "--json"]);
    ["concepts", "ancestors"].iter().any(|k| {
        v[*k]
            .as_array()
            .is_some_and(|a| a.iter().any(|c| c == concept))
    })
}

/// Thesis §7.5 from speech (clean, or with 10 dB white noise): the steps of the typed
/// session up to `through` (8: all), with their KB checks. Returns how many noisy clips were
/// understood and how many were rejected and said again.
async fn worker_session(
    mesh: &Mesh,
    bus: &skillmesh_bus::Bus,
    session: &str,
    noisy: bool,
    through: u8,
) -> (usize, usize) {
    let housing = "edelgold_b_minus";
    assert_eq!(mesh.kb_location(housing), "storage");
    let screws_before = mesh.instances_at("WatchScrew", "workbench");
    let mut w = Worker::new(bus, session, noisy).await;

    // 1. The housing comes to the workbench.
    w.job("please bring me the edelgold b minus").await;
    assert_eq!(mesh.kb_location(housing), "workbench");

    // 2. The clockwork.
    w.job("i need a precise clock a3").await;
    assert_eq!(mesh.kb_location("precise_clock_a3"), "workbench");

    // 3. The screws that fit the workpiece.
    let lines = w.job("hand me the appropriate screws").await;
    let new_screws: Vec<String> = mesh
        .instances_at("WatchScrew", "workbench")
        .into_iter()
        .filter(|s| !screws_before.contains(s))
        .collect();
    assert_eq!(
        new_screws.len(),
        1,
        "{new_screws:?}: {:#?}",
        text_of(&lines)
    );

    // 4. The worker screws the clockwork in and says so: the KB records the join.
    let (_, lines) = w.say("i have screwed the clockwork in", Until::Reply).await;
    assert_eq!(
        joined_to(mesh, "precise_clock_a3"),
        housing,
        "{:#?}",
        text_of(&lines)
    );
    assert_eq!(mesh.kb_location("precise_clock_a3"), housing);
    assert!(
        !is_a(mesh, housing, "FinishedWristwatch"),
        "not finished yet"
    );

    // 5. YuMi glues the cover glass on; the housing comes back to the worker.
    w.job("glue a crystalclear 45 mm cover glass to my current workpiece")
        .await;
    assert_eq!(joined_to(mesh, "crystalclear_45mm"), housing);
    assert_eq!(mesh.kb_location("crystalclear_45mm"), housing);
    assert_eq!(mesh.kb_location(housing), "workbench");
    if through == 5 {
        return (w.understood, w.repeated);
    }

    // 6. The band.
    w.job("supply me with a set of brown leather band").await;
    assert_eq!(mesh.kb_location("brown_leather_band"), "workbench");

    // 7. The worker attaches the band: the watch is finished.
    let (_, lines) = w.say("the band is attached", Until::Reply).await;
    assert_eq!(
        joined_to(mesh, "brown_leather_band"),
        housing,
        "{:#?}",
        text_of(&lines)
    );
    assert!(
        is_a(mesh, housing, "FinishedWristwatch"),
        "the watch is finished: {:#?}",
        text_of(&lines)
    );

    // 8. Shipping.
    w.job("send the finished watch to the customer").await;
    assert_eq!(mesh.kb_location(housing), "shipping");
    for part in [
        "precise_clock_a3",
        "crystalclear_45mm",
        "brown_leather_band",
    ] {
        assert_eq!(
            mesh.kb_location(part),
            housing,
            "{part} travels inside the watch"
        );
    }
    (w.understood, w.repeated)
}

async fn voice_mesh(name: &str) -> Option<(Mesh, skillmesh_bus::Bus)> {
    if !tools_present() {
        return None;
    }
    // `skillmesh up` starts the voice service itself where the recognizer is installed.
    let mesh = Mesh::start(BIN.as_ref(), name, "mrk40", 100.0);
    let bus = mesh.bus().await;
    wait_service(&bus, "voice", Duration::from_secs(90)).await;
    Some((mesh, bus))
}

#[tokio::test(flavor = "multi_thread")]
async fn the_whole_watch_session_runs_from_clean_speech() {
    let Some((mesh, bus)) = voice_mesh("voice-clean").await else {
        return;
    };
    worker_session(&mesh, &bus, "voice-75-clean", false, 8).await;

    // `skillmesh listen` prints the transcript and confidence.
    let dir = scratch("voice-listen");
    let p = clip(&dir, "clock", "i need a precise clock a3", false);
    let v = mesh.cli_json(&["listen", p.to_str().unwrap(), "--json"]);
    assert_eq!(v["accepted"], true, "{v}");
    assert_eq!(
        score_words(v["text"].as_str().unwrap_or_default()),
        score_words("i need a precise clock a3"),
        "{v}"
    );
}

#[tokio::test(flavor = "multi_thread")]
async fn noisy_requests_questions_and_off_command_speech() {
    let Some((mesh, bus)) = voice_mesh("voice-narrow").await else {
        return;
    };
    let dir = scratch("voice-narrow-clips");

    // §7.5 steps 1-5 with 10 dB white noise: each clip is understood (and then does the right
    // thing, the KB checks tell) or rejected and said again without the noise. (Step 6,
    // "supply me with a set of brown leather band", is not reliable yet: how it is heard
    // depends on the cepstral mean the decoder carries from earlier utterances; see the
    // voice README.)
    let (understood, repeated) = worker_session(&mesh, &bus, "voice-noisy", true, 5).await;
    eprintln!("noisy session: {understood} clips understood, {repeated} rejected and repeated");
    assert!(
        understood >= 1,
        "no noisy clip understood ({repeated} rejected and repeated)"
    );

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
    let (r, lines) = turn(&bus, &sys, session, &p, Until::JobEnd).await;
    assert_eq!(r.search, "parameter:object", "{r:?}");
    assert!(r.text.contains("berger classic"), "{r:?}");
    assert!(
        lines.iter().any(|l| matches!(
            l.kind,
            SystemKind::Announce | SystemKind::Done | SystemKind::Confirm
        )),
        "{:#?}",
        text_of(&lines)
    );

    // Off-command speech is rejected and never reaches the dialogue.
    let session = "voice-off";
    let sys = bus
        .subscribe::<SystemUtterance>(&keys::dialogue_system(session))
        .await
        .unwrap();
    for (i, text) in ["what time is it", "the weather is nice today"]
        .iter()
        .enumerate()
    {
        let p = clip(&dir, &format!("off{i}"), text, false);
        let (r, _) = turn(&bus, &sys, session, &p, Until::Reply).await;
        assert!(
            !r.accepted && !r.dispatched && r.text.is_empty(),
            "{text:?}: {r:?}"
        );
    }
    let heard = tokio::time::timeout(Duration::from_secs(3), sys.recv()).await;
    assert!(
        heard.is_err(),
        "the dialogue answered a rejected clip: {heard:?}"
    );
}

#[test]
fn push_to_talk_says_clearly_when_it_cannot_record() {
    if skillmesh_voice_service::push_to_talk::check_recorder().is_ok() {
        eprintln!("skipped: this machine has a recorder and a capture device");
        return;
    }
    // Checked before the console connects anywhere: no mesh needed.
    let out = run_cli(
        BIN.as_ref(),
        &["chat", "--voice", "--connect", "tcp/127.0.0.1:9"],
    );
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("arecord") || err.contains("no recording device"),
        "{err}"
    );
    // Push-to-talk is interactive: not with recorded files or JSON lines.
    let out = run_cli(BIN.as_ref(), &["chat", "--voice", "--json"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("cannot be used with"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
