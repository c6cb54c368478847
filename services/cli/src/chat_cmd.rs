//! `skillmesh chat`: the worker's console. Interactive, or `--json` for scripts: one
//! utterance per line on stdin, one JSON object per line for everything that happens.

use crate::args::ClientArgs;
use clap::Args;
use skillmesh_proto::dialogue::{SystemKind, SystemUtterance, UserUtterance};
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState};
use skillmesh_proto::keys;
use std::collections::BTreeMap;
use std::process::ExitCode;
use std::time::Duration;
use tokio::io::{AsyncBufReadExt, BufReader};
use tokio::sync::mpsc;
use uuid::Uuid;

#[derive(Args, Clone)]
pub struct ChatArgs {
    /// Session id (one per worker); a new one when absent.
    #[arg(long)]
    pub session: Option<String>,
    #[arg(long)]
    pub lang: Option<String>,
    /// Where the worker is.
    #[arg(long, default_value = "workbench")]
    pub at: String,
    /// Machine-readable: utterances from stdin, JSON lines out; exits when input ends and
    /// every job of the session has ended (non-zero if one failed).
    #[arg(long)]
    pub json: bool,
    /// Give up on a job that has not ended after this many seconds (--json).
    #[arg(long, default_value_t = 600)]
    pub job_timeout: u64,
    /// Recorded audio instead of typing: each WAV file is one utterance, used in turn
    /// (recognized by the voice service, `skillmesh service voice`).
    #[arg(long, num_args = 1..)]
    pub wav: Vec<std::path::PathBuf>,
    /// Speak the system's lines with espeak-ng.
    #[arg(long)]
    pub speak: bool,
    /// Push-to-talk (thesis §5.2.2): Enter opens the microphone, Enter closes it; each
    /// recording is one utterance, recognized by the voice service. Needs `arecord`.
    #[arg(long, conflicts_with_all = ["wav", "json"])]
    pub voice: bool,
    #[command(flatten)]
    pub client: ClientArgs,
}

/// Marks a queued turn that is a WAV file rather than typed text.
const WAV_PREFIX: &str = "\u{1}wav:";

enum Seen {
    System(SystemUtterance),
    Job(JobEvent),
}

/// What the console knows about the conversation, to decide when to send the next line and
/// when it is over.
#[derive(Default)]
struct Tracker {
    jobs: BTreeMap<Uuid, Option<JobState>>,
    /// When a job of the session reached its final state.
    ended_at: BTreeMap<Uuid, tokio::time::Instant>,
    /// Jobs whose end the dialogue has told (done / failure / cancelled line with the job id).
    told: std::collections::BTreeSet<Uuid>,
    awaiting: bool,
    last_reply_at: Option<tokio::time::Instant>,
    /// A plan was announced; its job has not shown up yet.
    expect_job: bool,
    /// A job of the session appeared since the last utterance was sent.
    new_job_since_send: bool,
}

/// How long the end of a job may go untold before the console stops waiting for the line.
const END_LINE_GRACE: Duration = Duration::from_secs(3);

impl Tracker {
    fn running(&self) -> usize {
        self.jobs
            .values()
            .filter(|s| !s.is_some_and(|s| s.is_final()))
            .count()
            + usize::from(self.expect_job)
    }
    fn failed(&self) -> usize {
        self.jobs
            .values()
            .filter(|s| matches!(s, Some(s) if s.is_final() && *s != JobState::Succeeded))
            .count()
    }
    fn quiet_for(&self, d: Duration) -> bool {
        self.last_reply_at.is_some_and(|t| t.elapsed() > d)
    }
    /// Every ended job has been told to the worker (or the line is overdue).
    fn ends_told(&self) -> bool {
        self.ended_at
            .iter()
            .all(|(j, t)| self.told.contains(j) || t.elapsed() > END_LINE_GRACE)
    }
    fn sent(&mut self) {
        self.awaiting = false;
        self.last_reply_at = None;
        self.new_job_since_send = false;
    }
    fn see(&mut self, s: &Seen) {
        match s {
            Seen::System(u) => {
                self.awaiting = u.awaiting_input;
                self.last_reply_at = Some(tokio::time::Instant::now());
                if let Some(j) = u.job_id {
                    self.jobs.entry(j).or_insert(None);
                    let ended = self
                        .jobs
                        .get(&j)
                        .is_some_and(|s| s.is_some_and(|s| s.is_final()));
                    let end_line = matches!(u.kind, SystemKind::Done | SystemKind::Failure)
                        || (u.kind == SystemKind::Info && ended);
                    if end_line {
                        self.told.insert(j);
                    }
                }
                if matches!(u.kind, SystemKind::Announce) {
                    self.awaiting = false;
                    // The job's first event may have come before the announcement.
                    self.expect_job = u.job_id.is_none() && !self.new_job_since_send;
                }
            }
            Seen::Job(ev) => {
                if !self.jobs.contains_key(&ev.job_id) {
                    self.expect_job = false;
                    self.new_job_since_send = true;
                }
                let entry = self.jobs.entry(ev.job_id).or_insert(None);
                if let JobEventKind::Job { state, .. } = &ev.kind {
                    *entry = Some(*state);
                    if state.is_final() {
                        self.ended_at
                            .entry(ev.job_id)
                            .or_insert_with(tokio::time::Instant::now);
                    }
                }
            }
        }
    }
}

