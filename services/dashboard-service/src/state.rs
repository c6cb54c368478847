//! What the dashboard knows, built from the bus only: the fleet, the jobs, the workers'
//! conversations, the KB change log and the recent bus traffic. Every change is also sent
//! to the live subscribers (server-sent events) as a full row, so a page that missed one
//! update is put right by the next.

use serde::Serialize;
use serde_json::{json, Value};
use skillmesh_proto::dialogue::{SystemUtterance, UserUtterance};
use skillmesh_proto::executor::{
    JobEvent, JobEventKind, JobException, JobState, JobView, NodeState,
};
use skillmesh_proto::kb::KbEvent;
use skillmesh_proto::robot::{CommandEvent, CommandState, RobotState};
use std::collections::{BTreeMap, VecDeque};
use std::sync::Mutex;
use std::time::{SystemTime, UNIX_EPOCH};
use tokio::sync::broadcast;
use uuid::Uuid;

/// Transcript lines kept per session, and sessions kept.
const LINES_PER_SESSION: usize = 200;
const SESSIONS: usize = 100;
/// Finished jobs kept (running ones are always kept).
const FINISHED_JOBS: usize = 200;
/// Log lines kept per job.
const JOB_LOG: usize = 100;
/// KB change-log entries kept.
const KB_LOG: usize = 200;

pub fn now_ms() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_millis() as u64)
        .unwrap_or(0)
}

/// One robot row of the fleet table.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct RobotRow {
    pub id: String,
    pub robot_type: String,
    pub location: String,
    /// `idle`, `busy` or `offline`.
    pub state: &'static str,
    pub alive: bool,
    pub busy: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command: Option<Uuid>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub job: Option<Uuid>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub node: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub progress: Option<f64>,
    /// Where the KB or the adapter reports one (the simulated adapters do not).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery: Option<f64>,
    pub commands_executed: u64,
    pub updated_ms: u64,
}

impl RobotRow {
    fn new(id: &str) -> Self {
        RobotRow {
            id: id.to_string(),
            robot_type: String::new(),
            location: String::new(),
            state: "offline",
            alive: false,
            busy: false,
            command: None,
            job: None,
            node: None,
            progress: None,
            battery: None,
            commands_executed: 0,
            updated_ms: now_ms(),
        }
    }

    fn settle(&mut self) {
        self.state = if !self.alive {
            "offline"
        } else if self.busy || self.command.is_some() {
            "busy"
        } else {
            "idle"
        };
        self.updated_ms = now_ms();
    }
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct NodeRow {
    pub node_id: String,
    pub state: NodeState,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skill: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outcome: Option<String>,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LogLine {
    pub at_ms: u64,
    /// `say`, `log`, `state`, `exception`.
    pub kind: &'static str,
    pub text: String,
}

/// One job as the dashboard shows it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct JobRow {
    pub job_id: Uuid,
    pub call: String,
    pub state: JobState,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub session: Option<String>,
    pub robots: Vec<String>,
    /// In the executor's order (the order nodes first appeared).
    pub nodes: Vec<NodeRow>,
    pub replans: u32,
    pub created_ms: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub finished_ms: Option<u64>,
    pub log: Vec<LogLine>,
    /// Sequence number of the last event applied (gaps make the follower re-read the job).
    pub seq: u64,
    pub updated_ms: u64,
}

impl JobRow {
    fn from_view(v: &JobView) -> Self {
        let mut row = JobRow {
            job_id: v.job_id,
            call: String::new(),
            state: v.state,
            reason: None,
            session: None,
            robots: vec![],
            nodes: vec![],
            replans: 0,
            created_ms: v.created_ms,
            finished_ms: None,
            log: vec![],
            seq: 0,
            updated_ms: now_ms(),
        };
        row.merge_view(v);
        row
    }

    /// Takes the executor's view of the job (authoritative for everything it lists).
    fn merge_view(&mut self, v: &JobView) {
        self.merge(v, true);
    }

