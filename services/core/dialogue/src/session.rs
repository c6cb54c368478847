//! One worker's dialogue (thesis §5.2) as a pure state machine: events in, actions out.
//!
//! States: idle → (confirming yes/no) → (asking for parameters, one at a time) → planning →
//! idle again once the plan is announced and submitted. Jobs run in the background; their
//! speech, their end and status questions are handled in any state.

use crate::announce;
use crate::confidence::{self, Band};
use crate::ctx::{format_cell, DialogueContext, TaskSpec};
use crate::event::{Action, Event, Expectation, Say};
use crate::grounding::{direction_step, snake_cell, Attachment, DiscourseMemory};
use crate::jobs::{JobInfo, JobTracker};
use crate::lang::Lang;
use crate::manual::{self, AssemblyRule};
use crate::phrases;
use crate::questions;
use crate::taskphrase;
use crate::text::{has_phrase, padded, words};
use crate::values::{Answer, Grounder, REF_IT};
use serde_json::{json, Value};
use skillmesh_proto::dialogue::{SystemKind, SystemUtterance};
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState, NodeState};
use skillmesh_proto::kb::{Change, ChangeSet};
use skillmesh_proto::nlu::ParseReply;
use skillmesh_proto::planner::{Plan, PlanReply, Refusal};
use skillmesh_proto::task::{ParamKind, ParameterDef};
use skillmesh_proto::TaskCall;
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use uuid::Uuid;

/// Scenario knowledge the dialogue needs that is not in a task file.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionConfig {
    /// Study: an instance of this concept at the worker's place is the workpiece.
    pub workpiece_concept: String,
    /// MRK4.0: the first object of these concepts delivered in the session becomes the
    /// workpiece ("my current workpiece").
    pub workpiece_bases: Vec<String>,
    /// When a workpiece is finished (manual work + robot work).
    pub assembly: Vec<AssemblyRule>,
    /// Tasks whose id starts with this ship the workpiece; afterwards there is none.
    pub shipping_prefix: String,
}

impl Default for SessionConfig {
    fn default() -> Self {
        SessionConfig {
            workpiece_concept: "Workpiece".into(),
            workpiece_bases: vec!["Housing".into()],
            assembly: vec![AssemblyRule::default()],
            shipping_prefix: "ship".into(),
        }
    }
}

/// A request being put together.
#[derive(Clone, Debug)]
struct Draft {
    spec: TaskSpec,
    /// Values from the NLU not yet checked: parameter → (value, words said).
    raw: BTreeMap<String, (String, String)>,
    args: BTreeMap<String, Value>,
    /// Parameters settled (filled, defaulted or left out).
    settled: BTreeSet<String>,
    /// The request's words (for pronouns and concept mentions).
    text: String,
    pronoun_used: bool,
    attach: Option<(String, String, (i64, i64))>,
}

#[derive(Clone, Debug)]
enum State {
    Idle,
    Confirming {
        draft: Box<Draft>,
        question: String,
    },
    Asking {
        draft: Box<Draft>,
        param: String,
        question: String,
    },
    Planning {
        draft: Box<Draft>,
    },
}

/// A plan submitted, waiting for its job id.
#[derive(Clone, Debug)]
struct InFlight {
    ticket: u64,
    task: String,
    args: BTreeMap<String, Value>,
    phrase: String,
    cancel: bool,
}

const STATUS_PHRASES: [&str; 21] = [
    "what are you doing",
    "what are the robots doing",
    "what are the robots up to",
    "was machen die roboter",
    "was machen die roboter gerade",
    "what are you working on",
    "what is going on",
    "what's going on",
    "what is happening",
    "what's happening",
    "status",
    "how far are you",
    "what is the status",
    "was machst du",
    "was machst du gerade",
    "was tust du",
    "was läuft",
    "was passiert",
    "wie weit bist du",
    "woran arbeitest du",
    "statusbericht",
];
/// How a follow-up to the last request opens (padded, lower case).
const FOLLOW_UP: [&str; 17] = [
    " and ",
    " also ",
    " after that ",
    " then ",
    " next ",
    " now ",
    " same again with ",
    " the same with ",
    " und ",
    " danach ",
    " dann ",
    " als nächstes ",
    " jetzt ",
    " noch ",
    " dasselbe mit ",
    " dasselbe nochmal mit ",
    " und jetzt ",
];
/// How a correction of the last request opens (padded, lower case).
const CORRECTION: [&str; 7] = [
    " no ",
    " not that ",
    " actually ",
    " nein ",
    " nicht das ",
    " doch lieber ",
    " lieber ",
];
/// "Another one" (padded, lower case): the last task again with a fresh thing of its kind.
const ANOTHER: [&str; 9] = [
    " another one ",
    " one more ",
    " another ",
    " noch eine ",
    " noch einer ",
    " noch eins ",
    " noch ein ",
    " the same again ",
    " dasselbe nochmal ",
];
const THANKS: [&str; 12] = [
    "thanks",
    "thank you",
    "cheers",
    "that's it",
    "that is it",
    "great job",
    "danke",
    "vielen dank",
    "dankeschön",
    "das war's",
    "das wars",
    "super danke",
];

/// The words an entity was said with (its value when the NLU kept none).
fn said(e: &skillmesh_proto::nlu::ParsedEntity) -> String {
    if e.text.is_empty() {
        e.value.clone()
    } else {
        e.text.clone()
    }
}

/// A question rather than a command ("what time is it?", "wie spät ist es").
fn is_question(text: &str) -> bool {
    const OPENERS: [&str; 22] = [
        "what", "who", "when", "where", "why", "how", "is", "are", "do", "does", "did", "can",
        "was", "wer", "wann", "wo", "warum", "wie", "ist", "sind", "hast", "kannst",
    ];
    text.trim_end().ends_with('?')
        || words(text)
            .first()
            .is_some_and(|w| OPENERS.contains(&w.as_str()))
}

fn is_thanks(text: &str) -> bool {
    words(text).len() <= 6 && has_phrase(&padded(text), &THANKS)
}

