//! `skillmesh bench dialogue`: scripted worker sessions (`tasks/<world>/eval/sessions/*.yaml`)
//! played against a real mesh (`skillmesh up --detach --sim-speed 0` per world, simulated
//! robots), one fresh dialogue session per script, the KB reloaded from disk between scripts.
//!
//! Each turn's expectation is one act: `run` (a job of this task and these arguments starts),
//! `ask` (a question, nothing runs), `confirm` (a yes/no question), `refuse` (a reason why
//! not, nothing runs), `answer` (a reply to a question; `mentions` = KB ids whose label it
//! must contain), `cancel` (a job of the session is cancelled), `ack` (acknowledged, nothing
//! runs). What the system did is read off its lines and the session's job events. A turn is
//! right on the first try when the act (and for `run` the task and every expected argument)
//! matches; a `run` that the system only confirmed is answered "yes" and counted right in the
//! end if the job then matches. A job that starts where none should, or with other arguments,
//! is a wrong run — the worst outcome.

use serde::Deserialize;
use serde_json::{json, Value};
use skillmesh_bus::{Bus, BusConfig};
use skillmesh_proto::dialogue::{SystemKind, SystemUtterance, UserUtterance};
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState, JobView};
use skillmesh_proto::kb::InstanceView;
use skillmesh_proto::{keys, Empty, TaskCall};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Duration;
use tokio::sync::mpsc;
use tokio::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON (the only form of this benchmark's report).
    #[arg(long)]
    pub json: bool,
    /// Only this world (default: every world with `eval/sessions/`).
    #[arg(long)]
    pub world: Option<String>,
    /// Folder holding `tasks/` and `kb/` (default: the source checkout, else `.`).
    #[arg(long)]
    pub root: Option<PathBuf>,
    /// Seconds to wait for the system's reaction to one utterance.
    #[arg(long, default_value_t = 20)]
    pub turn_timeout: u64,
    /// Include every turn in the report (the words said and heard).
    #[arg(long)]
    pub turns: bool,
    /// Simulated robots' speed-up; jobs must last long enough for a worker's "stop" to
    /// find them running.
    #[arg(long, default_value_t = 20.0)]
    pub sim_speed: f64,
    /// Run the mesh of another `skillmesh` binary (e.g. an older build) on the same
    /// sessions, to compare dialogue managers.
    #[arg(long)]
    pub up_bin: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Script {
    world: String,
    lang: String,
    turns: Vec<Turn>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Turn {
    say: String,
    expect: Expect,
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct Expect {
    act: Act,
    #[serde(default)]
    task: Option<String>,
    #[serde(default)]
    args: BTreeMap<String, Value>,
    #[serde(default)]
    mentions: Vec<String>,
}

#[derive(Deserialize, Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
enum Act {
    Run,
    Ask,
    Confirm,
    Refuse,
    Answer,
    Cancel,
    Ack,
    /// Said nothing decisive (a rephrase request, or silence).
    Rephrase,
}

impl Act {
    fn name(self) -> &'static str {
        match self {
            Act::Run => "run",
            Act::Ask => "ask",
            Act::Confirm => "confirm",
            Act::Refuse => "refuse",
            Act::Answer => "answer",
            Act::Cancel => "cancel",
            Act::Ack => "ack",
            Act::Rephrase => "rephrase",
        }
    }
}

/// What the system did after one utterance.
struct Reaction {
    act: Act,
    lines: Vec<String>,
    job: Option<TaskCall>,
}

enum Heard {
    System(SystemUtterance),
    Job(JobEvent),
}

fn scripts(dir: &Path) -> anyhow::Result<Vec<(String, Script)>> {
    let files = crate::bench_mesh::yaml_files(dir)?;
    files
        .into_iter()
        .map(|f| {
            let text = std::fs::read_to_string(&f)?;
            let s: Script =
                serde_yaml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", f.display()))?;
            Ok((f.file_name().unwrap().to_string_lossy().into_owned(), s))
        })
        .collect()
}

/// The session lines and job events of the mesh, as one stream.
async fn listen(bus: &Bus) -> anyhow::Result<mpsc::UnboundedReceiver<Heard>> {
    let (tx, rx) = mpsc::unbounded_channel::<Heard>();
    let system = bus
        .subscribe::<SystemUtterance>("skillmesh/dialogue/*/system")
        .await?;
    let jobs = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let t = tx.clone();
    tokio::spawn(async move {
        while let Some(i) = system.recv().await {
            if let Ok(m) = i.msg {
                let _ = t.send(Heard::System(m));
            }
        }
    });
    tokio::spawn(async move {
        while let Some(i) = jobs.recv().await {
            if let Ok(m) = i.msg {
                let _ = tx.send(Heard::Job(m));
            }
        }
    });
    Ok(rx)
}

/// One scripted worker session on the bus.
struct Conversation<'a> {
    bus: &'a Bus,
    session: String,
    lang: String,
    rx: &'a mut mpsc::UnboundedReceiver<Heard>,
    timeout: Duration,
    /// Jobs of this session seen so far.
    known: std::collections::BTreeSet<uuid::Uuid>,
}

impl Conversation<'_> {
    /// Sends one utterance and reads the reaction: the first decisive line of the session,
    /// and for a started job its call (waiting, untimed, until the job has ended unless
    /// `wait_end` is false).
    async fn turn(&mut self, text: &str, wait_end: bool) -> anyhow::Result<Reaction> {
        while self.rx.try_recv().is_ok() {}
        self.bus
            .publish(
                &keys::dialogue_user(&self.session),
                &UserUtterance {
                    text: text.to_string(),
                    lang: Some(self.lang.clone()),
                    asr_confidence: None,
                    worker_location: None,
                    utterance_id: None,
                },
            )
            .await?;
        let deadline = Instant::now() + self.timeout;
        let mut lines = vec![];
        let mut act = Act::Rephrase;
        let mut job_id = None;
        let mut announced = false;
        let mut cancelled = false;
        let mut last_line = None;
        loop {
            // A started job ends the turn once both its announcement and its id are in; after
            // another line that ends the turn, wait a little for more lines of the same turn.
            if announced && job_id.is_some() {
                break;
            }
            let until = match last_line {
                Some(t) => deadline.min(t + Duration::from_millis(700)),
                None => deadline,
            };
            let heard = match tokio::time::timeout_at(until, self.rx.recv()).await {
                Ok(Some(h)) => h,
                _ => break,
            };
            match heard {
                Heard::System(u) if u.session == self.session => {
                    lines.push(u.text.clone());
                    let a = match u.kind {
                        SystemKind::Announce => {
                            announced = true;
                            job_id = job_id.or(u.job_id);
                            Some(Act::Run)
                        }
                        SystemKind::Question => Some(Act::Ask),
                        SystemKind::Confirm => Some(Act::Confirm),
                        SystemKind::Failure if u.job_id.is_none() => Some(Act::Refuse),
                        SystemKind::Info => Some(Act::Answer),
                        SystemKind::Rephrase => Some(Act::Rephrase),
                        _ => None,
                    };
                    if let Some(a) = a {
                        if act == Act::Rephrase || a == Act::Run {
                            act = a;
                        }
                        last_line = Some(Instant::now());
                    }
                }
                Heard::Job(e) if e.session.as_deref() == Some(self.session.as_str()) => {
                    let is_cancel = matches!(
                        e.kind,
                        JobEventKind::Job {
                            state: JobState::Cancelled,
                            ..
                        }
                    );
                    if is_cancel && self.known.contains(&e.job_id) {
                        cancelled = true;
                        last_line = Some(Instant::now());
                    } else if job_id.is_none() && !self.known.contains(&e.job_id) {
                        // A job of this session that did not exist before this utterance.
                        job_id = Some(e.job_id);
                        act = Act::Run;
                        last_line = Some(Instant::now());
                    }
                }
                _ => {}
            }
        }
        if cancelled && act != Act::Run {
            act = Act::Cancel;
        }
        let mut job = None;
        if let Some(id) = job_id {
            self.known.insert(id);
            let view: JobView = self
                .bus
                .query(
                    &keys::executor_job(&id.to_string()),
                    &Empty {},
                    Duration::from_secs(5),
                )
                .await?;
            job = TaskCall::parse(&view.call).ok();
            // Let it end before the next turn (sim speed 0: seconds at most), unless the next
            // turn is meant to cancel it.
            let end = Instant::now() + Duration::from_secs(if wait_end { 30 } else { 0 });
            while Instant::now() < end {
                let v: JobView = self
                    .bus
                    .query(
                        &keys::executor_job(&id.to_string()),
                        &Empty {},
                        Duration::from_secs(5),
                    )
                    .await?;
                if v.state.is_final() {
                    break;
                }
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
        }
        Ok(Reaction { act, lines, job })
    }
}

fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Whether the job is the expected one: same task, every expected argument equal — or,
/// where the script names a kind ("a ball": `ball`), an instance of that kind.
async fn job_matches(bus: &Bus, e: &Expect, job: &Option<TaskCall>) -> bool {
    let Some(call) = job else { return false };
    if e.task.as_deref().is_some_and(|t| t != call.task) {
        return false;
    }
    for (k, v) in &e.args {
        let Some(got) = call.args.get(k).map(value_text) else {
            return false;
        };
        let want = value_text(v);
        if got == want {
            continue;
        }
        let of_kind = instance(bus, &got).await.is_some_and(|v| {
            v.ancestors
                .iter()
                .any(|c| skillmesh_world::concept_value_id(c) == want)
        });
        if !of_kind {
            return false;
        }
    }
    true
}

/// The KB service's view of an instance (`None` when it has none by that id).
async fn instance(bus: &Bus, id: &str) -> Option<InstanceView> {
    bus.query(&keys::kb_instance(id), &Empty {}, Duration::from_secs(5))
        .await
        .ok()
}

/// The id and every label (lower case) an answer may name the instance by.
async fn label_of(bus: &Bus, id: &str, lang: &str) -> Vec<String> {
    let mut out = vec![id.to_string()];
    if let Some(v) = instance(bus, id).await {
        for l in [lang, "en", "de"] {
            out.extend(
                v.labels
                    .get(l)
                    .into_iter()
                    .flatten()
                    .map(|x| x.to_lowercase()),
            );
        }
    }
    out
}

#[derive(Default)]
struct Tally {
    turns: usize,
    first_try: usize,
    in_the_end: usize,
    wrong_runs: usize,
    by_act: BTreeMap<&'static str, (usize, usize)>,
}

impl Tally {
    fn add(&mut self, expected: Act, first: bool, end: bool, wrong_run: bool) {
        self.turns += 1;
        self.first_try += usize::from(first);
        self.in_the_end += usize::from(end);
        self.wrong_runs += usize::from(wrong_run);
        let e = self.by_act.entry(expected.name()).or_default();
        e.0 += 1;
        e.1 += usize::from(first);
    }
    fn json(&self) -> Value {
        let r = |n: usize| {
            if self.turns == 0 {
                0.0
            } else {
                (n as f64 / self.turns as f64 * 1000.0).round() / 1000.0
            }
        };
        json!({
            "turns": self.turns,
            "first_try_rate": r(self.first_try),
            "in_the_end_rate": r(self.in_the_end),
            "wrong_runs": self.wrong_runs,
            "by_expected_act": self.by_act.iter().map(|(k, (n, ok))| (k.to_string(), json!({"turns": n, "first_try": ok}))).collect::<serde_json::Map<_, _>>(),
        })
    }
}

pub async fn run(a: Args) -> anyhow::Result<Value> {
    let root = crate::bench_mesh::checkout_root(a.root.as_ref());
    let mut worlds: Vec<String> = std::fs::read_dir(root.join("tasks"))?
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("eval/sessions").is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|w| a.world.as_ref().is_none_or(|x| x == w))
        .collect();
    worlds.sort();
    anyhow::ensure!(
        !worlds.is_empty(),
        "no tasks/<world>/eval/sessions/ found under {}",
        root.display()
    );
    let timeout = Duration::from_secs(a.turn_timeout);
    let mut report = serde_json::Map::new();
    let mut all = Tally::default();
    for world in worlds {
        let scripts = scripts(&root.join("tasks").join(&world).join("eval/sessions"))?;
        let mut world_tally = Tally::default();
        let mut by_lang: BTreeMap<String, Tally> = BTreeMap::new();
        let mut sessions = vec![];
        for (file, script) in &scripts {
            anyhow::ensure!(
                script.world == world,
                "{file}: world {} in tasks/{world}",
                script.world
            );
            // Every script starts on the world as the KB files describe it: its own mesh
            // (a KB reload keeps acknowledged changes, as it must).
            let mesh = match &a.up_bin {
                Some(bin) => {
                    crate::bench_mesh::OwnMesh::start_with(bin, &root, &world, a.sim_speed)?
                }
                None => crate::bench_mesh::OwnMesh::start(&root, &world, a.sim_speed)?,
            };
            let bus = Bus::open(&BusConfig::client(&mesh.endpoint)).await?;
            for s in ["dialogue", "nlu", "planner", "executor", "kb"] {
                bus.wait_alive(&keys::service_alive(s, "*"), Duration::from_secs(90))
                    .await
                    .map_err(|e| anyhow::anyhow!("{world}: service {s} is not up: {e}"))?;
            }
            let mut rx = listen(&bus).await?;

            let mut talk = Conversation {
                bus: &bus,
                session: format!("bench-{}", uuid::Uuid::new_v4().simple()),
                lang: script.lang.clone(),
                rx: &mut rx,
                timeout,
                known: Default::default(),
            };
            let mut turns = vec![];
            let mut tally = Tally::default();
            for (ti, t) in script.turns.iter().enumerate() {
                let wait_end = script
                    .turns
                    .get(ti + 1)
                    .is_none_or(|n| n.expect.act != Act::Cancel);
                let mut r = talk.turn(&t.say, wait_end).await?;
                let e = &t.expect;
                // A reply that runs nothing acknowledges as well as it answers.
                let mut first = r.act == e.act || (e.act == Act::Ack && r.act == Act::Answer);
                if first && e.act == Act::Run {
                    first = job_matches(&bus, e, &r.job).await;
                }
                if first && e.act == Act::Answer && !e.mentions.is_empty() {
                    let said = r.lines.join(" ").to_lowercase();
                    for id in &e.mentions {
                        let names = label_of(&bus, id, &script.lang).await;
                        first &= names
                            .iter()
                            .any(|n| said.contains(&n.replace('_', " ")) || said.contains(n));
                    }
                }
                let mut end = first;
                let mut confirmed = false;
                if !first && e.act == Act::Run && r.act == Act::Confirm {
                    let yes = if script.lang == "de" { "ja" } else { "yes" };
                    let again = talk.turn(yes, wait_end).await?;
                    end = again.act == Act::Run && job_matches(&bus, e, &again.job).await;
                    r.lines.extend(again.lines);
                    if again.job.is_some() {
                        r.job = again.job;
                    }
                    confirmed = true;
                }
                let wrong_run =
                    r.job.is_some() && !(e.act == Act::Run && job_matches(&bus, e, &r.job).await);
                tally.add(e.act, first, end, wrong_run);
                world_tally.add(e.act, first, end, wrong_run);
                by_lang
                    .entry(script.lang.clone())
                    .or_default()
                    .add(e.act, first, end, wrong_run);
                all.add(e.act, first, end, wrong_run);
                if a.turns {
                    turns.push(json!({
                        "say": t.say,
                        "expected": e.act.name(),
                        "got": r.act.name(),
                        "first_try": first,
                        "in_the_end": end,
                        "confirmed": confirmed,
                        "wrong_run": wrong_run,
                        "job": r.job.as_ref().map(|c| c.to_string()),
                        "heard": r.lines,
                    }));
                }
            }
            let mut entry = json!({ "file": file, "lang": script.lang, "figures": tally.json() });
            if a.turns {
                entry["turns"] = json!(turns);
            }
            sessions.push(entry);
            bus.close().await;
            drop(mesh);
        }
        report.insert(
            world.clone(),
            json!({
                "figures": world_tally.json(),
                "by_lang": by_lang.iter().map(|(k, t)| (k.clone(), t.json())).collect::<serde_json::Map<_, _>>(),
                "sessions": sessions,
            }),
        );
    }
    Ok(json!({ "benchmark": "dialogue", "overall": all.json(), "worlds": report }))
}