    /// Takes a view; where `states` is false (events newer than the view were applied
    /// meanwhile) the job's and nodes' states stay as those events left them.
    fn merge(&mut self, v: &JobView, states: bool) {
        self.call = v.call.clone();
        if states {
            self.state = v.state;
            self.reason = v.reason.clone();
            self.replans = v.replans;
            self.finished_ms = v.finished_ms;
        }
        self.session = v.session.clone();
        self.robots = v.robots.clone();
        self.created_ms = v.created_ms;
        for n in &v.nodes {
            let known = self.nodes.iter().any(|x| x.node_id == n.node_id);
            let row = self.node_mut(&n.node_id);
            if states || !known {
                row.state = n.state;
            }
            if n.robot.is_some() {
                row.robot = n.robot.clone();
            }
            if n.skill.is_some() {
                row.skill = n.skill.clone();
            }
        }
        self.updated_ms = now_ms();
    }

    fn node_mut(&mut self, id: &str) -> &mut NodeRow {
        let i = match self.nodes.iter().position(|n| n.node_id == id) {
            Some(i) => i,
            None => {
                self.nodes.push(NodeRow {
                    node_id: id.to_string(),
                    state: NodeState::Waiting,
                    robot: None,
                    skill: None,
                    outcome: None,
                });
                self.nodes.len() - 1
            }
        };
        &mut self.nodes[i]
    }

    fn push_log(&mut self, kind: &'static str, text: String) {
        self.log.push(LogLine {
            at_ms: now_ms(),
            kind,
            text,
        });
        if self.log.len() > JOB_LOG {
            let cut = self.log.len() - JOB_LOG;
            self.log.drain(..cut);
        }
    }
}

/// One line of a worker's conversation.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Line {
    pub session: String,
    /// `worker` or `system`.
    pub who: &'static str,
    pub text: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lang: Option<String>,
    /// What the system line is for (`question`, `confirm`, `accepted`...).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<Value>,
    /// The parameter the system asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub asked: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub confidence: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub job_id: Option<Uuid>,
    pub at_ms: u64,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct KbLogEntry {
    pub revision: u64,
    pub changes: Value,
    pub at_ms: u64,
}

/// One live update for the page: an event name and its row.
#[derive(Clone, Debug)]
pub struct Update {
    pub event: &'static str,
    pub data: Value,
}

#[derive(Default)]
struct Inner {
    robots: BTreeMap<String, RobotRow>,
    jobs: BTreeMap<Uuid, JobRow>,
    sessions: BTreeMap<String, VecDeque<Line>>,
    kb_log: VecDeque<KbLogEntry>,
}

/// The dashboard's model of the mesh. Shared by the bus followers and the HTTP handlers.
pub struct Model {
    inner: Mutex<Inner>,
    updates: broadcast::Sender<Update>,
}

impl Default for Model {
    fn default() -> Self {
        Self::new()
    }
}

/// What a job event asks of the follower besides the update.
#[derive(Debug, PartialEq, Eq)]
pub enum Followup {
    None,
    /// The job is unknown or an event was missed: read its view from the executor.
    Refresh(Uuid),
}

impl Model {
    pub fn new() -> Self {
        let (updates, _) = broadcast::channel(4096);
        Model {
            inner: Mutex::new(Inner::default()),
            updates,
        }
    }

    pub fn subscribe(&self) -> broadcast::Receiver<Update> {
        self.updates.subscribe()
    }