const CANCEL_WORDS: [&str; 10] = [
    "cancel",
    "stop",
    "abort",
    "forget it",
    "never mind",
    "abbrechen",
    "stopp",
    "halt",
    "vergiss es",
    "abbruch",
];
const YES_WORDS: [&str; 12] = [
    "yes", "yeah", "yep", "sure", "correct", "right", "okay", "ok", "ja", "genau", "richtig",
    "jawohl",
];
const NO_WORDS: [&str; 7] = ["no", "nope", "wrong", "nein", "ne", "nö", "falsch"];

/// One worker's dialogue.
#[derive(Clone, Debug)]
pub struct Session {
    id: String,
    lang: Lang,
    /// Whether the language may still follow the first utterance.
    lang_open: bool,
    worker_location: String,
    config: SessionConfig,
    state: State,
    plan_requests: u64,
    plan_answers: u64,
    next_ticket: u64,
    in_flight: VecDeque<InFlight>,
    jobs: JobTracker,
    memory: DiscourseMemory,
}

impl Session {
    /// A session at the worker's place. `lang: None` = take the language of the first
    /// utterance (English until then).
    pub fn new(
        session_id: impl Into<String>,
        lang: Option<Lang>,
        worker_location: impl Into<String>,
    ) -> Session {
        Session::with_config(session_id, lang, worker_location, SessionConfig::default())
    }

    pub fn with_config(
        session_id: impl Into<String>,
        lang: Option<Lang>,
        worker_location: impl Into<String>,
        config: SessionConfig,
    ) -> Session {
        Session {
            id: session_id.into(),
            lang: lang.unwrap_or(Lang::En),
            lang_open: lang.is_none(),
            worker_location: worker_location.into(),
            config,
            state: State::Idle,
            plan_requests: 0,
            plan_answers: 0,
            next_ticket: 0,
            in_flight: VecDeque::new(),
            jobs: JobTracker::default(),
            memory: DiscourseMemory::default(),
        }
    }

    pub fn id(&self) -> &str {
        &self.id
    }

    pub fn lang(&self) -> Lang {
        self.lang
    }

    pub fn worker_location(&self) -> &str {
        &self.worker_location
    }

    pub fn memory(&self) -> &DiscourseMemory {
        &self.memory
    }

    pub fn jobs(&self) -> &[JobInfo] {
        self.jobs.all()
    }

    /// What the session waits for (the service may parse the next utterance accordingly).
    pub fn expectation(&self) -> Expectation {
        match &self.state {
            State::Confirming { .. } => Expectation::YesNo,
            State::Asking { draft, param, .. } => match draft.spec.parameter(param) {
                Some(p) => Expectation::Parameter {
                    task: draft.spec.id.clone(),
                    name: p.name.clone(),
                    kind: p.kind,
                    concepts: p.concepts.clone(),
                    values: p.values.clone(),
                },
                None => Expectation::Request,
            },
            _ => Expectation::Request,
        }
    }

    /// The session's current workpiece: the one it learned (first housing delivered), else
    /// the study workpiece at the worker's place.
    pub fn workpiece(&self, ctx: &dyn DialogueContext) -> Option<String> {
        if let Some(w) = &self.memory.workpiece {
            return Some(w.clone());
        }
        let all = ctx.instances_of(&self.config.workpiece_concept);
        let here = all.iter().find(|w| {
            ctx.property(w, "location")
                .and_then(|v| v.as_str().map(|s| s == self.worker_location))
                .unwrap_or(false)
        });
        here.cloned().or_else(|| {
            if all.len() == 1 {
                all.first().cloned()
            } else {
                None
            }
        })
    }

    /// The bus message for a line this session says.
    pub fn to_utterance(&self, say: &Say, utterance_id: Option<Uuid>) -> SystemUtterance {
        SystemUtterance {
            session: self.id.clone(),
            text: say.text.clone(),
            lang: self.lang.code().to_string(),
            kind: say.kind,
            awaiting_input: say.awaiting_input,
            awaiting_parameter: say.awaiting_parameter.clone(),
            job_id: say.job_id,
            utterance_id,
        }
    }

    /// Feeds one event in; returns what to do, in order.
    pub fn handle(&mut self, event: Event, ctx: &dyn DialogueContext) -> Vec<Action> {
        match event {
            Event::UserSaid {
                text,
                parse,
                asr_confidence,
            } => self.on_user(&text, &parse, asr_confidence, ctx),
            Event::PlanResult(reply) => self.on_plan(reply, ctx),
            Event::Submitted { job_id } => self.on_submitted(job_id),
            Event::SubmitFailed { reason } => self.on_submit_failed(&reason),
            Event::Job(e) => self.on_job(e, ctx),
        }
    }

    // ----- lines ---------------------------------------------------------------------------

    fn say(&self, text: String, kind: SystemKind) -> Action {
        let awaiting_input = matches!(
            kind,
            SystemKind::Question | SystemKind::Confirm | SystemKind::Rephrase
        );
        Action::Say(Say {
            text,
            kind,
            awaiting_input,
            awaiting_parameter: None,
            job_id: None,
        })
    }

    fn say_job(&self, text: String, kind: SystemKind, job: Uuid) -> Action {
        Action::Say(Say {
            text,
            kind,
            awaiting_input: false,
            awaiting_parameter: None,
            job_id: Some(job),
        })
    }

    fn grounder<'a>(&'a self, ctx: &'a dyn DialogueContext) -> Grounder<'a> {
        Grounder {
            ctx,
            memory: &self.memory,
            workpiece: self.workpiece(ctx),
            lang: self.lang,
        }
    }

    // ----- the worker speaks ------------------------------------------------------------

