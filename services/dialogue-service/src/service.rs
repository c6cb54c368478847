//! Bus wiring: an actor per session.

use crate::context::{task_specs, KbContext};
use skillmesh_bus::{announce, Bus};
use skillmesh_dialogue::{Action, Event, Lang, Session, TaskSpec};
use skillmesh_kb_mirror::KbMirror;
use skillmesh_proto::dialogue::{SystemUtterance, UserUtterance};
use skillmesh_proto::executor::{
    ControlAction, JobControl, JobEvent, JobView, SubmitReply, SubmitRequest,
};
use skillmesh_proto::keys;
use skillmesh_proto::nlu::{ParseReply, ParseRequest};
use skillmesh_proto::planner::{PlanReply, PlanRequest};
use skillmesh_taskmodel::TaskLibrary;
use std::collections::{BTreeMap, HashMap, VecDeque};
use std::future::Future;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::mpsc;
use tracing::Instrument;

#[derive(Clone, Debug)]
pub struct DialogueConfig {
    pub tasks_dir: PathBuf,
    /// Where a worker is when the first utterance does not say.
    pub default_worker_location: String,
}

enum Input {
    User(UserUtterance),
    Job(JobEvent),
}

struct Shared {
    bus: Bus,
    kb: KbMirror,
    tasks: Arc<BTreeMap<String, TaskSpec>>,
    cfg: DialogueConfig,
}

impl Shared {
    fn ctx(&self) -> KbContext {
        KbContext {
            kb: self.kb.current(),
            tasks: self.tasks.clone(),
        }
    }

    async fn parse(&self, session: &Session, u: &UserUtterance) -> ParseReply {
        let req = ParseRequest {
            text: u.text.clone(),
            lang: u.lang.clone(),
            intents: session.expectation().intent_filter(),
        };
        match self
            .bus
            .query::<_, ParseReply>(keys::NLU_PARSE, &req, Duration::from_secs(5))
            .await
        {
            Ok(p) => p,
            Err(e) => {
                tracing::warn!("nlu did not answer: {e}");
                // Without the NLU nothing can be understood: the session asks to rephrase.
                ParseReply {
                    text: u.text.clone(),
                    intent: "none".into(),
                    confidence: 0.0,
                    language: u
                        .lang
                        .clone()
                        .unwrap_or_else(|| session.lang().code().into()),
                    entities: vec![],
                    alternatives: vec![],
                    model_version: 0,
                    unknown: vec![],
                }
            }
        }
    }