    fn send(&self, event: &'static str, data: impl Serialize) {
        let data = serde_json::to_value(data).unwrap_or(Value::Null);
        // No receiver (no page open) is fine.
        let _ = self.updates.send(Update { event, data });
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    // --- fleet --------------------------------------------------------------------------

    /// A robot the KB knows (listed even while its adapter is not running).
    pub fn kb_robot(&self, id: &str, robot_type: &str, location: &str, battery: Option<f64>) {
        let row = {
            let mut g = self.lock();
            let known = g.robots.get(id).cloned();
            let r = g
                .robots
                .entry(id.to_string())
                .or_insert_with(|| RobotRow::new(id));
            let before = known.map(|mut k| {
                k.updated_ms = 0;
                k
            });
            if r.robot_type.is_empty() {
                r.robot_type = robot_type.to_string();
            }
            if r.location.is_empty() || !r.alive {
                r.location = location.to_string();
            }
            if battery.is_some() {
                r.battery = battery;
            }
            let mut after = r.clone();
            after.updated_ms = 0;
            if before.as_ref() == Some(&after) {
                // Every KB change lists the robots again: only changes are news.
                return;
            }
            r.settle();
            r.clone()
        };
        self.send("robot", row);
    }

    pub fn robot_alive(&self, id: &str, alive: bool) {
        let row = {
            let mut g = self.lock();
            let r = g
                .robots
                .entry(id.to_string())
                .or_insert_with(|| RobotRow::new(id));
            r.alive = alive;
            if !alive {
                r.busy = false;
                r.command = None;
                r.progress = None;
            }
            r.settle();
            r.clone()
        };
        self.send("robot", row);
    }

    pub fn robot_state(&self, s: &RobotState) {
        let row = {
            let mut g = self.lock();
            let r = g
                .robots
                .entry(s.robot.clone())
                .or_insert_with(|| RobotRow::new(&s.robot));
            r.robot_type = s.robot_type.clone();
            r.location = s.location.clone();
            r.busy = s.busy;
            r.commands_executed = s.commands_executed;
            if s.current_command.is_some() {
                if r.command != s.current_command {
                    r.job = None;
                    r.node = None;
                    r.progress = None;
                }
                r.command = s.current_command;
            } else if !s.busy {
                r.command = None;
                r.progress = None;
            }
            // A state answer means the adapter is there (its token may come a moment later).
            r.alive = true;
            r.settle();
            r.clone()
        };
        self.send("robot", row);
    }

    pub fn command_event(&self, ev: &CommandEvent) {
        let row = {
            let mut g = self.lock();
            let r = g
                .robots
                .entry(ev.robot.clone())
                .or_insert_with(|| RobotRow::new(&ev.robot));
            match &ev.state {
                CommandState::Running { progress } => {
                    r.command = Some(ev.command_id);
                    r.job = Some(ev.job_id);
                    r.node = Some(ev.node_id.clone());
                    r.progress = Some(*progress);
                    r.busy = true;
                }
                CommandState::Done { .. } | CommandState::Rejected { .. } => {
                    if r.command == Some(ev.command_id) || r.command.is_none() {
                        r.command = None;
                        r.progress = None;
                        r.busy = false;
                    }
                    r.job = Some(ev.job_id);
                    r.node = Some(ev.node_id.clone());
                }
            }
            r.settle();
            r.clone()
        };
        self.send("robot", row);
    }

    pub fn robots(&self) -> Vec<RobotRow> {
        self.lock().robots.values().cloned().collect()
    }

    // --- jobs ---------------------------------------------------------------------------

    /// The executor's view of a job (from `jobs` at start, or re-read after a gap).
    pub fn job_view(&self, v: &JobView) {
        let row = {
            let mut g = self.lock();
            let row = match g.jobs.get_mut(&v.job_id) {
                Some(r) => {
                    // Keep the node outcomes our events carried; the view has none.
                    r.merge_view(v);
                    r.clone()
                }
                None => {
                    let r = JobRow::from_view(v);
                    g.jobs.insert(v.job_id, r.clone());
                    r
                }
            };
            prune_jobs(&mut g.jobs);
            row
        };
        self.send("job", row);
    }

    /// The sequence number of the last event applied to a job (0: none or unknown).
    pub fn job_seq(&self, id: Uuid) -> u64 {
        self.lock().jobs.get(&id).map(|j| j.seq).unwrap_or(0)
    }

    /// A view asked for when the job was at event `seq`: events applied since then are
    /// newer than the view and win over its states.
    pub fn job_view_since(&self, v: &JobView, seq: u64) {
        let row = {
            let mut g = self.lock();
            match g.jobs.get_mut(&v.job_id) {
                Some(r) => {
                    let states = r.seq <= seq;
                    r.merge(v, states);
                    r.updated_ms = now_ms();
                    r.clone()
                }
                None => {
                    let r = JobRow::from_view(v);
                    g.jobs.insert(v.job_id, r.clone());
                    r
                }
            }
        };
        self.send("job", row);
    }

    pub fn job_event(&self, ev: &JobEvent) -> Followup {
        let (row, follow) = {
            let mut g = self.lock();
            let known = g.jobs.contains_key(&ev.job_id);
            let r = g.jobs.entry(ev.job_id).or_insert_with(|| JobRow {
                job_id: ev.job_id,
                call: String::new(),
                state: JobState::Queued,
                reason: None,
                session: ev.session.clone(),
                robots: vec![],
                nodes: vec![],
                replans: 0,
                created_ms: now_ms(),
                finished_ms: None,
                log: vec![],
                seq: 0,
                updated_ms: now_ms(),
            });
            let gap = known && r.seq != 0 && ev.seq > r.seq + 1;
            if ev.seq > r.seq {
                r.seq = ev.seq;
            }
            if r.session.is_none() {
                r.session = ev.session.clone();
            }
            match &ev.kind {
                JobEventKind::Node {
                    node_id,
                    state,
                    robot,
                    skill,
                    outcome,
                    ..
                } => {
                    let n = r.node_mut(node_id);
                    n.state = *state;
                    if robot.is_some() {
                        n.robot = robot.clone();
                    }
                    if skill.is_some() {
                        n.skill = skill.clone();
                    }
                    if outcome.is_some() {
                        n.outcome = outcome.clone();
                    }
                    if let Some(robot) = robot {
                        if !r.robots.contains(robot) {
                            r.robots.push(robot.clone());
                        }
                    }
                    if r.state == JobState::Queued && *state == NodeState::Running {
                        r.state = JobState::Running;
                    }
                }
                JobEventKind::Job { state, reason } => {
                    if *state == JobState::Replanning {
                        r.replans += 1;
                    }
                    r.state = *state;
                    r.reason = reason.clone();
                    if state.is_final() {
                        r.finished_ms = Some(now_ms());
                    }
                    let text = match reason {
                        Some(why) => format!("{}: {why}", state_name(*state)),
                        None => state_name(*state).to_string(),
                    };
                    r.push_log("state", text);
                }
                JobEventKind::Say { text } => r.push_log("say", text.clone()),
                JobEventKind::Log { text } => r.push_log("log", text.clone()),
            }
            r.updated_ms = now_ms();
            let follow = if !known || gap || r.call.is_empty() {
                Followup::Refresh(ev.job_id)
            } else {
                Followup::None
            };
            let row = r.clone();
            prune_jobs(&mut g.jobs);
            (row, follow)
        };
        self.send("job", row);
        follow
    }

    pub fn job_exception(&self, ex: &JobException) {
        let row = {
            let mut g = self.lock();
            let Some(r) = g.jobs.get_mut(&ex.job_id) else {
                return;
            };
            r.push_log("exception", format!("{}: {}", ex.node_id, ex.message));
            r.clone()
        };
        self.send("job", row);
    }

    pub fn jobs(&self) -> Vec<JobRow> {
        let mut v: Vec<JobRow> = self.lock().jobs.values().cloned().collect();
        v.sort_by_key(|j| std::cmp::Reverse(j.created_ms));
        v
    }

    pub fn job(&self, id: Uuid) -> Option<JobRow> {
        self.lock().jobs.get(&id).cloned()
    }

    // --- conversations ------------------------------------------------------------------

    pub fn user_line(&self, session: &str, u: &UserUtterance) {
        self.line(Line {
            session: session.to_string(),
            who: "worker",
            text: u.text.clone(),
            lang: u.lang.clone(),
            kind: None,
            asked: None,
            confidence: u.asr_confidence,
            job_id: None,
            at_ms: now_ms(),
        });
    }

    pub fn system_line(&self, session: &str, s: &SystemUtterance) {
        self.line(Line {
            session: session.to_string(),
            who: "system",
            text: s.text.clone(),
            lang: Some(s.lang.clone()),
            kind: serde_json::to_value(s.kind).ok(),
            asked: s.awaiting_parameter.clone(),
            confidence: None,
            job_id: s.job_id,
            at_ms: now_ms(),
        });
    }

    fn line(&self, line: Line) {
        {
            let mut g = self.lock();
            if !g.sessions.contains_key(&line.session) && g.sessions.len() >= SESSIONS {
                // Drop the session that spoke least recently.
                let oldest = g
                    .sessions
                    .iter()
                    .min_by_key(|(_, l)| l.back().map(|x| x.at_ms).unwrap_or(0))
                    .map(|(k, _)| k.clone());
                if let Some(k) = oldest {
                    g.sessions.remove(&k);
                }
            }
            let lines = g.sessions.entry(line.session.clone()).or_default();
            lines.push_back(line.clone());
            while lines.len() > LINES_PER_SESSION {
                lines.pop_front();
            }
        }
        self.send("line", line);
    }

    /// Every session with its transcript, the most recently active first.
    pub fn sessions(&self) -> Vec<Value> {
        let g = self.lock();
        let mut v: Vec<(&String, &VecDeque<Line>)> = g.sessions.iter().collect();
        v.sort_by_key(|(_, l)| std::cmp::Reverse(l.back().map(|x| x.at_ms).unwrap_or(0)));
        v.into_iter()
            .map(|(k, l)| json!({"session": k, "lines": l}))
            .collect()
    }

    pub fn session(&self, id: &str) -> Option<Vec<Line>> {
        self.lock()
            .sessions
            .get(id)
            .map(|l| l.iter().cloned().collect())
    }

    // --- KB -----------------------------------------------------------------------------

    pub fn kb_event(&self, ev: &KbEvent) {
        let entry = KbLogEntry {
            revision: ev.revision,
            changes: serde_json::to_value(&ev.changes).unwrap_or(Value::Null),
            at_ms: now_ms(),
        };
        {
            let mut g = self.lock();
            g.kb_log.push_front(entry.clone());
            g.kb_log.truncate(KB_LOG);
        }
        self.send("kb", entry);
    }

    pub fn kb_log(&self) -> Vec<KbLogEntry> {
        self.lock().kb_log.iter().cloned().collect()
    }
}

fn prune_jobs(jobs: &mut BTreeMap<Uuid, JobRow>) {
    let finished = jobs.values().filter(|j| j.state.is_final()).count();
    if finished <= FINISHED_JOBS {
        return;
    }
    let mut old: Vec<(u64, Uuid)> = jobs
        .values()
        .filter(|j| j.state.is_final())
        .map(|j| (j.finished_ms.unwrap_or(j.created_ms), j.job_id))
        .collect();
    old.sort();
    for (_, id) in old.into_iter().take(finished - FINISHED_JOBS) {
        jobs.remove(&id);
    }
}

pub fn state_name(s: JobState) -> &'static str {
    match s {
        JobState::Queued => "queued",
        JobState::Running => "running",
        JobState::Paused => "paused",
        JobState::Replanning => "replanning",
        JobState::Succeeded => "succeeded",
        JobState::Failed => "failed",
        JobState::Cancelled => "cancelled",
        JobState::Exception => "exception",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(job: Uuid, seq: u64, id: &str, state: NodeState) -> JobEvent {
        JobEvent {
            job_id: job,
            seq,
            session: None,
            kind: JobEventKind::Node {
                node_id: id.into(),
                state,
                robot: Some("kuka_1".into()),
                skill: Some("grab".into()),
                outcome: None,
                command_id: None,
            },
        }
    }

    #[test]
    fn robots_go_offline_with_their_token_and_busy_with_a_command() {
        let m = Model::new();
        let mut rx = m.subscribe();
        m.kb_robot("kuka_1", "KukaArm", "kuka_cell", None);
        assert_eq!(m.robots()[0].state, "offline");
        m.kb_robot("kuka_1", "KukaArm", "kuka_cell", None); // no news, no update
        m.robot_alive("kuka_1", true);
        assert_eq!(m.robots()[0].state, "idle");
        let cmd = Uuid::new_v4();
        let job = Uuid::new_v4();
        m.command_event(&CommandEvent {
            command_id: cmd,
            robot: "kuka_1".into(),
            job_id: job,
            node_id: "grab".into(),
            state: CommandState::Running { progress: 0.5 },
        });
        let r = &m.robots()[0];
        assert_eq!((r.state, r.job, r.progress), ("busy", Some(job), Some(0.5)));
        m.robot_alive("kuka_1", false);
        let r = &m.robots()[0];
        assert_eq!((r.state, r.command), ("offline", None));
        let mut n = 0;
        while let Ok(u) = rx.try_recv() {
            assert_eq!(u.event, "robot");
            n += 1;
        }
        assert_eq!(n, 4);
    }

    #[test]
    fn job_events_build_the_job_and_ask_for_its_view_when_unknown_or_after_a_gap() {
        let m = Model::new();
        let job = Uuid::new_v4();
        assert_eq!(
            m.job_event(&node(job, 1, "grab", NodeState::Running)),
            Followup::Refresh(job)
        );
        m.job_view(&JobView {
            job_id: job,
            call: "bring_object(object=x)".into(),
            state: JobState::Running,
            reason: None,
            session: None,
            robots: vec!["kuka_1".into()],
            nodes: vec![],
            replans: 0,
            created_ms: 1,
            finished_ms: None,
        });
        assert_eq!(
            m.job_event(&node(job, 2, "grab", NodeState::Finished)),
            Followup::None
        );
        // A view asked for at event 1 arrives after event 2: it does not undo it.
        m.job_view_since(
            &JobView {
                job_id: job,
                call: "bring_object(object=x)".into(),
                state: JobState::Running,
                reason: None,
                session: None,
                robots: vec!["kuka_1".into()],
                nodes: vec![skillmesh_proto::executor::NodeStatus {
                    node_id: "grab".into(),
                    state: NodeState::Running,
                    robot: None,
                    skill: None,
                }],
                replans: 0,
                created_ms: 1,
                finished_ms: None,
            },
            1,
        );
        assert_eq!(m.job(job).unwrap().nodes[0].state, NodeState::Finished);
        assert_eq!(
            m.job_event(&node(job, 5, "place", NodeState::Running)),
            Followup::Refresh(job)
        );
        let ev = JobEvent {
            job_id: job,
            seq: 6,
            session: None,
            kind: JobEventKind::Job {
                state: JobState::Succeeded,
                reason: None,
            },
        };
        m.job_event(&ev);
        let j = m.job(job).unwrap();
        assert_eq!(j.state, JobState::Succeeded);
        assert_eq!(j.nodes[0].state, NodeState::Finished);
        assert_eq!(j.nodes[1].node_id, "place");
        assert!(j.finished_ms.is_some());
        assert_eq!(j.log.last().unwrap().text, "succeeded");
    }

    #[test]
    fn transcripts_are_kept_per_session() {
        let m = Model::new();
        m.user_line(
            "w1",
            &UserUtterance {
                text: "bring me the ball".into(),
                lang: None,
                asr_confidence: None,
                worker_location: None,
                utterance_id: None,
            },
        );
        assert_eq!(m.session("w1").unwrap()[0].who, "worker");
        assert!(m.session("w2").is_none());
        assert_eq!(m.sessions().len(), 1);
    }
}
