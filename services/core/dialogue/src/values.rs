//! Filling and checking parameter values (thesis §5.2.3–5.2.5): what the NLU found is turned
//! into a value of the parameter's type, grounded against the discourse memory, and checked
//! against the KB (kind, concept constraints, closed lists). A problem comes back as a
//! sentence for the worker.

use crate::ctx::DialogueContext;
use crate::grounding::DiscourseMemory;
use crate::lang::Lang;
use crate::phrases;
use crate::text::{camel, has_phrase, humanise, padded, words};
use serde_json::Value;
use skillmesh_proto::nlu::ParseReply;
use skillmesh_proto::task::{ParamKind, ParameterDef};
use std::collections::BTreeSet;

/// Reference value for "it" (the NLU's convention, see `skillmesh-nlu::spec`).
pub const REF_IT: &str = "@it";
/// Reference value for "my current workpiece".
pub const REF_WORKPIECE: &str = "@workpiece";

/// Concepts that make an instance a location. (Not `LocationEntity`: that is every
/// object that *has* a location, §4.1.)
const LOCATION_CONCEPTS: [&str; 1] = ["Location"];
/// Words that point back at the object last dealt with, when the NLU gave no entity.
const PRONOUNS_ANYWHERE: [&str; 6] = ["it", "es", "ihn", "sie", "them", "ihm"];
/// Pronouns that are also articles or demonstratives; only taken at the end of a request.
const PRONOUNS_FINAL: [&str; 6] = ["that", "this", "das", "dies", "dieses", "diesen"];
/// What makes two things alike: their concepts and their own properties (name, value).
type Likeness = (Vec<String>, Vec<(String, String)>);

/// Properties that say where a thing is or what became of it, not what it is.
const STATE_PROPERTIES: [&str; 9] = [
    "location",
    "attached_to",
    "joined_to",
    "joined_by",
    "grid_x",
    "grid_y",
    "cell",
    "last_added",
    "number",
];
const DEMONSTRATIVES: [&str; 5] = ["den", "die", "dem", "der", "das"];
/// Words after which a demonstrative is no article: directions and particles.
const NO_NOUN_AFTER: [&str; 22] = [
    "oben", "unten", "links", "rechts", "drauf", "dran", "darauf", "daran", "darunter", "an",
    "auf", "hin", "mit", "mal", "bitte", "jetzt", "auch", "nochmal", "noch", "her", "rüber", "weg",
];
const FILLERS: [&str; 8] = [
    "please", "bitte", "too", "auch", "mal", "here", "hier", "now",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProblemKind {
    /// Not a KB instance, not a concept, nothing known by that name.
    Unknown,
    /// Several different things fit the words ("a housing"); the worker must choose.
    Ambiguous,
    /// An instance lacking a required concept ("is not a housing").
    NotA,
    /// A value of another kind (a colour for a location).
    WrongKind,
    NotAChoice,
    NotANumber,
    /// "it" / "my workpiece" with nothing to refer to.
    Unresolved,
    /// The object is somewhere it cannot be taken from: built into a workpiece (§5.2.3: "an
    /// object is requested ... but this object only is available at location y").
    Elsewhere,
}

/// Why a value does not fit, with the sentence for the worker.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub kind: ProblemKind,
    pub message: String,
}

/// The outcome of reading an answer to a parameter question.
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    Value(Value),
    Problem(Problem),
    Nothing,
}

/// Everything needed to turn words into values for one session.
pub struct Grounder<'a> {
    pub ctx: &'a dyn DialogueContext,
    pub memory: &'a DiscourseMemory,
    pub workpiece: Option<String>,
    pub lang: Lang,
}

