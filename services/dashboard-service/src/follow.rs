//! Following the bus: one task per source, each feeding the [`Model`](crate::state::Model).
//! Nothing here writes to the bus; the only queries are reads (robot states, the
//! executor's job views, the KB snapshot through a mirror).

use crate::state::now_ms;
use crate::Shared;
use serde::Serialize;
use serde_json::Value;
use skillmesh_bus::zenoh::sample::SampleKind;
use skillmesh_kb_mirror::KbMirror;
use skillmesh_proto::dialogue::{SystemUtterance, UserUtterance};
use skillmesh_proto::executor::{JobEvent, JobException, JobList, JobView};
use skillmesh_proto::kb::KbEvent;
use skillmesh_proto::robot::{CommandEvent, RobotState};
use skillmesh_proto::{keys, Empty};
use std::collections::{HashSet, VecDeque};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::{broadcast, mpsc};
use tokio::task::JoinHandle;
use uuid::Uuid;

/// Payloads larger than this are shown by size only in the traffic view.
const FEED_PAYLOAD_MAX: usize = 16 * 1024;

/// One sample of bus traffic, decoded like `skillmesh watch --json`.
#[derive(Clone, Debug, Serialize)]
pub struct FeedEntry {
    pub seq: u64,
    pub at_ms: u64,
    /// `put`, `delete`, `alive`, `gone`.
    pub kind: &'static str,
    pub key: String,
    pub bytes: usize,
    pub payload: Value,
}

/// The recent bus traffic and its live stream.
pub struct Feed {
    recent: Mutex<(u64, VecDeque<FeedEntry>)>,
    cap: usize,
    pub live: broadcast::Sender<FeedEntry>,
}

impl Feed {
    pub fn new(cap: usize) -> Self {
        let (live, _) = broadcast::channel(1024);
        Feed {
            recent: Mutex::new((0, VecDeque::new())),
            cap,
            live,
        }
    }

    pub fn push(&self, kind: &'static str, key: String, bytes: &[u8]) {
        let payload = if bytes.len() > FEED_PAYLOAD_MAX {
            Value::String(format!("({} bytes)", bytes.len()))
        } else if bytes.is_empty() {
            Value::Null
        } else {
            serde_json::from_slice(bytes)
                .unwrap_or_else(|_| Value::String(String::from_utf8_lossy(bytes).into_owned()))
        };
        let entry = {
            let mut g = self.recent.lock().unwrap_or_else(|p| p.into_inner());
            g.0 += 1;
            let e = FeedEntry {
                seq: g.0,
                at_ms: now_ms(),
                kind,
                key,
                bytes: bytes.len(),
                payload,
            };
            g.1.push_back(e.clone());
            while g.1.len() > self.cap {
                g.1.pop_front();
            }
            e
        };
        let _ = self.live.send(entry);
    }

    /// The newest entries (oldest first) whose key contains `filter`.
    pub fn recent(&self, filter: &str, limit: usize) -> Vec<FeedEntry> {
        let g = self.recent.lock().unwrap_or_else(|p| p.into_inner());
        let mut v: Vec<FeedEntry> =
            g.1.iter()
                .rev()
                .filter(|e| e.key.contains(filter))
                .take(limit)
                .cloned()
                .collect();
        v.reverse();
        v
    }
}

