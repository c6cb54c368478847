//! A fake world for the dialogue tests: the scenario's real KB files (`kb/<scenario>/*.yaml`)
//! read as plain YAML (concept parents, labels, instance properties) and the scenario's real
//! task files (`tasks/<scenario>/*.yaml`), plus a runner for scripted conversations.

#![allow(dead_code)]

use serde::Deserialize;
use serde_json::Value;
use skillmesh_dialogue::{
    Action, DialogueContext, Event, Expectation, Lang, Say, Session, TaskSpec,
};
use skillmesh_proto::dialogue::SystemKind;
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState, NodeState};
use skillmesh_proto::kb::{Change, ChangeSet};
use skillmesh_proto::nlu::{ParseReply, ParsedEntity};
use skillmesh_proto::planner::{
    Chosen, CostBreakdown, Plan, PlanReply, PlannedAction, Refusal, Stage,
};
use skillmesh_proto::task::TaskFile;
use skillmesh_proto::TaskCall;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use uuid::Uuid;

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

#[derive(Clone, Debug, Default)]
pub struct Instance {
    pub concepts: Vec<String>,
    pub labels: BTreeMap<String, String>,
    pub properties: BTreeMap<String, Value>,
}

#[derive(Clone, Debug, Default)]
pub struct World {
    pub parents: BTreeMap<String, Vec<String>>,
    pub concept_labels: BTreeMap<String, BTreeMap<String, String>>,
    pub instances: BTreeMap<String, Instance>,
    pub tasks: BTreeMap<String, TaskSpec>,
}

/// Built-in concepts the KB files rely on without defining them.
const BUILTIN: &[(&str, &[&str])] = &[
    // As in the ontology's built-ins: everything that is somewhere (objects, robots) is a
    // `LocationEntity`; places (`Location`) and zones are not.
    ("LocationEntity", &[]),
    ("ObjectEntity", &["LocationEntity"]),
    ("Object", &["ObjectEntity"]),
    ("Location", &[]),
    ("Zone", &[]),
    ("Robot", &["LocationEntity"]),
];

fn first_labels(v: Option<&serde_yaml::Value>) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    if let Some(serde_yaml::Value::Mapping(m)) = v {
        for (k, v) in m {
            let first = match v {
                serde_yaml::Value::Sequence(s) => {
                    s.first().and_then(|x| x.as_str()).map(str::to_string)
                }
                serde_yaml::Value::String(s) => Some(s.clone()),
                _ => None,
            };
            if let (Some(k), Some(f)) = (k.as_str(), first) {
                out.insert(k.to_string(), f);
            }
        }
    }
    out
}