impl Grounder<'_> {
    fn label(&self, id: &str) -> String {
        self.ctx
            .label(id, self.lang)
            .unwrap_or_else(|| id.to_string())
    }

    fn concept_label(&self, concept: &str) -> String {
        self.ctx
            .label(concept, self.lang)
            .unwrap_or_else(|| humanise(concept))
    }

    fn problem(&self, kind: ProblemKind, message: String) -> Problem {
        Problem { kind, message }
    }

    fn choice_labels(&self, values: &[String]) -> Vec<String> {
        values.iter().map(|v| self.label(v)).collect()
    }

    /// What the parameter expects, as words.
    pub fn expected(&self, p: &ParameterDef) -> String {
        match p.kind {
            ParamKind::Location => phrases::expected_location(self.lang),
            ParamKind::Instance => match p
                .concepts
                .iter()
                .rev()
                .find(|c| self.ctx.label(c, self.lang).is_some())
            {
                Some(c) => phrases::expected_instance(self.lang, &self.concept_label(c)),
                None => phrases::expected_instance(
                    self.lang,
                    &self.concept_label(p.concepts.last().map_or("Object", |c| c)),
                ),
            },
            ParamKind::Choice => {
                phrases::expected_choice(self.lang, &self.choice_labels(&p.values))
            }
            ParamKind::Number => phrases::expected_number(self.lang),
            ParamKind::Boolean => phrases::expected_boolean(self.lang),
            ParamKind::Text => String::new(),
        }
    }

    /// The question for a missing parameter: the task's own (`ask`), else a generated one.
    pub fn question(&self, p: &ParameterDef) -> String {
        if let Some(q) = p.ask.get(self.lang.code()).filter(|q| !q.trim().is_empty()) {
            return q.clone();
        }
        match p.kind {
            ParamKind::Location => phrases::ask_location(self.lang, &p.name),
            ParamKind::Instance => {
                let c = p
                    .concepts
                    .iter()
                    .rev()
                    .find_map(|c| self.ctx.label(c, self.lang));
                phrases::ask_instance(self.lang, c.as_deref(), &p.name)
            }
            ParamKind::Choice => {
                phrases::ask_choice(self.lang, &p.name, &self.choice_labels(&p.values))
            }
            ParamKind::Number => phrases::ask_number(self.lang, &p.name),
            ParamKind::Boolean => phrases::ask_boolean(self.lang, &p.name),
            ParamKind::Text => phrases::ask_text(self.lang, &p.name),
        }
    }

    fn isa(&self, id: &str, concept: &str) -> bool {
        self.ctx.isa(id, concept)
            || self
                .memory
                .added_concepts
                .contains(&(id.to_string(), concept.to_string()))
    }

    fn is_location(&self, id: &str) -> bool {
        LOCATION_CONCEPTS.iter().any(|c| self.isa(id, c))
    }

    /// The most telling concept of an instance, for "is a colour, not a location".
    fn kind_label(&self, id: &str) -> Option<String> {
        self.ctx
            .concepts_of(id)
            .iter()
            .find_map(|c| self.ctx.label(c, self.lang))
    }

    /// Checks a KB instance against an instance or location parameter.
    pub fn check_instance(&self, p: &ParameterDef, id: &str) -> Result<Value, Problem> {
        let label = self.label(id);
        // An instance is everything its concepts make it: a ceiling light that is a place
        // and a switchable device fits a `device` parameter as well as a destination.
        let fits_concepts = !p.concepts.is_empty() && p.concepts.iter().all(|c| self.isa(id, c));
        if p.kind == ParamKind::Location && !self.is_location(id) {
            let msg = phrases::wrong_kind(
                self.lang,
                &label,
                self.kind_label(id).as_deref(),
                &self.expected(p),
            );
            return Err(self.problem(ProblemKind::WrongKind, msg));
        }
        if p.kind == ParamKind::Instance
            && self.is_location(id)
            && !fits_concepts
            && !p.concepts.iter().any(|c| self.is_location_concept(c))
        {
            let msg = phrases::wrong_kind(
                self.lang,
                &label,
                Some(phrases::location_noun(self.lang)),
                &self.expected(p),
            );
            return Err(self.problem(ProblemKind::WrongKind, msg));
        }
        if let Some(missing) = p.concepts.iter().find(|c| !self.isa(id, c)) {
            let msg = phrases::not_a(self.lang, &label, &self.concept_label(missing));
            return Err(self.problem(ProblemKind::NotA, msg));
        }
        if p.kind == ParamKind::Instance {
            if let Some(whole) = self.built_into(id) {
                let place = self
                    .ctx
                    .property(&whole, "location")
                    .and_then(|v| v.as_str().map(|l| self.label(l)));
                let msg =
                    phrases::part_of(self.lang, &label, &self.label(&whole), place.as_deref());
                return Err(self.problem(ProblemKind::Elsewhere, msg));
            }
        }
        Ok(Value::String(id.to_string()))
    }

    /// The object `id` is built into (its `location` is another object, not a place or a
    /// robot carrying it): a robot cannot take it away on its own.
    fn built_into(&self, id: &str) -> Option<String> {
        let l = self.ctx.property(id, "location")?.as_str()?.to_string();
        (l != id
            && self.ctx.is_instance(&l)
            && !self.is_location(&l)
            && !self.ctx.isa(&l, "Robot")
            && !self.ctx.isa(&l, "Zone"))
        .then_some(l)
    }

    fn is_location_concept(&self, c: &str) -> bool {
        LOCATION_CONCEPTS.contains(&c) || LOCATION_CONCEPTS.iter().any(|l| self.ctx.isa(c, l))
    }

    /// A raw value (NLU entity value or default) for a parameter; `said` is the words used.
    pub fn resolve(&self, p: &ParameterDef, raw: &str, said: &str) -> Result<Value, Problem> {
        if raw.starts_with('@') {
            return self.ground_reference(p, raw, said);
        }
        match p.kind {
            ParamKind::Instance | ParamKind::Location => {
                if self.ctx.is_instance(raw) {
                    return self.check_instance(p, raw);
                }
                if let Some(concept) = self.find_concept(raw) {
                    return self.resolve_concept(p, &concept, said);
                }
                if let Some(v) = self.mentioned_concept(p, said) {
                    return v;
                }
                Err(self.problem(
                    ProblemKind::Unknown,
                    phrases::unknown_value(self.lang, said),
                ))
            }
            ParamKind::Choice => {
                if let Some(v) = p.values.iter().find(|v| v.eq_ignore_ascii_case(raw)) {
                    return Ok(Value::String(v.clone()));
                }
                if self.ctx.is_instance(raw) {
                    let msg = phrases::wrong_kind(
                        self.lang,
                        &self.label(raw),
                        self.kind_label(raw).as_deref(),
                        &self.expected(p),
                    );
                    return Err(self.problem(ProblemKind::WrongKind, msg));
                }
                Err(self.problem(
                    ProblemKind::NotAChoice,
                    phrases::not_a_choice(self.lang, said, &self.choice_labels(&p.values)),
                ))
            }
            ParamKind::Number => match raw.trim().replace(',', ".").parse::<f64>() {
                Ok(n) => Ok(number(n)),
                Err(_) => Err(self.problem(
                    ProblemKind::NotANumber,
                    phrases::not_a_number(self.lang, said),
                )),
            },
            ParamKind::Boolean => match raw.trim().to_lowercase().as_str() {
                "true" | "yes" | "ja" | "1" => Ok(Value::Bool(true)),
                "false" | "no" | "nein" | "0" => Ok(Value::Bool(false)),
                _ => Err(self.problem(
                    ProblemKind::WrongKind,
                    phrases::wrong_kind(self.lang, said, None, &self.expected(p)),
                )),
            },
            ParamKind::Text => Ok(Value::String(raw.to_string())),
        }
    }

    /// `@it` → the most recent object that fits; `@workpiece` → the session's workpiece.
    pub fn ground_reference(
        &self,
        p: &ParameterDef,
        reference: &str,
        said: &str,
    ) -> Result<Value, Problem> {
        if reference == REF_WORKPIECE {
            let Some(w) = &self.workpiece else {
                return Err(self.problem(ProblemKind::Unresolved, phrases::no_workpiece(self.lang)));
            };
            return self.check_instance(p, w);
        }
        let mut first_problem = None;
        for id in self.memory.recent() {
            match self.check_instance(p, id) {
                Ok(v) => return Ok(v),
                Err(e) => {
                    first_problem.get_or_insert(e);
                }
            }
        }
        if let Some(w) = &self.workpiece {
            if let Ok(v) = self.check_instance(p, w) {
                return Ok(v);
            }
        }
        Err(first_problem.unwrap_or_else(|| {
            self.problem(
                ProblemKind::Unresolved,
                phrases::unresolved_reference(self.lang, said),
            )
        }))
    }

    /// A value naming a concept rather than an instance ("ball", "finished_wristwatch").
    fn find_concept(&self, raw: &str) -> Option<String> {
        [raw.to_string(), camel(raw)]
            .into_iter()
            .find(|c| self.ctx.is_concept(c))
    }

    /// An instance of `concept` fitting the parameter: what the worker dealt with first (the
    /// workpiece, the discourse memory), then free stock (not joined or attached to anything).
    pub fn resolve_concept(
        &self,
        p: &ParameterDef,
        concept: &str,
        said: &str,
    ) -> Result<Value, Problem> {
        self.resolve_concept_in(p, concept, said, true)
    }

    /// As [`Self::resolve_concept`]; with `any_stock` false an instance the session has not
    /// dealt with is only taken when it is the only one that fits (a concept merely named in
    /// the words — "another location" — must not pick an arbitrary instance).
    fn resolve_concept_in(
        &self,
        p: &ParameterDef,
        concept: &str,
        said: &str,
        any_stock: bool,
    ) -> Result<Value, Problem> {
        let fits = |id: &str| self.isa(id, concept) && self.check_instance(p, id).is_ok();
        let workpiece = self.workpiece.iter().map(String::as_str);
        for id in workpiece.chain(self.memory.recent().filter(|id| self.is_free(id))) {
            if fits(id) {
                return Ok(Value::String(id.to_string()));
            }
        }
        let all = self.ctx.instances_of(concept);
        let fitting = all.iter().filter(|id| fits(id)).count();
        let free = |id: &&String| self.is_free(id);
        // Things of different kinds ("a housing": three models; "a cover glass": 40 and
        // 45 mm) are no stock to pick from: a colleague would ask which one. Things alike
        // in everything but where they are (the study's black balls) are.
        let candidates: Vec<&String> = all.iter().filter(free).filter(|id| fits(id)).collect();
        let kinds: BTreeSet<Likeness> = candidates
            .iter()
            .map(|id| {
                let mut c = self.ctx.concepts_of(id);
                c.sort();
                let props = self
                    .ctx
                    .own_properties(id)
                    .into_iter()
                    .filter(|p| !STATE_PROPERTIES.contains(&p.as_str()))
                    .map(|p| {
                        let v = self
                            .ctx
                            .property(id, &p)
                            .map(|v| v.to_string())
                            .unwrap_or_default();
                        (p, v)
                    })
                    .collect();
                (c, props)
            })
            .collect();
        if any_stock && kinds.len() > 1 {
            let names: Vec<String> = candidates.iter().take(6).map(|id| self.label(id)).collect();
            let msg = phrases::which_one(self.lang, said, &names);
            return Err(self.problem(ProblemKind::Ambiguous, msg));
        }
        if let Some(id) = all
            .iter()
            .filter(free)
            .chain(all.iter())
            .find(|id| fits(id))
            .filter(|_| any_stock || fitting == 1)
        {
            return Ok(Value::String(id.clone()));
        }
        let msg = match all.first() {
            Some(_) => phrases::not_a(self.lang, said, &self.expected_concept_label(p)),
            None => phrases::unknown_value(self.lang, said),
        };
        Err(self.problem(ProblemKind::Unknown, msg))
    }

    /// Not part of something already: not joined or attached (KB or this session), and lying
    /// at a location rather than travelling with another object.
    pub fn is_free(&self, id: &str) -> bool {
        let joined = self.ctx.property(id, "attached_to").is_some()
            || self.ctx.property(id, "joined_to").is_some()
            || self.memory.joined.iter().any(|(p, _)| p == id)
            || self.memory.attachments.iter().any(|a| a.piece == id);
        let carried = self
            .ctx
            .property(id, "location")
            .and_then(|v| v.as_str().map(str::to_string))
            .is_some_and(|l| {
                self.ctx.is_instance(&l) && !self.is_location(&l) && !self.ctx.isa(&l, "Robot")
            });
        !joined && !carried
    }

    fn expected_concept_label(&self, p: &ParameterDef) -> String {
        p.concepts
            .last()
            .map(|c| self.concept_label(c))
            .unwrap_or_else(|| humanise(&p.name))
    }

    /// The words name one of the parameter's concepts ("the finished watch"): the instance
    /// the session dealt with (or the only one) of that concept. `None` when there is none.
    pub fn mentioned_concept(
        &self,
        p: &ParameterDef,
        said: &str,
    ) -> Option<Result<Value, Problem>> {
        let text = padded(said);
        for c in p.concepts.iter().rev() {
            let labels = [Lang::En, Lang::De].map(|l| self.ctx.label(c, l));
            let hit = labels.iter().flatten().any(|l| {
                let l = words(l).join(" ");
                !l.is_empty() && text.contains(&format!(" {l} "))
            });
            // A mention that grounds to nothing is no answer; the question is asked instead.
            if let Some(v) = hit
                .then(|| self.resolve_concept_in(p, c, said, false).ok())
                .flatten()
            {
                return Some(Ok(v));
            }
        }
        None
    }

    /// The pronoun the words point back with ("paint it red", "bring mir das"), if any.
    pub fn pronoun(&self, said: &str) -> Option<String> {
        let ws = words(said);
        if let Some(w) = ws.iter().find(|w| PRONOUNS_ANYWHERE.contains(&w.as_str())) {
            return Some(w.clone());
        }
        // German demonstratives stand for the thing when no noun follows: "schraub den oben
        // drauf", "kleb die links dran".
        for (i, w) in ws.iter().enumerate() {
            let next = ws.get(i + 1).map(String::as_str);
            if DEMONSTRATIVES.contains(&w.as_str())
                && next.is_none_or(|n| NO_NOUN_AFTER.contains(&n))
                && i > 0
            {
                return Some(w.clone());
            }
        }
        let content: Vec<&String> = ws
            .iter()
            .filter(|w| !FILLERS.contains(&w.as_str()))
            .collect();
        content
            .last()
            .filter(|w| PRONOUNS_FINAL.contains(&w.as_str()))
            .map(|w| w.to_string())
    }

    /// Reads the worker's answer to a question about parameter `p`: the entity of the right
    /// type (whatever the intent), else what the words themselves say.
    pub fn answer(&self, p: &ParameterDef, parse: &ParseReply, text: &str) -> Answer {
        let mut entities: Vec<_> = parse.entities.iter().collect();
        entities.sort_by_key(|e| e.slot.as_deref() != Some(p.name.as_str()));
        let mut problem = None;
        for e in entities {
            let said = if e.text.is_empty() {
                e.value.as_str()
            } else {
                e.text.as_str()
            };
            match self.resolve(p, &e.value, said) {
                Ok(v) => return Answer::Value(v),
                Err(pr) => {
                    problem.get_or_insert(pr);
                }
            }
        }
        if let Some(pr) = problem {
            return Answer::Problem(pr);
        }
        self.answer_from_words(p, parse, text)
    }

    fn answer_from_words(&self, p: &ParameterDef, parse: &ParseReply, text: &str) -> Answer {
        let text_p = padded(text);
        match p.kind {
            ParamKind::Choice => {
                for v in &p.values {
                    let names: Vec<String> = std::iter::once(v.clone())
                        .chain(
                            [Lang::En, Lang::De]
                                .iter()
                                .filter_map(|l| self.ctx.label(v, *l)),
                        )
                        .map(|n| words(&n).join(" "))
                        .collect();
                    if names
                        .iter()
                        .any(|n| !n.is_empty() && text_p.contains(&format!(" {n} ")))
                    {
                        return Answer::Value(Value::String(v.clone()));
                    }
                }
                Answer::Nothing
            }
            ParamKind::Number => words(text)
                .iter()
                .find_map(|w| {
                    w.replace(',', ".")
                        .parse::<f64>()
                        .ok()
                        .or_else(|| number_word(w))
                })
                .map_or(Answer::Nothing, |n| Answer::Value(number(n))),
            ParamKind::Boolean => match parse.intent.as_str() {
                "affirm" => Answer::Value(Value::Bool(true)),
                "deny" => Answer::Value(Value::Bool(false)),
                _ if has_phrase(&text_p, &["yes", "ja"]) => Answer::Value(Value::Bool(true)),
                _ if has_phrase(&text_p, &["no", "nein"]) => Answer::Value(Value::Bool(false)),
                _ => Answer::Nothing,
            },
            ParamKind::Text => {
                let t = text.trim();
                if t.is_empty() {
                    Answer::Nothing
                } else {
                    Answer::Value(Value::String(t.to_string()))
                }
            }
            ParamKind::Instance | ParamKind::Location => {
                if let Some(r) = self.mentioned_concept(p, text) {
                    return to_answer(r);
                }
                if let Some(id) = self.label_match(p, &text_p) {
                    return to_answer(self.check_instance(p, &id));
                }
                if let Some(word) = self.pronoun(text) {
                    return to_answer(self.ground_reference(p, REF_IT, &word));
                }
                Answer::Nothing
            }
        }
    }

    /// An instance whose label the words contain (longest label wins), among the candidates
    /// of the parameter's type.
    fn label_match(&self, p: &ParameterDef, text_p: &str) -> Option<String> {
        let pool = match p.kind {
            ParamKind::Location => LOCATION_CONCEPTS
                .iter()
                .flat_map(|c| self.ctx.instances_of(c))
                .collect::<Vec<_>>(),
            _ => p
                .concepts
                .first()
                .map(|c| self.ctx.instances_of(c))
                .unwrap_or_default(),
        };
        let mut best: Option<(usize, String)> = None;
        for id in pool {
            for l in [Lang::En, Lang::De] {
                let Some(label) = self.ctx.label(&id, l) else {
                    continue;
                };
                let n = words(&label).join(" ");
                if !n.is_empty()
                    && text_p.contains(&format!(" {n} "))
                    && best.as_ref().is_none_or(|(len, _)| n.len() > *len)
                {
                    best = Some((n.len(), id.clone()));
                }
            }
        }
        best.map(|(_, id)| id)
    }
}

fn to_answer(r: Result<Value, Problem>) -> Answer {
    match r {
        Ok(v) => Answer::Value(v),
        Err(p) => Answer::Problem(p),
    }
}

/// Integral numbers stay integers in the task call.
fn number(n: f64) -> Value {
    if n.fract() == 0.0 && n.abs() < 9.0e15 {
        Value::from(n as i64)
    } else {
        Value::from(n)
    }
}

fn number_word(w: &str) -> Option<f64> {
    const EN: [&str; 11] = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    const DE: [&str; 11] = [
        "null", "eins", "zwei", "drei", "vier", "fünf", "sechs", "sieben", "acht", "neun", "zehn",
    ];
    EN.iter()
        .position(|x| *x == w)
        .or_else(|| DE.iter().position(|x| *x == w))
        .or(match w {
            "a" | "an" | "ein" | "eine" | "einen" => Some(1),
            _ => None,
        })
        .map(|i| i as f64)
}