    /// Carries out actions; the answers they produce are fed back into the session.
    async fn perform(
        &self,
        session: &mut Session,
        actions: Vec<Action>,
        utterance_id: Option<uuid::Uuid>,
        lines: &mpsc::UnboundedSender<SystemUtterance>,
    ) {
        let mut queue: VecDeque<Action> = actions.into();
        // Plans the planner already handed to the executor (plan id → job id): the
        // session's `Submit` of such a plan is answered with its job, without a second submit.
        let mut submitted: HashMap<uuid::Uuid, uuid::Uuid> = HashMap::new();
        while let Some(action) = queue.pop_front() {
            let follow_up = match action {
                Action::Say(say) => {
                    // Published in order by the session's publisher, off the path to the
                    // executor (the announcement does not delay the submit).
                    let _ = lines.send(session.to_utterance(&say, utterance_id));
                    None
                }
                Action::RequestPlan(mut call) => {
                    call.session = Some(session.id().to_string());
                    call.worker_location
                        .get_or_insert_with(|| session.worker_location().to_string());
                    call.lang
                        .get_or_insert_with(|| session.lang().code().to_string());
                    let req = PlanRequest {
                        call,
                        exclude_robots: vec![],
                        exhaustive: false,
                        reserve: true,
                        explain: false,
                    };
                    let t = std::time::Instant::now();
                    let reply = self
                        .bus
                        // Announcing and submitting follow every plan (§5.2: no needless
                        // confirmation), so the planner submits it on its way back.
                        .query::<_, PlanReply>(keys::PLANNER_SUBMIT, &req, Duration::from_secs(30))
                        .await;
                    tracing::debug!(us = t.elapsed().as_micros() as u64, "timing: planner query");
                    let reply = match reply {
                        Ok(r) => r,
                        Err(e) => PlanReply::Refused {
                            refusal: skillmesh_proto::planner::Refusal {
                                stage: skillmesh_proto::planner::Stage::Initialize,
                                cause: "planner_unavailable".into(),
                                message: format!("The planner is not available right now ({e})."),
                                messages: Default::default(),
                                parameter: None,
                                data: Default::default(),
                            },
                        },
                    };
                    if let PlanReply::Planned {
                        plan,
                        job_id: Some(job),
                    } = &reply
                    {
                        submitted.insert(plan.plan_id, *job);
                    }
                    Some(Event::PlanResult(reply))
                }
                Action::Submit(plan) if submitted.contains_key(&plan.plan_id) => {
                    let job_id = submitted.remove(&plan.plan_id).expect("checked");
                    Some(Event::Submitted { job_id })
                }
                Action::Submit(plan) => {
                    let t = std::time::Instant::now();
                    let reply = self
                        .bus
                        .query::<_, SubmitReply>(
                            keys::EXECUTOR_SUBMIT,
                            &SubmitRequest { plan: *plan },
                            Duration::from_secs(10),
                        )
                        .await;
                    tracing::debug!(
                        us = t.elapsed().as_micros() as u64,
                        "timing: executor submit"
                    );
                    match reply {
                        Ok(r) => Some(Event::Submitted { job_id: r.job_id }),
                        Err(e) => Some(Event::SubmitFailed {
                            reason: e.to_string(),
                        }),
                    }
                }
                Action::CancelJob(job_id) => {
                    self.cancel(job_id).await;
                    None
                }
                Action::ReportKb(cs) => {
                    if let Err(e) = self.kb.update(cs).await {
                        tracing::warn!("could not report to the KB: {e}");
                    }
                    None
                }
            };
            if let Some(event) = follow_up {
                let t = std::time::Instant::now();
                let ctx = self.ctx();
                queue.extend(session.handle(event, &ctx));
                tracing::debug!(
                    us = t.elapsed().as_micros() as u64,
                    "timing: session handles an answer"
                );
            }
        }
        // A submitted plan the session did not take (it was no longer what the worker
        // wanted) must not run.
        for (plan, job_id) in submitted {
            tracing::warn!(job = %job_id, plan = %plan, "the session dropped a submitted plan; cancelling its job");
            self.cancel(job_id).await;
        }
    }

    async fn cancel(&self, job_id: uuid::Uuid) {
        let c = JobControl {
            job_id,
            action: ControlAction::Cancel,
        };
        if let Err(e) = self
            .bus
            .query::<_, JobView>(keys::EXECUTOR_CONTROL, &c, Duration::from_secs(5))
            .await
        {
            tracing::warn!(job = %job_id, "cancel failed: {e}");
        }
    }
}

