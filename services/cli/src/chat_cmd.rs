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
    #[command(flatten)]
    pub client: ClientArgs,
}

enum Seen {
    System(SystemUtterance),
    Job(JobEvent),
}

#[derive(Default)]
struct Tracker {
    jobs: BTreeMap<Uuid, Option<JobState>>,
    awaiting: bool,
    last_reply_at: Option<tokio::time::Instant>,
    /// A plan was announced; its job has not shown up yet.
    expect_job: bool,
}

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
    fn see(&mut self, s: &Seen) {
        match s {
            Seen::System(u) => {
                self.awaiting = u.awaiting_input;
                self.last_reply_at = Some(tokio::time::Instant::now());
                if let Some(j) = u.job_id {
                    self.jobs.entry(j).or_insert(None);
                }
                if matches!(u.kind, SystemKind::Announce) {
                    self.awaiting = false;
                    self.expect_job = u.job_id.is_none();
                }
            }
            Seen::Job(ev) => {
                if !self.jobs.contains_key(&ev.job_id) {
                    self.expect_job = false;
                }
                let entry = self.jobs.entry(ev.job_id).or_insert(None);
                if let JobEventKind::Job { state, .. } = &ev.kind {
                    *entry = Some(*state);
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
    if !a.json {
        // Interactive: type whenever you like; the system answers as it goes.
        let mut input_open = true;
        loop {
            tokio::select! {
                line = lines.next_line(), if input_open => match line? {
                    Some(l) if !l.trim().is_empty() => send(l).await?,
                    Some(_) => {}
                    None => input_open = false,
                },
                Some(s) = rx.recv() => { track.see(&s); print_human(&s); }
                _ = tokio::time::sleep(Duration::from_millis(200)), if !input_open => {
                    if track.running() == 0 { break; }
                }
            }
        }
        bus.close().await;
        return Ok(ExitCode::SUCCESS);
    }
    // --json: send each utterance when the system awaits input (a question, or idle with no
    // job of this session running).
    let mut pending: Option<String> = lines.next_line().await?;
    let deadline = Duration::from_secs(a.job_timeout);
    let mut since = tokio::time::Instant::now();
    loop {
        let ready = track.awaiting
            || (track.running() == 0
                && track
                    .last_reply_at
                    .is_some_and(|t| t.elapsed() > Duration::from_millis(300)));
        if let Some(text) = pending.take() {
            if ready {
                if !text.trim().is_empty() {
                    println!(
                        "{}",
                        serde_json::json!({"type": "user", "session": session, "text": text})
                    );
                    send(text).await?;
                    track.awaiting = false;
                    track.last_reply_at = None;
                    since = tokio::time::Instant::now();
                }
                pending = lines.next_line().await?;
                continue;
            }
            pending = Some(text);
        } else if track.running() == 0
            && track
                .last_reply_at
                .is_some_and(|t| t.elapsed() > Duration::from_millis(500))
        {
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
        match tokio::time::timeout(Duration::from_millis(100), rx.recv()).await {
            Ok(Some(s)) => {
                track.see(&s);
                print_json(&s);
                since = tokio::time::Instant::now();
            }
            Ok(None) => break,
            Err(_) => {}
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