fn print_json(s: &Seen) {
    let v = match s {
        Seen::System(u) => {
            let mut v = serde_json::to_value(u).unwrap();
            v["type"] = "system".into();
            v
        }
        Seen::Job(ev) => {
            let mut v = serde_json::to_value(ev).unwrap();
            let t = match &ev.kind {
                JobEventKind::Node { .. } => "node",
                JobEventKind::Job { .. } => "job",
                JobEventKind::Say { .. } => "job_say",
                JobEventKind::Log { .. } => "job_log",
            };
            v["type"] = t.into();
            v
        }
    };
    println!("{v}");
}

fn print_human(s: &Seen) {
    match s {
        Seen::System(u) => println!("skillmesh: {}", u.text),
        Seen::Job(ev) => match &ev.kind {
            JobEventKind::Node {
                node_id,
                state,
                robot,
                skill,
                ..
            } => {
                let state = format!("{state:?}").to_lowercase();
                if state == "running" || state == "failed" {
                    println!(
                        "    [{}] {} {} ({node_id}) {state}",
                        &ev.job_id.to_string()[..8],
                        robot.as_deref().unwrap_or(""),
                        skill.as_deref().unwrap_or("")
                    );
                }
            }
            JobEventKind::Job { state, reason } => {
                println!(
                    "    [{}] job {:?}{}",
                    &ev.job_id.to_string()[..8],
                    state,
                    reason
                        .as_ref()
                        .map(|r| format!(": {r}"))
                        .unwrap_or_default()
                )
            }
            _ => {}
        },
    }
}