/// Starts every follower; returns once the subscriptions are declared, so nothing
/// published after `start` returns is missed.
pub async fn start(s: Arc<Shared>) -> anyhow::Result<Vec<JoinHandle<()>>> {
    let bus = s.bus.clone();
    let mut tasks = Vec::new();

    // Robots: liveliness first (with history), then states and command progress.
    let alive = bus.watch_alive(keys::ROBOT_ALIVE_ANY).await?;
    let states = bus.subscribe::<RobotState>(keys::ROBOT_STATE_ANY).await?;
    let outcomes = bus
        .subscribe::<CommandEvent>(keys::ROBOT_OUTCOME_ANY)
        .await?;
    let (ask_state, mut state_asks) = mpsc::unbounded_channel::<String>();
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Ok(sample) = alive.recv_async().await {
                let key = sample.key_expr().to_string();
                let Some(id) = keys::robot_id_of(&key) else {
                    continue;
                };
                let up = sample.kind() == SampleKind::Put;
                s.model.robot_alive(id, up);
                if up {
                    let _ = ask_state.send(id.to_string());
                }
            }
        }));
    }
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Some(id) = state_asks.recv().await {
                let s = s.clone();
                tokio::spawn(async move {
                    match s
                        .bus
                        .query::<_, RobotState>(
                            &keys::robot_state(&id),
                            &Empty {},
                            Duration::from_secs(3),
                        )
                        .await
                    {
                        Ok(st) => s.model.robot_state(&st),
                        Err(e) => tracing::debug!(robot = %id, "no state yet: {e}"),
                    }
                });
            }
        }));
    }
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Some(i) = states.recv().await {
                if let Ok(st) = i.msg {
                    s.model.robot_state(&st);
                }
            }
        }));
    }
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Some(i) = outcomes.recv().await {
                if let Ok(ev) = i.msg {
                    s.model.command_event(&ev);
                }
            }
        }));
    }

    // Jobs: events, exceptions, and the executor's views (at its start and after a gap).
    let events = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let exceptions = bus
        .subscribe::<JobException>(keys::EXECUTOR_EXCEPTIONS)
        .await?;
    let executors = bus
        .watch_alive(&keys::service_alive("executor", "*"))
        .await?;
    let (refresh, mut refreshes) = mpsc::unbounded_channel::<Uuid>();
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Some(i) = events.recv().await {
                if let Ok(ev) = i.msg {
                    if let crate::state::Followup::Refresh(id) = s.model.job_event(&ev) {
                        let _ = refresh.send(id);
                    }
                }
            }
        }));
    }
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            let pending: Arc<Mutex<HashSet<Uuid>>> = Arc::default();
            while let Some(id) = refreshes.recv().await {
                if !pending.lock().unwrap().insert(id) {
                    continue; // already being read
                }
                let s = s.clone();
                let pending = pending.clone();
                let seq = s.model.job_seq(id);
                tokio::spawn(async move {
                    let r = s
                        .bus
                        .query::<_, JobView>(
                            &keys::executor_job(&id.to_string()),
                            &Empty {},
                            Duration::from_secs(5),
                        )
                        .await;
                    pending.lock().unwrap().remove(&id);
                    match r {
                        Ok(v) => s.model.job_view_since(&v, seq),
                        Err(e) => {
                            tracing::warn!(job = %id, "cannot read the job from the executor: {e}")
                        }
                    }
                });
            }
        }));
    }
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Some(i) = exceptions.recv().await {
                if let Ok(ex) = i.msg {
                    s.model.job_exception(&ex);
                }
            }
        }));
    }
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Ok(sample) = executors.recv_async().await {
                if sample.kind() != SampleKind::Put {
                    continue;
                }
                match s
                    .bus
                    .query::<_, JobList>(keys::EXECUTOR_JOBS, &Empty {}, Duration::from_secs(10))
                    .await
                {
                    Ok(list) => {
                        for v in &list.jobs {
                            s.model.job_view(v);
                        }
                        tracing::info!(jobs = list.jobs.len(), "jobs read from the executor");
                    }
                    Err(e) => tracing::warn!("cannot list the executor's jobs: {e}"),
                }
            }
        }));
    }

    // Conversations.
    let users = bus
        .subscribe::<UserUtterance>(&keys::dialogue_user("*"))
        .await?;
    let systems = bus
        .subscribe::<SystemUtterance>(&keys::dialogue_system("*"))
        .await?;
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Some(i) = users.recv().await {
                if let (Ok(u), Some(session)) = (i.msg, session_of(&i.key)) {
                    s.model.user_line(session, &u);
                }
            }
        }));
    }
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            while let Some(i) = systems.recv().await {
                if let Ok(u) = i.msg {
                    let session = session_of(&i.key).unwrap_or(&u.session).to_string();
                    s.model.system_line(&session, &u);
                }
            }
        }));
    }

    // The KB: a mirror (robots listed even while offline, browsing) and its change log.
    let kb_events = bus.subscribe::<KbEvent>(keys::KB_EVENTS).await?;
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            let mirror = loop {
                match KbMirror::connect(&s.bus, Duration::from_secs(10)).await {
                    Ok(m) => break m,
                    Err(e) => {
                        tracing::warn!("KB not reachable yet, robots listed once it is: {e}");
                        tokio::time::sleep(Duration::from_secs(1)).await;
                    }
                }
            };
            list_robots(&s, &mirror);
            *s.kb.write().await = Some(mirror.clone());
            while let Some(i) = kb_events.recv().await {
                if let Ok(ev) = i.msg {
                    s.model.kb_event(&ev);
                    mirror.wait_for(ev.revision, Duration::from_secs(2)).await;
                    list_robots(&s, &mirror);
                }
            }
        }));
    }

    // Raw traffic for the bus view.
    let all = bus
        .session()
        .declare_subscriber(keys::ALL)
        .await
        .map_err(|e| anyhow::anyhow!("subscribing to {}: {e}", keys::ALL))?;
    let all_alive = bus.watch_alive(keys::ALL).await?;
    {
        let s = s.clone();
        tasks.push(tokio::spawn(async move {
            loop {
                tokio::select! {
                    x = all.recv_async() => {
                        let Ok(x) = x else { break };
                        let kind = if x.kind() == SampleKind::Put { "put" } else { "delete" };
                        s.feed.push(kind, x.key_expr().to_string(), &x.payload().to_bytes());
                    }
                    x = all_alive.recv_async() => {
                        let Ok(x) = x else { break };
                        let kind = if x.kind() == SampleKind::Put { "alive" } else { "gone" };
                        s.feed.push(kind, x.key_expr().to_string(), &[]);
                    }
                }
            }
        }));
    }
    Ok(tasks)
}