impl World {
    /// Loads `kb/<scenario>/` and `tasks/<scenario>/`.
    pub fn load(scenario: &str) -> World {
        let mut w = World::default();
        for (c, ps) in BUILTIN {
            w.parents
                .insert(c.to_string(), ps.iter().map(|s| s.to_string()).collect());
        }
        let kb = repo().join("kb").join(scenario);
        let mut files: Vec<_> = std::fs::read_dir(&kb)
            .unwrap_or_else(|e| panic!("{}: {e}", kb.display()))
            .flatten()
            .map(|e| e.path())
            .collect();
        files.sort();
        for f in files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "yaml"))
        {
            let src = std::fs::read_to_string(f).unwrap();
            let doc: serde_yaml::Value =
                serde_yaml::from_str(&src).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            let serde_yaml::Value::Mapping(m) = doc else {
                continue;
            };
            for (k, v) in m {
                let Some(name) = k.as_str() else { continue };
                let strings = |key: &str| -> Vec<String> {
                    v.get(key)
                        .and_then(|x| x.as_sequence())
                        .map(|s| {
                            s.iter()
                                .filter_map(|x| x.as_str().map(str::to_string))
                                .collect()
                        })
                        .unwrap_or_default()
                };
                if v.get("concepts").is_some() {
                    let properties = v
                        .get("properties")
                        .map(|p| serde_json::to_value(p).unwrap())
                        .and_then(|p| p.as_object().cloned())
                        .map(|m| m.into_iter().collect())
                        .unwrap_or_default();
                    w.instances.insert(
                        name.to_string(),
                        Instance {
                            concepts: strings("concepts"),
                            labels: first_labels(v.get("labels")),
                            properties,
                        },
                    );
                } else {
                    w.parents.insert(name.to_string(), strings("parents"));
                    w.concept_labels
                        .insert(name.to_string(), first_labels(v.get("labels")));
                }
            }
        }
        // Concepts named as parents but defined nowhere (built-ins such as GraspableEntity).
        let named: Vec<String> = w
            .parents
            .values()
            .flatten()
            .chain(w.instances.values().flat_map(|i| i.concepts.iter()))
            .cloned()
            .collect();
        for c in named {
            w.parents.entry(c).or_default();
        }
        let dir = repo().join("tasks").join(scenario);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .collect();
        files.sort();
        for f in files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "yaml"))
        {
            if f.file_name().is_some_and(|n| n == "skills.yaml") {
                continue;
            }
            let src = std::fs::read_to_string(f).unwrap();
            let task: TaskFile =
                serde_yaml::from_str(&src).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            if let Some(spec) = TaskSpec::from_task_file(&task) {
                w.tasks.insert(spec.id.clone(), spec);
            }
        }
        w
    }

    fn concept_isa(&self, c: &str, target: &str, seen: &mut BTreeSet<String>) -> bool {
        if c == target {
            return true;
        }
        if !seen.insert(c.to_string()) {
            return false;
        }
        self.parents
            .get(c)
            .is_some_and(|ps| ps.iter().any(|p| self.concept_isa(p, target, seen)))
    }

    /// Applies a change set the session reported (the KB service's job in the real mesh).
    pub fn apply(&mut self, cs: &ChangeSet) {
        for c in &cs.changes {
            match c {
                Change::SetProperty {
                    id,
                    property,
                    value,
                } => {
                    self.instances
                        .get_mut(id)
                        .unwrap_or_else(|| panic!("report about unknown `{id}`"))
                        .properties
                        .insert(property.clone(), value.clone());
                }
                Change::AddConcepts { id, concepts } => {
                    let i = self
                        .instances
                        .get_mut(id)
                        .unwrap_or_else(|| panic!("report about unknown `{id}`"));
                    i.concepts.extend(concepts.iter().cloned());
                }
                other => panic!("unexpected change {other:?}"),
            }
        }
    }

    pub fn set(&mut self, id: &str, property: &str, value: Value) {
        self.instances
            .get_mut(id)
            .unwrap_or_else(|| panic!("unknown `{id}`"))
            .properties
            .insert(property.into(), value);
    }
}

impl DialogueContext for World {
    fn task(&self, id: &str) -> Option<TaskSpec> {
        self.tasks.get(id).cloned()
    }
    fn own_properties(&self, id: &str) -> Vec<String> {
        self.instances
            .get(id)
            .map(|i| i.properties.keys().cloned().collect())
            .unwrap_or_default()
    }
    fn callable_tasks(&self) -> Vec<String> {
        self.tasks.keys().cloned().collect()
    }
    fn label(&self, id: &str, lang: Lang) -> Option<String> {
        let labels = self
            .instances
            .get(id)
            .map(|i| &i.labels)
            .or_else(|| self.concept_labels.get(id))?;
        labels.get(lang.code()).cloned()
    }
    fn is_instance(&self, id: &str) -> bool {
        self.instances.contains_key(id)
    }
    fn is_concept(&self, name: &str) -> bool {
        self.parents.contains_key(name)
    }
    fn isa(&self, id: &str, concept: &str) -> bool {
        match self.instances.get(id) {
            Some(i) => i
                .concepts
                .iter()
                .any(|c| self.concept_isa(c, concept, &mut BTreeSet::new())),
            None => {
                self.parents.contains_key(id) && self.concept_isa(id, concept, &mut BTreeSet::new())
            }
        }
    }
    fn concepts_of(&self, id: &str) -> Vec<String> {
        self.instances
            .get(id)
            .map(|i| i.concepts.clone())
            .unwrap_or_default()
    }
    fn instances_of(&self, concept: &str) -> Vec<String> {
        self.instances
            .keys()
            .filter(|i| self.isa(i, concept))
            .cloned()
            .collect()
    }
    fn property(&self, id: &str, name: &str) -> Option<Value> {
        self.instances
            .get(id)?
            .properties
            .get(name)
            .cloned()
            .filter(|v| !v.is_null())
    }
}