/// One session's actor: events are handled strictly in order.
async fn session_actor(shared: Arc<Shared>, id: String, mut rx: mpsc::UnboundedReceiver<Input>) {
    let mut session: Option<Session> = None;
    let (lines, mut to_publish) = mpsc::unbounded_channel::<SystemUtterance>();
    let bus = shared.bus.clone();
    let key = keys::dialogue_system(&id);
    tokio::spawn(async move {
        while let Some(line) = to_publish.recv().await {
            if let Err(e) = bus.publish(&key, &line).await {
                tracing::warn!("could not publish a system line: {e}");
            }
        }
    });
    while let Some(input) = rx.recv().await {
        match input {
            Input::User(u) => {
                let s = session.get_or_insert_with(|| {
                    let lang = u.lang.as_deref().and_then(Lang::from_code);
                    let at = u
                        .worker_location
                        .clone()
                        .unwrap_or_else(|| shared.cfg.default_worker_location.clone());
                    tracing::info!(session = %id, worker_location = %at, "new session");
                    Session::new(id.clone(), lang, at)
                });
                let t = std::time::Instant::now();
                let parse = shared.parse(s, &u).await;
                tracing::debug!(us = t.elapsed().as_micros() as u64, "timing: nlu parse");
                tracing::info!(intent = %parse.intent, confidence = parse.confidence, "worker said: {}", u.text);
                let t = std::time::Instant::now();
                let ctx = shared.ctx();
                let actions = s.handle(
                    Event::UserSaid {
                        text: u.text.clone(),
                        parse,
                        asr_confidence: u.asr_confidence,
                    },
                    &ctx,
                );
                tracing::debug!(
                    us = t.elapsed().as_micros() as u64,
                    "timing: session handles the utterance"
                );
                shared.perform(s, actions, u.utterance_id, &lines).await;
            }
            Input::Job(ev) => {
                let Some(s) = session.as_mut() else { continue };
                let ctx = shared.ctx();
                let actions = s.handle(Event::Job(ev), &ctx);
                shared.perform(s, actions, None, &lines).await;
            }
        }
    }
}

/// Runs the dialogue manager until `shutdown` resolves.
pub async fn run(
    cfg: DialogueConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    let lib = TaskLibrary::load_dir(&cfg.tasks_dir)
        .map_err(|p| anyhow::anyhow!("tasks {} do not load:\n{p}", cfg.tasks_dir.display()))?;
    let kb = KbMirror::connect(&bus, Duration::from_secs(30)).await?;
    let shared = Arc::new(Shared {
        bus: bus.clone(),
        kb,
        tasks: Arc::new(task_specs(&lib)),
        cfg,
    });
    let sessions: Arc<Mutex<HashMap<String, mpsc::UnboundedSender<Input>>>> = Arc::default();

    let route = {
        let shared = shared.clone();
        let sessions = sessions.clone();
        move |id: &str, input: Input| {
            let mut map = sessions.lock().unwrap();
            if let Input::Job(_) = &input {
                if !map.contains_key(id) {
                    return; // a job of a session this process does not know
                }
            }
            let tx = map.entry(id.to_string()).or_insert_with(|| {
                let (tx, rx) = mpsc::unbounded_channel();
                let span = tracing::info_span!("session", session = %id);
                tokio::spawn(session_actor(shared.clone(), id.to_string(), rx).instrument(span));
                tx
            });
            let _ = tx.send(input);
        }
    };

    let users = bus
        .subscribe::<UserUtterance>(keys::DIALOGUE_USER_ANY)
        .await?;
    let jobs = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let r = route.clone();
    let user_task = tokio::spawn(async move {
        while let Some(incoming) = users.recv().await {
            let Some(session) = incoming.key.split('/').nth(2).map(str::to_string) else {
                continue;
            };
            match incoming.msg {
                Ok(u) if !u.text.trim().is_empty() => r(&session, Input::User(u)),
                Ok(_) => tracing::info!(session = %session, "ignored an empty utterance"),
                Err(e) => {
                    tracing::warn!(session = %session, "ignored a malformed utterance: {}", e.message)
                }
            }
        }
    });
    let r = route.clone();
    let job_task = tokio::spawn(async move {
        while let Some(incoming) = jobs.recv().await {
            let Ok(ev) = incoming.msg else { continue };
            if let Some(session) = ev.session.clone() {
                r(&session, Input::Job(ev));
            }
        }
    });
    let s = sessions.clone();
    let _presence = announce(&bus, "dialogue", move || {
        let mut m = serde_json::Map::new();
        m.insert("sessions".into(), s.lock().unwrap().len().into());
        m
    })
    .await?;
    shutdown.await;
    user_task.abort();
    job_task.abort();
    tracing::info!("dialogue stopping");
    Ok(())
}