/// The session in `skillmesh/dialogue/{session}/user|system`.
fn session_of(key: &str) -> Option<&str> {
    key.strip_prefix("skillmesh/dialogue/")?
        .split('/')
        .next()
        .filter(|s| !s.is_empty())
}

fn list_robots(s: &Shared, mirror: &KbMirror) {
    let kb = mirror.current();
    for id in kb.robots() {
        let robot_type = kb
            .instance(&id)
            .and_then(|i| i.concepts.first().cloned())
            .unwrap_or_default();
        let location = kb
            .value(&id, "location")
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        let battery = ["battery", "battery_level", "battery_percent"]
            .iter()
            .find_map(|p| kb.value(&id, p).ok().and_then(|v| v.as_f64()));
        s.model.kb_robot(&id, &robot_type, &location, battery);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sessions_are_read_from_dialogue_keys() {
        assert_eq!(session_of(&keys::dialogue_user("w-1")), Some("w-1"));
        assert_eq!(session_of(&keys::dialogue_system("w-2")), Some("w-2"));
        assert_eq!(session_of("skillmesh/kb/events"), None);
    }

    #[test]
    fn the_feed_keeps_the_newest_and_filters_by_key() {
        let f = Feed::new(3);
        for i in 0..5 {
            f.push("put", format!("skillmesh/robot/r{i}/state"), b"{\"v\":1}");
        }
        f.push("put", "skillmesh/kb/events".into(), &[0xff, 0xfe]);
        let all = f.recent("", 10);
        assert_eq!(all.len(), 3);
        assert_eq!(all[2].key, "skillmesh/kb/events");
        assert!(all[2].payload.is_string());
        assert_eq!(f.recent("robot", 10).len(), 2);
        assert_eq!(f.recent("robot", 1)[0].key, "skillmesh/robot/r4/state");
    }
}