// ----- parses ----------------------------------------------------------------------------

pub fn entity(slot: Option<&str>, value: &str, text: &str) -> ParsedEntity {
    ParsedEntity {
        slot: slot.map(str::to_string),
        entity: String::new(),
        value: value.into(),
        text: text.into(),
        start: 0,
        end: text.len(),
        score: 1.0,
        alternatives: vec![],
    }
}

pub fn parse(
    text: &str,
    intent: &str,
    confidence: f64,
    lang: &str,
    entities: Vec<ParsedEntity>,
) -> ParseReply {
    ParseReply {
        text: text.into(),
        intent: intent.into(),
        confidence,
        language: lang.into(),
        entities,
        alternatives: vec![],
        model_version: 1,
        unknown: vec![],
    }
}

pub fn said(text: &str, p: ParseReply) -> Event {
    Event::UserSaid {
        text: text.into(),
        parse: p,
        asr_confidence: None,
    }
}

pub fn plan_for(call: &TaskCall, actions: Vec<PlannedAction>) -> PlanReply {
    let mut robots: Vec<String> = vec![];
    for a in &actions {
        if !robots.contains(&a.robot) {
            robots.push(a.robot.clone());
        }
    }
    PlanReply::Planned {
        job_id: None,
        plan: Box::new(Plan {
            plan_id: Uuid::new_v4(),
            call: call.clone(),
            args: call.args.clone(),
            graph: Default::default(),
            kb_revision: 0,
            itax: "ID".into(),
            chosen: Chosen {
                combination: "1".into(),
                robots,
                assignment: BTreeMap::new(),
                bindings: BTreeMap::new(),
                cost: CostBreakdown {
                    total: 0.0,
                    robots: vec![],
                },
            },
            actions,
            selector_choices: BTreeMap::new(),
            requirements: vec![],
            candidates: vec![],
            rejected: vec![],
            explanation: vec![],
            combinations_considered: 1,
            planning_ms: 1.0,
        }),
    }
}

pub fn action(
    robot: &str,
    skill: &str,
    location: &str,
    inputs: &[(&str, &str)],
    s: f64,
) -> PlannedAction {
    PlannedAction {
        node_id: format!("{skill}@{location}"),
        robot: robot.into(),
        skill: skill.into(),
        location: location.into(),
        inputs: inputs
            .iter()
            .map(|(k, v)| (k.to_string(), Value::String(v.to_string())))
            .collect(),
        estimate_s: s,
    }
}

pub fn job_state(
    job: Uuid,
    seq: u64,
    session: &str,
    state: JobState,
    reason: Option<&str>,
) -> Event {
    Event::Job(JobEvent {
        job_id: job,
        seq,
        session: Some(session.into()),
        kind: JobEventKind::Job {
            state,
            reason: reason.map(str::to_string),
        },
    })
}

pub fn says(actions: &[Action]) -> Vec<&Say> {
    actions
        .iter()
        .filter_map(|a| {
            if let Action::Say(s) = a {
                Some(s)
            } else {
                None
            }
        })
        .collect()
}

pub fn plan_call(actions: &[Action]) -> Option<&TaskCall> {
    actions.iter().find_map(|a| {
        if let Action::RequestPlan(c) = a {
            Some(c)
        } else {
            None
        }
    })
}

// ----- scripted conversations -----------------------------------------------------------

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Script {
    pub world: String,
    #[serde(default)]
    pub lang: Option<String>,
    #[serde(default = "workbench")]
    pub worker_location: String,
    /// Tasks added to the scenario's (e.g. one with a `Housing` parameter).
    #[serde(default)]
    pub extra_tasks: Vec<TaskFile>,
    pub steps: Vec<Step>,
}