    fn on_user(
        &mut self,
        text: &str,
        parse: &ParseReply,
        asr: Option<f64>,
        ctx: &dyn DialogueContext,
    ) -> Vec<Action> {
        if self.lang_open {
            if let Some(l) = Lang::from_code(&parse.language) {
                self.lang = l;
            }
            self.lang_open = false;
        }
        let conf = confidence::combined(parse.confidence, asr);
        if is_cancel(parse, conf, text) {
            // "Never mind — move the glass to the gluing station": the request wins over
            // the open question or confirmation; nothing runs yet that could be cancelled.
            let carries_request = ctx.task(&parse.intent).is_some()
                && parse.entities.iter().any(|e| e.slot.is_some())
                && !matches!(self.state, State::Idle | State::Planning { .. });
            if !carries_request {
                return self.cancel();
            }
            self.state = State::Idle;
            return self.new_request(text, parse, conf, ctx);
        }
        if is_thanks(text)
            && ctx
                .task(&parse.intent)
                .is_none_or(|_| conf < confidence::CONFIRM_FROM)
        {
            return vec![self.say(phrases::welcome(self.lang), SystemKind::Info)];
        }
        if has_phrase(&padded(text), &STATUS_PHRASES) {
            return vec![self.status(ctx)];
        }
        if let Some(q) = questions::recognise(text, parse, ctx) {
            return vec![self.say(questions::answer(&q, ctx, self.lang), SystemKind::Info)];
        }
        let asking = matches!(self.state, State::Asking { .. });
        if !asking && manual::is_manual_report(text) {
            return self.manual(text, parse, ctx);
        }
        match std::mem::replace(&mut self.state, State::Idle) {
            State::Idle => self.new_request(text, parse, conf, ctx),
            State::Confirming { draft, question } => {
                if is_yes(parse, conf, text) {
                    self.advance(*draft, ctx)
                } else if is_no(parse, conf, text) {
                    vec![self.say(phrases::denied(self.lang), SystemKind::Rephrase)]
                } else if self.is_task_request(parse, conf, ctx) {
                    self.new_request(text, parse, conf, ctx)
                } else {
                    let line = self.say(
                        phrases::yes_or_no(self.lang, &question),
                        SystemKind::Confirm,
                    );
                    self.state = State::Confirming { draft, question };
                    vec![line]
                }
            }
            // A confident request for another task is a new request, not the answer.
            State::Asking { draft, .. }
                if confidence::band(&parse.intent, conf) == Band::Accept
                    && parse.intent != draft.spec.id
                    && ctx.task(&parse.intent).is_some() =>
            {
                self.new_request(text, parse, conf, ctx)
            }
            State::Asking {
                draft,
                param,
                question,
            } => self.on_answer(*draft, param, question, text, parse, ctx),
            State::Planning { draft } => {
                if self.is_task_request(parse, conf, ctx) {
                    self.new_request(text, parse, conf, ctx)
                } else {
                    self.state = State::Planning { draft };
                    vec![self.say(phrases::rephrase(self.lang), SystemKind::Rephrase)]
                }
            }
        }
    }

    fn is_task_request(&self, parse: &ParseReply, conf: f64, ctx: &dyn DialogueContext) -> bool {
        confidence::band(&parse.intent, conf) != Band::Rephrase && ctx.task(&parse.intent).is_some()
    }

    fn new_request(
        &mut self,
        text: &str,
        parse: &ParseReply,
        conf: f64,
        ctx: &dyn DialogueContext,
    ) -> Vec<Action> {
        if let Some(actions) = self.follow_up(text, parse, conf, ctx) {
            return actions;
        }
        let band = confidence::band(&parse.intent, conf);
        if parse.intent == "none" {
            // A command about a known thing that no task covers: say so, with what is
            // possible, instead of "please rephrase"; so too for a confident out-of-scope
            // command ("spin around").
            let thing = parse
                .entities
                .iter()
                .find(|e| ctx.is_instance(&e.value) || ctx.is_concept(&e.value))
                .map(|e| e.text.as_str());
            if thing.is_some() || (conf >= confidence::CONFIRM_FROM && !is_question(text)) {
                return vec![self.say(
                    phrases::no_task(self.lang, thing, &ctx.callable_tasks()),
                    SystemKind::Failure,
                )];
            }
        }
        if band == Band::Rephrase {
            return vec![self.say(phrases::rephrase(self.lang), SystemKind::Rephrase)];
        }
        if matches!(parse.intent.as_str(), "affirm" | "deny") {
            return vec![self.say(phrases::nothing_to_confirm(self.lang), SystemKind::Info)];
        }
        if let Some(u) = parse.unknown.first() {
            // Never swap an unknown name for a known one.
            return vec![self.say(
                phrases::unknown_thing(self.lang, &u.text),
                SystemKind::Failure,
            )];
        }
        let Some(spec) = ctx.task(&parse.intent) else {
            return vec![self.say(
                phrases::cannot_do(self.lang, &parse.intent),
                SystemKind::Rephrase,
            )];
        };
        let mut draft = Draft {
            spec,
            raw: BTreeMap::new(),
            args: BTreeMap::new(),
            settled: BTreeSet::new(),
            text: text.to_string(),
            pronoun_used: false,
            attach: None,
        };
        self.take_entities(&mut draft, parse, ctx);
        if band == Band::Confirm {
            let g = self.grounder(ctx);
            let mut shown = draft.args.clone();
            for (name, (raw, said)) in &draft.raw {
                let v = draft
                    .spec
                    .parameter(name)
                    .and_then(|p| g.resolve(p, raw, said).ok());
                shown.insert(
                    name.clone(),
                    v.unwrap_or_else(|| Value::String(said.clone())),
                );
            }
            let phrase =
                taskphrase::phrase(ctx, &draft.spec.id, Some(&draft.spec), &shown, self.lang);
            let question = phrases::confirm(self.lang, &phrase);
            self.state = State::Confirming {
                draft: Box::new(draft),
                question: question.clone(),
            };
            return vec![self.say(question, SystemKind::Confirm)];
        }
        self.advance(draft, ctx)
    }