pub async fn run(a: ChatArgs) -> anyhow::Result<ExitCode> {
    if a.voice {
        // Before anything else: no microphone, no push-to-talk.
        skillmesh_voice_service::push_to_talk::check_recorder()?;
    }
    let session = a
        .session
        .clone()
        .unwrap_or_else(|| format!("console-{}", &Uuid::new_v4().to_string()[..8]));
    let bus = a.client.open().await?;
    let system = bus
        .subscribe::<SystemUtterance>(&keys::dialogue_system(&session))
        .await?;
    let jobs = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let (tx, mut rx) = mpsc::unbounded_channel::<Seen>();
    let t1 = tx.clone();
    tokio::spawn(async move {
        while let Some(i) = system.recv().await {
            if let Ok(u) = i.msg {
                let _ = t1.send(Seen::System(u));
            }
        }
    });
    let sid = session.clone();
    tokio::spawn(async move {
        while let Some(i) = jobs.recv().await {
            if let Ok(ev) = i.msg {
                if ev.session.as_deref() == Some(sid.as_str()) {
                    let _ = tx.send(Seen::Job(ev));
                }
            }
        }
    });
    // The dialogue manager must be there before we speak (a publication nobody hears is lost).
    bus.wait_alive(
        &keys::service_alive("dialogue", "*"),
        Duration::from_secs(30),
    )
    .await
    .map_err(|_| {
        anyhow::anyhow!("no dialogue manager on the bus (is the mesh running? `skillmesh up`)")
    })?;
    tokio::time::sleep(Duration::from_millis(200)).await;
    if !a.json {
        println!("skillmesh chat — session {session}; say what you need, Ctrl-D to leave.");
    }
    let speaker = a.speak.then(|| {
        let (tx, mut rx) = mpsc::unbounded_channel::<SystemUtterance>();
        // One speaker, so lines never overlap.
        tokio::task::spawn_blocking(move || {
            while let Some(u) = rx.blocking_recv() {
                if let Err(e) = skillmesh_voice_service::client::speak_system(&u) {
                    eprintln!("cannot speak: {e}");
                }
            }
        });
        tx
    });
    let speak = |s: &Seen| {
        if let (Some(tx), Seen::System(u)) = (&speaker, s) {
            let _ = tx.send(u.clone());
        }
    };
    let mut lines = BufReader::new(tokio::io::stdin()).lines();
    let mut track = Tracker {
        awaiting: true,
        ..Default::default()
    };
    let send = |text: String| {
        let u = UserUtterance {
            text,
            lang: a.lang.clone(),
            asr_confidence: None,
            worker_location: Some(a.at.clone()),
            utterance_id: Some(Uuid::new_v4()),
        };
        let bus = bus.clone();
        let key = keys::dialogue_user(&session);
        async move { bus.publish(&key, &u).await }
    };
    if a.voice {
        println!("Push-to-talk: press Enter to speak, Enter again when done; Ctrl-D to leave.");
        // Recording reads the terminal itself (blocking); the system's lines print meanwhile.
        let (turn_tx, mut turn_rx) =
            mpsc::unbounded_channel::<Result<std::path::PathBuf, String>>();
        let dir = std::env::temp_dir().join(format!("skillmesh-ptt-{session}"));
        std::fs::create_dir_all(&dir)?;
        let rec_dir = dir.clone();
        tokio::task::spawn_blocking(move || {
            let stdin = std::io::stdin();
            let mut input = stdin.lock();
            for n in 0.. {
                let out = rec_dir.join(format!("turn{n}.wav"));
                match skillmesh_voice_service::push_to_talk::record_turn(&mut input, &out) {
                    Ok(true) => {
                        if turn_tx.send(Ok(out)).is_err() {
                            break;
                        }
                    }
                    Ok(false) => break,
                    Err(e) => {
                        let _ = turn_tx.send(Err(e.to_string()));
                        break;
                    }
                }
            }
        });
        let mut input_open = true;
        loop {
            tokio::select! {
                turn = turn_rx.recv(), if input_open => match turn {
                    Some(Ok(path)) => {
                        let r = skillmesh_voice_service::client::recognize_file(
                            &bus, &path, Some(&session), Duration::from_secs(30),
                        ).await?;
                        match skillmesh_voice_service::client::to_utterance(&r, a.lang.clone(), Some(a.at.clone())) {
                            Some(u) => {
                                println!("(heard: {} — confidence {:.2})", u.text, r.confidence);
                                bus.publish(&keys::dialogue_user(&session), &u).await?;
                            }
                            None => println!("(not understood as a request; press Enter and say it again)"),
                        }
                        let _ = std::fs::remove_file(&path);
                    }
                    Some(Err(e)) => {
                        bus.close().await;
                        let _ = std::fs::remove_dir_all(&dir);
                        anyhow::bail!("{e}");
                    }
                    None => input_open = false,
                },
                Some(s) = rx.recv() => { track.see(&s); speak(&s); print_human(&s); }
                _ = tokio::time::sleep(Duration::from_millis(200)), if !input_open => {
                    if track.running() == 0 { break; }
                }
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
        bus.close().await;
        return Ok(ExitCode::SUCCESS);
    }
    if !a.json && a.wav.is_empty() {
        // Interactive: type whenever you like; the system answers as it goes.
        let mut input_open = true;
        loop {
            tokio::select! {
                line = lines.next_line(), if input_open => match line? {
                    Some(l) if !l.trim().is_empty() => send(l).await?,
                    Some(_) => {}
                    None => input_open = false,
                },
                Some(s) = rx.recv() => { track.see(&s); speak(&s); print_human(&s); }
                _ = tokio::time::sleep(Duration::from_millis(200)), if !input_open => {
                    if track.running() == 0 { break; }
                }
            }
        }
        bus.close().await;
        return Ok(ExitCode::SUCCESS);
    }
    // --json: stdin is read on its own (a driver may write the next line only after it saw
    // the answer); each line is sent when the system awaits input: after a question, or when
    // idle with no job of this session running.
    let (line_tx, mut line_rx) = mpsc::unbounded_channel::<String>();
    if a.wav.is_empty() {
        tokio::spawn(async move {
            while let Ok(Some(l)) = lines.next_line().await {
                if line_tx.send(l).is_err() {
                    break;
                }
            }
        });
    } else {
        // Recorded utterances: each file is a turn (recognized when its turn comes, so the
        // recognizer is narrowed to whatever the dialogue asks by then).
        for f in &a.wav {
            let _ = line_tx.send(format!("{WAV_PREFIX}{}", f.display()));
        }
        drop(line_tx);
    }
    let mut queue: std::collections::VecDeque<String> = Default::default();
    let mut input_open = true;
    let mut sent_any = false;
    let deadline = Duration::from_secs(a.job_timeout);
    let mut since = tokio::time::Instant::now();
    loop {
        tokio::select! {
            line = line_rx.recv(), if input_open => match line {
                Some(l) => queue.push_back(l),
                None => input_open = false,
            },
            ev = rx.recv() => match ev {
                Some(s) => {
                    track.see(&s);
                    speak(&s);
                    if a.json { print_json(&s) } else { print_human(&s) }
                    since = tokio::time::Instant::now();
                }
                None => break,
            },
            _ = tokio::time::sleep(Duration::from_millis(50)) => {}
        }
        let idle = track.running() == 0 && track.quiet_for(Duration::from_millis(300));
        if track.awaiting || idle {
            if let Some(mut text) = queue.pop_front() {
                if let Some(path) = text.strip_prefix(WAV_PREFIX).map(std::path::PathBuf::from) {
                    let r = skillmesh_voice_service::client::recognize_file(
                        &bus,
                        &path,
                        Some(&session),
                        Duration::from_secs(30),
                    )
                    .await?;
                    match skillmesh_voice_service::client::to_utterance(
                        &r,
                        a.lang.clone(),
                        Some(a.at.clone()),
                    ) {
                        Some(u) => {
                            println!(
                                "{}",
                                serde_json::json!({"type": "user", "session": session, "wav": path.display().to_string(), "text": u.text, "asr_confidence": u.asr_confidence})
                            );
                            bus.publish(&keys::dialogue_user(&session), &u).await?;
                            track.sent();
                            sent_any = true;
                            since = tokio::time::Instant::now();
                        }
                        None => println!(
                            "{}",
                            serde_json::json!({"type": "rejected", "session": session, "wav": path.display().to_string()})
                        ),
                    }
                    continue;
                }
                text = text.trim().to_string();
                if !text.is_empty() {
                    println!(
                        "{}",
                        serde_json::json!({"type": "user", "session": session, "text": text})
                    );
                    send(text).await?;
                    track.sent();
                    sent_any = true;
                    since = tokio::time::Instant::now();
                }
                continue;
            }
        }
        let over = !input_open
            && queue.is_empty()
            && track.running() == 0
            && track.ends_told()
            && (!sent_any || track.quiet_for(Duration::from_millis(500)));
        if over {
            break;
        }
        if since.elapsed() > deadline {
            println!(
                "{}",
                serde_json::json!({"type": "timeout", "session": session, "running_jobs": track.running()})
            );
            bus.close().await;
            return Ok(ExitCode::from(3));
        }
    }
    bus.close().await;
    let failed = track.failed();
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(kind: SystemKind, job: Option<Uuid>) -> Seen {
        Seen::System(SystemUtterance {
            session: "s".into(),
            text: String::new(),
            lang: "en".into(),
            kind,
            awaiting_input: matches!(kind, SystemKind::Question | SystemKind::Confirm),
            awaiting_parameter: None,
            job_id: job,
            utterance_id: None,
        })
    }

    fn job(id: Uuid, seq: u64, state: JobState) -> Seen {
        Seen::Job(JobEvent {
            job_id: id,
            seq,
            session: Some("s".into()),
            kind: JobEventKind::Job {
                state,
                reason: None,
            },
        })
    }

    #[test]
    fn a_job_counts_until_it_ends_and_its_end_is_told() {
        let mut t = Tracker::default();
        t.sent();
        t.see(&line(SystemKind::Announce, None));
        assert_eq!(t.running(), 1, "an announced plan is a job to wait for");
        let id = Uuid::new_v4();
        t.see(&job(id, 1, JobState::Running));
        assert_eq!(t.running(), 1);
        t.see(&job(id, 2, JobState::Succeeded));
        assert_eq!(t.running(), 0);
        assert!(!t.told.contains(&id), "the done line has not come yet");
        t.see(&line(SystemKind::Done, Some(id)));
        assert!(t.ends_told());
        assert_eq!(t.failed(), 0);
    }

    #[test]
    fn a_job_event_before_the_announcement_is_not_waited_for_twice() {
        let mut t = Tracker::default();
        t.sent();
        let id = Uuid::new_v4();
        t.see(&job(id, 1, JobState::Running));
        t.see(&line(SystemKind::Announce, None));
        t.see(&job(id, 2, JobState::Failed));
        assert_eq!(t.running(), 0, "the job seen first is the announced one");
        assert_eq!(t.failed(), 1);
    }
}