fn workbench() -> String {
    "workbench".into()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptEntity {
    #[serde(default)]
    pub slot: Option<String>,
    pub value: String,
    #[serde(default)]
    pub text: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptParse {
    pub intent: String,
    pub confidence: f64,
    #[serde(default)]
    pub lang: Option<String>,
    #[serde(default)]
    pub entities: Vec<ScriptEntity>,
    /// slot → words the NLU reported as naming nothing it knows.
    #[serde(default)]
    pub unknown: BTreeMap<String, String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptAction {
    pub robot: String,
    pub skill: String,
    pub location: String,
    #[serde(default)]
    pub inputs: BTreeMap<String, String>,
    #[serde(default = "ten")]
    pub s: f64,
}

fn ten() -> f64 {
    10.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptRefusal {
    pub cause: String,
    pub message: String,
    #[serde(default)]
    pub messages: BTreeMap<String, String>,
    #[serde(default)]
    pub parameter: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptJob {
    pub id: String,
    #[serde(default)]
    pub state: Option<JobState>,
    #[serde(default)]
    pub reason: Option<String>,
    #[serde(default)]
    pub say: Option<String>,
    /// `[robot, skill]` of a node that starts running.
    #[serde(default)]
    pub running: Option<(String, String)>,
    /// The session the event names (default: the step's session) — to feed another
    /// session's event.
    #[serde(default)]
    pub tagged: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Which session (scripts may run several); `a` by default.
    #[serde(default)]
    pub session: Option<String>,
    #[serde(default)]
    pub user: Option<String>,
    #[serde(default)]
    pub parse: Option<ScriptParse>,
    #[serde(default)]
    pub asr: Option<f64>,
    #[serde(default)]
    pub planned: Option<Vec<ScriptAction>>,
    #[serde(default)]
    pub refused: Option<ScriptRefusal>,
    #[serde(default)]
    pub submitted: Option<String>,
    #[serde(default)]
    pub submit_failed: Option<String>,
    #[serde(default)]
    pub job: Option<ScriptJob>,
    /// Simulated task effects: `[id, property, value]`.
    #[serde(default)]
    pub kb_set: Vec<(String, String, Value)>,
    #[serde(default)]
    pub expect: Vec<Expect>,
    /// `request`, `yes_no` or `parameter:<name>`.
    #[serde(default)]
    pub expectation: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expect {
    #[serde(default)]
    pub say: Option<SystemKind>,
    #[serde(default)]
    pub contains: Vec<String>,
    #[serde(default)]
    pub not_contains: Vec<String>,
    /// The parameter asked for; `~` (null) = none.
    #[serde(default)]
    pub awaiting: Option<String>,
    /// Literal text equal to this parameter's `ask` in the session language.
    #[serde(default)]
    pub asks: Option<(String, String)>,
    #[serde(default)]
    pub plan: Option<String>,
    #[serde(default)]
    pub submit: Option<bool>,
    #[serde(default)]
    pub cancel: Option<String>,
    /// Changes the KB report must contain: `[id, property-or-+Concept, value]`.
    #[serde(default)]
    pub report: Option<Vec<(String, String, Value)>>,
}

pub struct Runner {
    pub world: World,
    pub sessions: BTreeMap<String, Session>,
    pub jobs: BTreeMap<String, Uuid>,
    pub last_call: BTreeMap<String, TaskCall>,
    lang: Option<Lang>,
    worker_location: String,
}

impl Runner {
    pub fn new(world: World, lang: Option<Lang>, worker_location: &str) -> Runner {
        Runner {
            world,
            sessions: BTreeMap::new(),
            jobs: BTreeMap::new(),
            last_call: BTreeMap::new(),
            lang,
            worker_location: worker_location.into(),
        }
    }

    fn session(&mut self, name: &str) -> &mut Session {
        let (lang, loc) = (self.lang, self.worker_location.clone());
        self.sessions
            .entry(name.to_string())
            .or_insert_with(|| Session::new(name, lang, loc))
    }

    fn job(&mut self, name: &str) -> Uuid {
        *self
            .jobs
            .entry(name.to_string())
            .or_insert_with(Uuid::new_v4)
    }

    /// Runs one event and applies KB reports to the world, as the service would.
    pub fn feed(&mut self, session: &str, event: Event) -> Vec<Action> {
        let world = self.world.clone();
        let actions = self.session(session).handle(event, &world);
        for a in &actions {
            match a {
                Action::ReportKb(cs) => self.world.apply(cs),
                Action::RequestPlan(c) => {
                    self.last_call.insert(session.to_string(), c.clone());
                }
                _ => {}
            }
        }
        actions
    }

    pub fn run(&mut self, name: &str, script: &Script) {
        let mut seq: BTreeMap<Uuid, u64> = BTreeMap::new();
        for (i, step) in script.steps.iter().enumerate() {
            let sname = step.session.clone().unwrap_or_else(|| "a".into());
            let at = format!(
                "{name} step #{} ({})",
                i + 1,
                step.user.as_deref().unwrap_or("event")
            );
            for (id, p, v) in &step.kb_set {
                self.world.set(id, p, v.clone());
            }
            let event = if let Some(text) = &step.user {
                let p = step
                    .parse
                    .as_ref()
                    .unwrap_or_else(|| panic!("{at}: user step without parse"));
                let lang = p
                    .lang
                    .clone()
                    .or(script.lang.clone())
                    .unwrap_or_else(|| "en".into());
                let entities = p
                    .entities
                    .iter()
                    .map(|e| {
                        entity(
                            e.slot.as_deref(),
                            &e.value,
                            e.text.as_deref().unwrap_or(&e.value),
                        )
                    })
                    .collect();
                let mut parse = parse(text, &p.intent, p.confidence, &lang, entities);
                parse.unknown = p
                    .unknown
                    .iter()
                    .map(|(slot, words)| skillmesh_proto::nlu::UnknownMention {
                        slot: slot.clone(),
                        text: words.clone(),
                        start: 0,
                        end: words.chars().count(),
                    })
                    .collect();
                Some(Event::UserSaid {
                    text: text.clone(),
                    parse,
                    asr_confidence: step.asr,
                })
            } else if let Some(actions) = &step.planned {
                let call = self
                    .last_call
                    .get(&sname)
                    .unwrap_or_else(|| panic!("{at}: no plan was requested"))
                    .clone();
                let acts = actions
                    .iter()
                    .map(|a| {
                        let inputs: Vec<(&str, &str)> = a
                            .inputs
                            .iter()
                            .map(|(k, v)| (k.as_str(), v.as_str()))
                            .collect();
                        action(&a.robot, &a.skill, &a.location, &inputs, a.s)
                    })
                    .collect();
                Some(Event::PlanResult(plan_for(&call, acts)))
            } else if let Some(r) = &step.refused {
                Some(Event::PlanResult(PlanReply::Refused {
                    refusal: Refusal {
                        stage: Stage::Initialize,
                        cause: r.cause.clone(),
                        message: r.message.clone(),
                        messages: r.messages.clone(),
                        parameter: r.parameter.clone(),
                        data: Default::default(),
                    },
                }))
            } else if let Some(j) = &step.submitted {
                Some(Event::Submitted {
                    job_id: self.job(j),
                })
            } else if let Some(reason) = &step.submit_failed {
                Some(Event::SubmitFailed {
                    reason: reason.clone(),
                })
            } else if let Some(j) = &step.job {
                let id = self.job(&j.id);
                let n = seq.entry(id).or_insert(0);
                *n += 1;
                let kind = if let Some(text) = &j.say {
                    JobEventKind::Say { text: text.clone() }
                } else if let Some((robot, skill)) = &j.running {
                    JobEventKind::Node {
                        node_id: "n".into(),
                        state: NodeState::Running,
                        robot: Some(robot.clone()),
                        skill: Some(skill.clone()),
                        outcome: None,
                        command_id: None,
                    }
                } else {
                    JobEventKind::Job {
                        state: j
                            .state
                            .unwrap_or_else(|| panic!("{at}: job step without state/say/running")),
                        reason: j.reason.clone(),
                    }
                };
                let tag = j.tagged.clone().unwrap_or_else(|| sname.clone());
                Some(Event::Job(JobEvent {
                    job_id: id,
                    seq: *n,
                    session: Some(tag),
                    kind,
                }))
            } else {
                None
            };
            let actions = match event {
                Some(e) => self.feed(&sname, e),
                None => vec![],
            };
            self.check(&at, &sname, step, &actions);
        }
    }

    fn check(&mut self, at: &str, sname: &str, step: &Step, actions: &[Action]) {
        let shown = || {
            actions
                .iter()
                .map(|a| format!("  {a:?}"))
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_eq!(
            actions.len(),
            step.expect.len(),
            "{at}: expected {} actions, got:\n{}",
            step.expect.len(),
            shown()
        );
        for (k, (a, e)) in actions.iter().zip(&step.expect).enumerate() {
            let at = format!("{at}, action #{}", k + 1);
            if let Some(kind) = e.say {
                let Action::Say(s) = a else {
                    panic!("{at}: expected a {kind:?} line, got {a:?}")
                };
                assert_eq!(s.kind, kind, "{at}: {}", s.text);
                for c in &e.contains {
                    assert!(
                        s.text.contains(c.as_str()),
                        "{at}: {:?} lacks {c:?}",
                        s.text
                    );
                }
                for c in &e.not_contains {
                    assert!(!s.text.contains(c.as_str()), "{at}: {:?} has {c:?}", s.text);
                }
                if let Some(p) = &e.awaiting {
                    assert_eq!(
                        s.awaiting_parameter.as_deref(),
                        Some(p.as_str()),
                        "{at}: {}",
                        s.text
                    );
                    assert!(s.awaiting_input, "{at}");
                }
                if let Some((task, param)) = &e.asks {
                    let lang = self.sessions[sname].lang();
                    let spec = self
                        .world
                        .tasks
                        .get(task)
                        .unwrap_or_else(|| panic!("{at}: no task {task}"));
                    let q = &spec
                        .parameter(param)
                        .unwrap_or_else(|| panic!("{at}: no {task}.{param}"))
                        .ask[lang.code()];
                    assert!(
                        s.text.ends_with(q.as_str()),
                        "{at}: {:?} does not ask {q:?}",
                        s.text
                    );
                }
            } else if let Some(call) = &e.plan {
                let Action::RequestPlan(got) = a else {
                    panic!("{at}: expected plan request {call}, got {a:?}")
                };
                let want =
                    TaskCall::parse(call).unwrap_or_else(|e| panic!("{at}: bad call {call}: {e}"));
                assert_eq!((&got.task, &got.args), (&want.task, &want.args), "{at}");
                assert_eq!(got.session.as_deref(), Some(sname), "{at}");
            } else if e.submit.is_some() {
                assert!(
                    matches!(a, Action::Submit(_)),
                    "{at}: expected submit, got {a:?}"
                );
            } else if let Some(j) = &e.cancel {
                let id = self.jobs[j];
                assert_eq!(a, &Action::CancelJob(id), "{at}");
            } else if let Some(report) = &e.report {
                let Action::ReportKb(cs) = a else {
                    panic!("{at}: expected a KB report, got {a:?}")
                };
                for (id, prop, value) in report {
                    let found = cs.changes.iter().any(|c| match c {
                        Change::SetProperty {
                            id: i,
                            property,
                            value: v,
                        } => i == id && property == prop && v == value,
                        Change::AddConcepts { id: i, concepts } => {
                            i == id
                                && prop
                                    .strip_prefix('+')
                                    .is_some_and(|c| concepts.iter().any(|x| x == c))
                        }
                        _ => false,
                    });
                    assert!(found, "{at}: report lacks {id}.{prop}={value}: {cs:?}");
                }
                // Every change must be listed (no silent extra facts).
                assert_eq!(cs.changes.len(), report.len(), "{at}: {cs:?}");
            } else {
                panic!("{at}: empty expectation");
            }
        }
        if let Some(x) = &step.expectation {
            let got = self.sessions[sname].expectation();
            let ok = match (x.as_str(), &got) {
                ("request", Expectation::Request) | ("yes_no", Expectation::YesNo) => true,
                (p, Expectation::Parameter { name, .. }) => {
                    p.strip_prefix("parameter:") == Some(name.as_str())
                }
                _ => false,
            };
            assert!(ok, "{at}: expectation {got:?}, wanted {x}");
        }
    }
}

pub fn run_script(path: &Path) {
    let src = std::fs::read_to_string(path).unwrap();
    let script: Script =
        serde_yaml::from_str(&src).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lang = script.lang.as_deref().and_then(Lang::from_code);
    let mut world = World::load(&script.world);
    for t in &script.extra_tasks {
        let spec = TaskSpec::from_task_file(t)
            .unwrap_or_else(|| panic!("{}: extra task {} is not callable", path.display(), t.id));
        world.tasks.insert(spec.id.clone(), spec);
    }
    let mut r = Runner::new(world, lang, &script.worker_location);
    r.run(&path.file_name().unwrap().to_string_lossy(), &script);
}

pub fn mk_job_done(job: Uuid, session: &str) -> Event {
    job_state(job, 100, session, JobState::Succeeded, None)
}