    /// "And the steel band", "danach das Uhrwerk B2", "now the 40 mm glass": the last job's
    /// task again, with the named thing in the first parameter it fits and the other
    /// arguments as before. Only when the words open like a follow-up and do not confidently
    /// ask for another task with arguments of its own.
    fn follow_up(
        &mut self,
        text: &str,
        parse: &ParseReply,
        conf: f64,
        ctx: &dyn DialogueContext,
    ) -> Option<Vec<Action>> {
        let p = padded(text);
        let another = ANOTHER.iter().any(|w| p.contains(w));
        let correction = CORRECTION.iter().any(|w| p.starts_with(w));
        if !(another || correction || FOLLOW_UP.iter().any(|w| p.starts_with(w)))
            || !parse.unknown.is_empty()
        {
            return None;
        }
        let last = self.jobs.all().last()?.clone();
        let confident_other = parse.intent != last.task
            && ctx.task(&parse.intent).is_some()
            && confidence::band(&parse.intent, conf) == Band::Accept
            && parse.entities.iter().filter(|e| e.slot.is_some()).count() > 1;
        if confident_other {
            return None;
        }
        let spec = ctx.task(&last.task)?;
        let g = self.grounder(ctx);
        let mut raw: BTreeMap<String, (String, String)> = BTreeMap::new();
        for e in &parse.entities {
            let target = spec.parameters.iter().find(|p| {
                !raw.contains_key(&p.name)
                    && p.kind != ParamKind::Number
                    && g.resolve(p, &e.value, &said(e)).is_ok()
            });
            if let Some(p) = target {
                raw.insert(p.name.clone(), (e.value.clone(), said(e)));
            }
        }
        if raw.is_empty() && !another {
            return None;
        }
        // "Another one": the first thing of the last job, replaced by another of its kind
        // that no job of this session has used.
        if another {
            let used: BTreeSet<String> = self
                .jobs
                .all()
                .iter()
                .flat_map(|j| j.args.values())
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect();
            let first = spec
                .parameters
                .iter()
                .find(|p| p.kind == ParamKind::Instance && !raw.contains_key(&p.name));
            if let Some(p) = first {
                let prev = last.args.get(&p.name).and_then(|v| v.as_str());
                let kind = prev.and_then(|id| ctx.concepts_of(id).into_iter().next());
                let fresh = kind.and_then(|k| {
                    ctx.instances_of(&k).into_iter().find(|id| {
                        !used.contains(id) && g.is_free(id) && g.check_instance(p, id).is_ok()
                    })
                });
                if let Some(id) = fresh {
                    raw.insert(p.name.clone(), (id.clone(), id));
                }
            }
        }
        for p in &spec.parameters {
            if raw.contains_key(&p.name) || p.kind == ParamKind::Number {
                continue;
            }
            if let Some(v) = last.args.get(&p.name) {
                let v = match v {
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                raw.insert(p.name.clone(), (v.clone(), v));
            }
        }
        let draft = Draft {
            spec,
            raw,
            args: BTreeMap::new(),
            settled: BTreeSet::new(),
            text: text.to_string(),
            pronoun_used: false,
            attach: None,
        };
        // "No, the Precise Clock B2": the job just started is the wrong one; stop it and
        // run the corrected one.
        let mut actions = vec![];
        if correction {
            if let Some(j) = self
                .jobs
                .latest_active()
                .filter(|j| j.job_id == last.job_id)
            {
                actions.push(self.say_job(
                    phrases::correcting(self.lang, &j.phrase),
                    SystemKind::Info,
                    j.job_id,
                ));
                actions.push(Action::CancelJob(j.job_id));
            }
        }
        actions.extend(self.advance(draft, ctx));
        Some(actions)
    }

    /// Entities to parameters: by the NLU's slot, else to the first free parameter the value
    /// fits.
    fn take_entities(&self, draft: &mut Draft, parse: &ParseReply, ctx: &dyn DialogueContext) {
        let mut loose = vec![];
        for e in &parse.entities {
            match e
                .slot
                .as_deref()
                .filter(|s| draft.spec.parameter(s).is_some())
            {
                Some(s) if !draft.raw.contains_key(s) => {
                    draft.raw.insert(s.to_string(), (e.value.clone(), said(e)));
                }
                _ => loose.push(e),
            }
        }
        let g = self.grounder(ctx);
        for e in loose {
            let free = draft.spec.parameters.iter().find(|p| {
                !draft.raw.contains_key(&p.name) && g.resolve(p, &e.value, &said(e)).is_ok()
            });
            if let Some(p) = free {
                draft.raw.insert(p.name.clone(), (e.value.clone(), said(e)));
            }
        }
    }

    fn on_answer(
        &mut self,
        mut draft: Draft,
        param: String,
        question: String,
        text: &str,
        parse: &ParseReply,
        ctx: &dyn DialogueContext,
    ) -> Vec<Action> {
        let Some(p) = draft.spec.parameter(&param).cloned() else {
            return self.advance(draft, ctx);
        };
        let answer = self.grounder(ctx).answer(&p, parse, text);
        if let (Answer::Nothing, Some(u)) = (&answer, parse.unknown.first()) {
            let problem = phrases::unknown_thing(self.lang, &u.text);
            return self.ask(draft, &p, Some(problem), ctx);
        }
        match answer {
            Answer::Value(v) => {
                draft.args.insert(param.clone(), v);
                draft.settled.insert(param);
                self.advance(draft, ctx)
            }
            Answer::Problem(problem) => self.ask(draft, &p, Some(problem.message), ctx),
            Answer::Nothing => {
                let line = Action::Say(Say {
                    text: phrases::did_not_catch(self.lang, &question),
                    kind: SystemKind::Question,
                    awaiting_input: true,
                    awaiting_parameter: Some(param.clone()),
                    job_id: None,
                });
                self.state = State::Asking {
                    draft: Box::new(draft),
                    param,
                    question,
                };
                vec![line]
            }
        }
    }

    /// Asks for one parameter (after saying what was wrong, if anything).
    fn ask(
        &mut self,
        draft: Draft,
        p: &ParameterDef,
        problem: Option<String>,
        ctx: &dyn DialogueContext,
    ) -> Vec<Action> {
        let question = self.grounder(ctx).question(p);
        let text = match problem {
            Some(m) => format!("{m} {question}"),
            None => question.clone(),
        };
        self.state = State::Asking {
            draft: Box::new(draft),
            param: p.name.clone(),
            question,
        };
        vec![Action::Say(Say {
            text,
            kind: SystemKind::Question,
            awaiting_input: true,
            awaiting_parameter: Some(p.name.clone()),
            job_id: None,
        })]
    }

    /// Checks and completes the parameters in order; asks for the first one missing or wrong;
    /// when all are there, asks the planner.
    fn advance(&mut self, mut draft: Draft, ctx: &dyn DialogueContext) -> Vec<Action> {
        let params = draft.spec.parameters.clone();
        for p in &params {
            if draft.settled.contains(&p.name) {
                continue;
            }
            let g = self.grounder(ctx);
            if let Some((raw, said)) = draft.raw.remove(&p.name) {
                match g.resolve(p, &raw, &said) {
                    Ok(v) => {
                        draft.args.insert(p.name.clone(), v);
                        draft.settled.insert(p.name.clone());
                        continue;
                    }
                    Err(problem) => return self.ask(draft, p, Some(problem.message), ctx),
                }
            }
            let object_like = matches!(p.kind, ParamKind::Instance | ParamKind::Location);
            if p.required {
                if object_like {
                    if let Some(found) = g.mentioned_concept(p, &draft.text) {
                        match found {
                            Ok(v) => {
                                draft.args.insert(p.name.clone(), v);
                                draft.settled.insert(p.name.clone());
                                continue;
                            }
                            Err(problem) => return self.ask(draft, p, Some(problem.message), ctx),
                        }
                    }
                    if let Some(word) = g.pronoun(&draft.text).filter(|_| !draft.pronoun_used) {
                        draft.pronoun_used = true;
                        match g.ground_reference(p, REF_IT, &word) {
                            Ok(v) => {
                                draft.args.insert(p.name.clone(), v);
                                draft.settled.insert(p.name.clone());
                                continue;
                            }
                            Err(problem) => return self.ask(draft, p, Some(problem.message), ctx),
                        }
                    }
                }
                return self.ask(draft, p, None, ctx);
            }
            // Optional: the default (grounded when it is a reference), else — for objects —
            // the session's workpiece when it fits (grounding needs no annotation, §5.2.5).
            let value = match &p.default {
                Some(Value::String(s)) if s.starts_with('@') => g.ground_reference(p, s, s).ok(),
                Some(d) => Some(d.clone()),
                None if p.kind == ParamKind::Instance => g
                    .workpiece
                    .as_deref()
                    .and_then(|w| g.check_instance(p, w).ok()),
                None => None,
            };
            if let Some(v) = value {
                draft.args.insert(p.name.clone(), v);
            }
            draft.settled.insert(p.name.clone());
        }
        if let Err(message) = self.place_on_grid(&mut draft, ctx) {
            let direction = draft
                .spec
                .parameters
                .iter()
                .find(|p| is_direction_param(p))
                .cloned();
            if let Some(p) = direction {
                draft.args.remove(&p.name);
                draft.settled.remove(&p.name);
                return self.ask(draft, &p, Some(message), ctx);
            }
        }
        let call = TaskCall {
            task: draft.spec.id.clone(),
            args: draft.args.clone(),
            session: Some(self.id.clone()),
            worker_location: Some(self.worker_location.clone()),
            lang: Some(self.lang.code().to_string()),
        };
        self.plan_requests += 1;
        self.state = State::Planning {
            draft: Box::new(draft),
        };
        vec![Action::RequestPlan(call)]
    }

    /// Study tasks with a direction and a `cell` (text "x,y") or `cell_x`/`cell_y` parameter:
    /// the snake rule picks the cell next to the piece added last.
    fn place_on_grid(&self, draft: &mut Draft, ctx: &dyn DialogueContext) -> Result<(), String> {
        let spec = &draft.spec;
        let Some(dir_param) = spec.parameters.iter().find(|p| is_direction_param(p)) else {
            return Ok(());
        };
        let cell_text = spec.parameter("cell").is_some();
        let xy: Vec<(&str, &str)> = [("cell_x", "cell_y"), ("grid_x", "grid_y")]
            .into_iter()
            .filter(|(x, y)| spec.parameter(x).is_some() && spec.parameter(y).is_some())
            .collect();
        let given = ["cell", "cell_x", "grid_x"]
            .iter()
            .any(|k| draft.args.contains_key(*k));
        if given || (!cell_text && xy.is_empty()) {
            return Ok(());
        }
        let Some(direction) = draft
            .args
            .get(&dir_param.name)
            .and_then(|v| v.as_str())
            .map(str::to_string)
        else {
            return Ok(());
        };
        let Some(workpiece) = self.workpiece(ctx) else {
            return Ok(());
        };
        let Some(step) = direction_step(ctx, &direction) else {
            return Ok(());
        };
        let grid = self.memory.grid(ctx, &workpiece);
        let label = ctx
            .label(&direction, self.lang)
            .unwrap_or(direction.clone());
        let cell =
            snake_cell(&grid, step).ok_or_else(|| phrases::no_free_cell(self.lang, &label))?;
        if cell_text {
            draft.args.insert("cell".into(), json!(format_cell(cell)));
        }
        for (x, y) in xy {
            draft.args.insert(x.into(), json!(cell.0));
            draft.args.insert(y.into(), json!(cell.1));
        }
        let piece = spec
            .parameters
            .iter()
            .filter(|p| p.kind == ParamKind::Instance)
            .filter_map(|p| draft.args.get(&p.name).and_then(|v| v.as_str()))
            .find(|v| *v != workpiece)
            .map(str::to_string);
        if let Some(piece) = piece {
            draft.attach = Some((workpiece, piece, cell));
        }
        Ok(())
    }

    // ----- planner and executor answers -------------------------------------------------

    fn on_plan(&mut self, reply: PlanReply, ctx: &dyn DialogueContext) -> Vec<Action> {
        self.plan_answers += 1;
        let current = self.plan_answers == self.plan_requests;
        let State::Planning { draft } = std::mem::replace(&mut self.state, State::Idle) else {
            return vec![];
        };
        if !current {
            self.state = State::Planning { draft };
            return vec![];
        }
        match reply {
            PlanReply::Planned { plan, .. } => self.on_planned(*draft, plan, ctx),
            PlanReply::Refused { refusal } => self.on_refused(*draft, &refusal, ctx),
        }
    }

    fn on_planned(
        &mut self,
        draft: Draft,
        plan: Box<Plan>,
        ctx: &dyn DialogueContext,
    ) -> Vec<Action> {
        let phrase = taskphrase::phrase(
            ctx,
            &draft.spec.id,
            Some(&draft.spec),
            &draft.args,
            self.lang,
        );
        let ticket = self.next_ticket;
        self.next_ticket += 1;
        if let Some((workpiece, piece, cell)) = &draft.attach {
            self.memory.attachments.push(Attachment {
                workpiece: workpiece.clone(),
                piece: piece.clone(),
                cell: *cell,
                job: None,
                ticket,
            });
        }
        // The objects of the call are now the ones last dealt with (first parameter last, so
        // "it" is the object of the request rather than its target).
        for p in draft
            .spec
            .parameters
            .iter()
            .rev()
            .filter(|p| p.kind == ParamKind::Instance)
        {
            if let Some(id) = draft.args.get(&p.name).and_then(|v| v.as_str()) {
                if ctx.is_instance(id) && !crate::announce::is_place_or_robot(ctx, id) {
                    self.memory.note(id);
                }
            }
        }
        self.in_flight.push_back(InFlight {
            ticket,
            task: draft.spec.id.clone(),
            args: draft.args.clone(),
            phrase: phrase.clone(),
            cancel: false,
        });
        let text = announce::announce(ctx, &plan, &phrase, self.lang);
        vec![self.say(text, SystemKind::Announce), Action::Submit(plan)]
    }

    fn on_refused(
        &mut self,
        draft: Draft,
        refusal: &Refusal,
        ctx: &dyn DialogueContext,
    ) -> Vec<Action> {
        let mut out = vec![self.say(
            announce::refusal_text(refusal, self.lang),
            SystemKind::Failure,
        )];
        let param = refusal
            .parameter
            .as_deref()
            .and_then(|n| draft.spec.parameter(n))
            .cloned();
        if let Some(p) = param {
            let mut draft = draft;
            draft.args.remove(&p.name);
            draft.settled.remove(&p.name);
            draft.raw.remove(&p.name);
            // A cell computed from the direction is recomputed once the direction is new.
            if is_direction_param(&p) {
                for k in ["cell", "cell_x", "cell_y", "grid_x", "grid_y"] {
                    draft.args.remove(k);
                }
                draft.attach = None;
            }
            out.extend(self.ask(draft, &p, Some(phrases::try_again(self.lang)), ctx));
        }
        out
    }

    fn on_submitted(&mut self, job_id: Uuid) -> Vec<Action> {
        let Some(f) = self.in_flight.pop_front() else {
            return vec![];
        };
        for a in self
            .memory
            .attachments
            .iter_mut()
            .filter(|a| a.ticket == f.ticket)
        {
            a.job = Some(job_id);
        }
        let known = self.jobs.get(job_id).cloned();
        self.jobs.insert(JobInfo {
            job_id,
            task: f.task,
            args: f.args,
            phrase: f.phrase.clone(),
            state: known.as_ref().map_or(JobState::Queued, |k| k.state),
            current: known.as_ref().and_then(|k| k.current.clone()),
            last_seq: known.as_ref().and_then(|k| k.last_seq),
            ticket: Some(f.ticket),
        });
        if f.cancel {
            return vec![
                Action::CancelJob(job_id),
                self.say_job(
                    phrases::cancelling_job(self.lang, &f.phrase),
                    SystemKind::Info,
                    job_id,
                ),
            ];
        }
        vec![]
    }

    fn on_submit_failed(&mut self, reason: &str) -> Vec<Action> {
        let Some(f) = self.in_flight.pop_front() else {
            return vec![];
        };
        self.memory.forget_attachment(f.ticket, None);
        vec![self.say(
            phrases::submit_failed(self.lang, reason),
            SystemKind::Failure,
        )]
    }

    fn on_job(&mut self, e: JobEvent, ctx: &dyn DialogueContext) -> Vec<Action> {
        let ours = e.session.as_deref() == Some(self.id.as_str());
        if self.jobs.get(e.job_id).is_none() {
            if !ours {
                return vec![];
            }
            // An event before the executor's submit reply: follow the job already.
            self.jobs.insert(JobInfo {
                job_id: e.job_id,
                task: String::new(),
                args: BTreeMap::new(),
                phrase: self.lang.pick("your task", "deine Aufgabe").to_string(),
                state: JobState::Queued,
                current: None,
                last_seq: None,
                ticket: None,
            });
        }
        let lang = self.lang;
        let job = self.jobs.get_mut(e.job_id).expect("inserted above");
        if job.last_seq.is_some_and(|s| e.seq <= s) {
            return vec![];
        }
        job.last_seq = Some(e.seq);
        let id = e.job_id;
        match e.kind {
            JobEventKind::Say { text } => vec![self.say_job(text, SystemKind::Progress, id)],
            JobEventKind::Log { .. } => vec![],
            JobEventKind::Node {
                state,
                robot,
                skill,
                ..
            } => {
                match (state, robot, skill) {
                    (NodeState::Running, Some(r), Some(s)) => job.current = Some((r, s)),
                    (NodeState::Finished | NodeState::Failed, _, _) => job.current = None,
                    _ => {}
                }
                vec![]
            }
            JobEventKind::Job { state, reason } => {
                if job.state.is_final() {
                    return vec![];
                }
                job.state = state;
                let phrase = job.phrase.clone();
                let ticket = job.ticket;
                let reason = reason
                    .filter(|r| !r.trim().is_empty())
                    .unwrap_or_else(|| phrases::no_reason(lang));
                match state {
                    JobState::Succeeded => {
                        let mut out = vec![self.say_job(
                            phrases::job_done(lang, &phrase),
                            SystemKind::Done,
                            id,
                        )];
                        out.extend(self.after_success(id, ctx));
                        out
                    }
                    JobState::Failed => {
                        self.forget(ticket, id);
                        vec![self.say_job(
                            phrases::job_failed(lang, &phrase, &reason),
                            SystemKind::Failure,
                            id,
                        )]
                    }
                    JobState::Exception => {
                        self.forget(ticket, id);
                        vec![self.say_job(
                            phrases::job_exception(lang, &phrase, &reason),
                            SystemKind::Failure,
                            id,
                        )]
                    }
                    JobState::Cancelled => {
                        self.forget(ticket, id);
                        vec![self.say_job(
                            phrases::job_cancelled(lang, &phrase),
                            SystemKind::Info,
                            id,
                        )]
                    }
                    JobState::Replanning => vec![self.say_job(
                        phrases::job_replanning(lang, &phrase),
                        SystemKind::Progress,
                        id,
                    )],
                    JobState::Queued | JobState::Running | JobState::Paused => vec![],
                }
            }
        }
    }

    fn forget(&mut self, ticket: Option<u64>, job: Uuid) {
        self.memory
            .forget_attachment(ticket.unwrap_or(u64::MAX), Some(job));
    }

    /// Bookkeeping when a job ends well: the workpiece, joins, the study grid, shipping.
    fn after_success(&mut self, id: Uuid, ctx: &dyn DialogueContext) -> Vec<Action> {
        let Some(job) = self.jobs.get(id).cloned() else {
            return vec![];
        };
        let objects: Vec<String> = job
            .args
            .values()
            .filter_map(|v| v.as_str())
            .filter(|v| ctx.is_instance(v))
            .map(str::to_string)
            .collect();
        if self.memory.workpiece.is_none() {
            let first = objects
                .iter()
                .find(|o| self.config.workpiece_bases.iter().any(|b| ctx.isa(o, b)));
            self.memory.workpiece = first.cloned();
        }
        let mut changes = vec![];
        let workpiece = self.workpiece(ctx);
        if let Some(wp) = &workpiece {
            if objects.contains(wp) {
                // A robot joined parts to the workpiece (glue_parts(part, target=workpiece)).
                for o in objects.iter().filter(|o| *o != wp) {
                    if self
                        .config
                        .assembly
                        .iter()
                        .any(|r| r.parts.iter().any(|c| ctx.isa(o, c)))
                    {
                        self.memory.joined.insert((o.clone(), wp.clone()));
                    }
                }
                changes.extend(self.finished_changes(ctx, wp));
            }
        }
        // The study's join skills record the cell and `last_added` in their effects; the
        // session's attachment stays as it is consistent with them.
        if job.task.starts_with(&self.config.shipping_prefix) {
            let shipped = workpiece.filter(|w| objects.contains(w) || objects.is_empty());
            if let Some(w) = shipped {
                self.memory.workpiece = None;
                self.memory.attachments.retain(|a| a.workpiece != w);
            }
        }
        if changes.is_empty() {
            vec![]
        } else {
            vec![Action::ReportKb(ChangeSet {
                expected_revision: None,
                changes,
            })]
        }
    }

    /// The change that makes the workpiece finished, when it now is (and was not before).
    fn finished_changes(&mut self, ctx: &dyn DialogueContext, wp: &str) -> Vec<Change> {
        let mut out = vec![];
        for rule in &self.config.assembly {
            let parts = manual::joined_parts(ctx, rule, wp, &self.memory.joined);
            let known = ctx.isa(wp, &rule.finished)
                || self
                    .memory
                    .added_concepts
                    .contains(&(wp.to_string(), rule.finished.clone()));
            if !known && manual::is_complete(ctx, rule, wp, &parts) {
                out.push(Change::AddConcepts {
                    id: wp.into(),
                    concepts: vec![rule.finished.clone()],
                });
                self.memory
                    .added_concepts
                    .insert((wp.to_string(), rule.finished.clone()));
            }
        }
        out
    }

    // ----- intent-free requests: cancel, status, manual work ----------------------------

    fn cancel(&mut self) -> Vec<Action> {
        match std::mem::replace(&mut self.state, State::Idle) {
            State::Confirming { .. } | State::Asking { .. } | State::Planning { .. } => {
                vec![self.say(phrases::cancelled_request(self.lang), SystemKind::Info)]
            }
            State::Idle => {
                if let Some(f) = self.in_flight.back_mut() {
                    f.cancel = true;
                    let text = phrases::cancelling_job(self.lang, &f.phrase);
                    return vec![self.say(text, SystemKind::Info)];
                }
                if let Some(j) = self.jobs.latest_active() {
                    let (id, text) = (j.job_id, phrases::cancelling_job(self.lang, &j.phrase));
                    return vec![
                        Action::CancelJob(id),
                        self.say_job(text, SystemKind::Info, id),
                    ];
                }
                vec![self.say(phrases::nothing_to_cancel(self.lang), SystemKind::Info)]
            }
        }
    }

    fn status(&self, ctx: &dyn DialogueContext) -> Action {
        let mut parts = vec![];
        match &self.state {
            State::Confirming { question, .. } | State::Asking { question, .. } => {
                parts.push(phrases::status_waiting(self.lang, question))
            }
            State::Planning { .. } => parts.push(phrases::status_planning(self.lang)),
            State::Idle => {}
        }
        let jobs: Vec<String> = self
            .jobs
            .active()
            .map(|j| {
                let robot = j
                    .current
                    .as_ref()
                    .map(|(r, _)| ctx.label(r, self.lang).unwrap_or(r.clone()));
                let now = robot
                    .as_deref()
                    .zip(j.current.as_ref().map(|(_, s)| s.as_str()));
                phrases::status_job(
                    self.lang,
                    &j.phrase,
                    now,
                    j.state == JobState::Queued && now.is_none(),
                )
            })
            .chain(
                self.in_flight
                    .iter()
                    .map(|f| phrases::status_job(self.lang, &f.phrase, None, true)),
            )
            .collect();
        if !jobs.is_empty() {
            parts.push(phrases::status_running(self.lang, &jobs));
        }
        if parts.is_empty() {
            parts.push(phrases::status_idle(self.lang));
        }
        self.say(parts.join(" "), SystemKind::Info)
    }

    fn manual(&mut self, text: &str, parse: &ParseReply, ctx: &dyn DialogueContext) -> Vec<Action> {
        let lang = self.lang;
        let Some(wp) = self.workpiece(ctx) else {
            return vec![self.say(phrases::manual_no_workpiece(lang), SystemKind::Info)];
        };
        let Some(rule) = self
            .config
            .assembly
            .iter()
            .find(|r| ctx.isa(&wp, &r.base))
            .cloned()
        else {
            return vec![self.say(phrases::manual_which_part(lang), SystemKind::Info)];
        };
        let is_part = |id: &str| rule.parts.iter().any(|c| ctx.isa(id, c));
        let joined = manual::joined_parts(ctx, &rule, &wp, &self.memory.joined);
        let from_entities = parse
            .entities
            .iter()
            .map(|e| e.value.as_str())
            .find(|v| ctx.is_instance(v) && is_part(v))
            .map(str::to_string);
        let named = manual::named_part_concepts(ctx, &rule, text);
        let from_memory = || -> Option<String> {
            let candidates: Vec<&str> = self
                .memory
                .recent()
                .filter(|id| is_part(id))
                .filter(|id| named.is_empty() || named.iter().any(|c| ctx.isa(id, c)))
                .collect();
            let fresh: Vec<&&str> = candidates
                .iter()
                .filter(|id| !joined.contains(**id))
                .collect();
            match (named.is_empty(), fresh.first(), candidates.first()) {
                // "done" without naming the part: only when one part is open.
                (true, Some(f), _) if fresh.len() == 1 => Some(f.to_string()),
                (true, _, _) => None,
                (false, Some(f), _) => Some(f.to_string()),
                (false, None, c) => c.map(|c| c.to_string()),
            }
        };
        // Nothing remembered (the part came another way): the one such part at hand.
        let from_place = || -> Option<String> {
            let concepts = if named.is_empty() {
                &rule.parts
            } else {
                &named
            };
            let here: BTreeSet<String> = concepts
                .iter()
                .flat_map(|c| ctx.instances_of(c))
                .filter(|id| !joined.contains(id))
                .filter(|id| {
                    ctx.property(id, "location")
                        .is_some_and(|l| l.as_str() == Some(self.worker_location.as_str()))
                })
                .collect();
            (here.len() == 1).then(|| here.into_iter().next().unwrap())
        };
        let Some(part) = from_entities.or_else(from_memory).or_else(from_place) else {
            return vec![self.say(phrases::manual_which_part(lang), SystemKind::Info)];
        };
        let (part_label, wp_label) = (
            ctx.label(&part, lang).unwrap_or(part.clone()),
            ctx.label(&wp, lang).unwrap_or(wp.clone()),
        );
        if joined.contains(&part) {
            return vec![self.say(
                phrases::manual_already(lang, &part_label, &wp_label),
                SystemKind::Info,
            )];
        }
        // The worker can only have joined what is at hand (§5.2.3: a part that is elsewhere
        // is explained, and the KB is left as it is).
        let part_at = ctx
            .property(&part, "location")
            .and_then(|v| v.as_str().map(str::to_string));
        let wp_at = ctx
            .property(&wp, "location")
            .and_then(|v| v.as_str().map(str::to_string));
        if let Some(at) = part_at
            .filter(|at| *at != self.worker_location && *at != wp && Some(at) != wp_at.as_ref())
        {
            let at_label = ctx.label(&at, lang).unwrap_or(at.clone());
            return vec![self.say(
                phrases::manual_not_here(lang, &part_label, &at_label),
                SystemKind::Info,
            )];
        }
        let mut changes = manual::join_changes(&part, &wp);
        self.memory.joined.insert((part.clone(), wp.clone()));
        self.memory.note(&part);
        let finished = self.finished_changes(ctx, &wp);
        let mut text = phrases::manual_noted(lang, &part_label, &wp_label);
        if !finished.is_empty() {
            let label = ctx
                .label(&rule.finished, lang)
                .unwrap_or_else(|| crate::text::humanise(&rule.finished));
            text = format!(
                "{text} {}",
                phrases::manual_finished(lang, &wp_label, &label)
            );
        }
        changes.extend(finished);
        vec![
            Action::ReportKb(ChangeSet {
                expected_revision: None,
                changes,
            }),
            self.say(text, SystemKind::Info),
        ]
    }
}

fn is_direction_param(p: &ParameterDef) -> bool {
    const DIRECTIONS: [&str; 4] = ["left", "right", "top", "bottom"];
    match p.kind {
        ParamKind::Choice => p.values.iter().any(|v| DIRECTIONS.contains(&v.as_str())),
        ParamKind::Instance => p.concepts.iter().any(|c| c == "Direction"),
        _ => false,
    }
}

/// Short utterances made only of these words.
fn only_words(text: &str, list: &[&str]) -> bool {
    let ws = words(text);
    let fillers = [
        "please", "bitte", "that", "it", "das", "es", "now", "jetzt", "sofort",
    ];
    !ws.is_empty()
        && ws.len() <= 4
        && ws
            .iter()
            .all(|w| list.contains(&w.as_str()) || fillers.contains(&w.as_str()))
        && ws.iter().any(|w| list.contains(&w.as_str()))
}

fn is_cancel(parse: &ParseReply, conf: f64, text: &str) -> bool {
    (parse.intent == "cancel" && conf >= confidence::CONFIRM_FROM)
        || only_words(text, &CANCEL_WORDS)
        || has_phrase(&padded(text), &["forget it", "never mind", "vergiss es"])
}

fn is_yes(parse: &ParseReply, conf: f64, text: &str) -> bool {
    (parse.intent == "affirm" && conf >= confidence::CONFIRM_FROM) || only_words(text, &YES_WORDS)
}

fn is_no(parse: &ParseReply, conf: f64, text: &str) -> bool {
    (parse.intent == "deny" && conf >= confidence::CONFIRM_FROM) || only_words(text, &NO_WORDS)
}
