//! Questions a worker asks instead of giving work: where a thing is, what the system can do.
//! Recognised by their opening words (the NLU has no task for them), answered from the KB.

use crate::ctx::DialogueContext;
use crate::lang::Lang;
use crate::text::{has_phrase, padded};
use skillmesh_proto::nlu::ParseReply;

/// A recognised question.
#[derive(Clone, Debug, PartialEq)]
pub enum Question {
    /// Where is this instance?
    Where(String),
    /// Where is something the KB does not know (the words as said)?
    WhereUnknown(String),
    /// What can you do?
    Capabilities,
}

const WHERE: &[&str] = &[
    "where is",
    "where are",
    "where's",
    "where can i find",
    "do you know where",
    "wo ist",
    "wo sind",
    "wo liegt",
    "wo liegen",
    "wo finde ich",
    "wo befindet sich",
    "weisst du wo",
    "weißt du wo",
];
const CAPABILITIES: &[&str] = &[
    "what can you do",
    "what are you able to do",
    "what can i ask",
    "what do you do",
    "what tasks",
    "which tasks",
    "help me",
    "was kannst du",
    "was kannst du alles",
    "welche aufgaben",
    "was machst du alles",
    "wobei kannst du helfen",
];

/// The question in `text`, if it is one.
pub fn recognise(text: &str, parse: &ParseReply, ctx: &dyn DialogueContext) -> Option<Question> {
    let p = padded(text);
    if has_phrase(&p, WHERE) {
        if let Some(e) = parse.entities.iter().find(|e| ctx.is_instance(&e.value)) {
            return Some(Question::Where(e.value.clone()));
        }
        let said = parse
            .unknown
            .first()
            .map(|u| u.text.clone())
            .unwrap_or_else(|| text.trim().trim_end_matches('?').to_string());
        return Some(Question::WhereUnknown(said));
    }
    if has_phrase(&p, CAPABILITIES) || p.trim() == "help" || p.trim() == "hilfe" {
        return Some(Question::Capabilities);
    }
    None
}

/// The answer, in words.
pub fn answer(q: &Question, ctx: &dyn DialogueContext, lang: Lang) -> String {
    let label = |id: &str| ctx.label(id, lang).unwrap_or_else(|| id.replace('_', " "));
    match q {
        Question::Where(id) => {
            let at = ctx
                .property(id, "location")
                .and_then(|v| v.as_str().map(str::to_string));
            match (at, lang) {
                (Some(at), Lang::En) => format!("The {} is at the {}.", label(id), label(&at)),
                (Some(at), Lang::De) => format!("{} ist bei: {}.", label(id), label(&at)),
                (None, Lang::En) => format!("I do not know where the {} is.", label(id)),
                (None, Lang::De) => format!("Ich weiß nicht, wo {} ist.", label(id)),
            }
        }
        Question::WhereUnknown(said) => match lang {
            Lang::En => format!("I do not know anything called \"{said}\"."),
            Lang::De => format!("Ich kenne nichts, das „{said}“ heißt."),
        },
        Question::Capabilities => {
            let tasks = ctx.callable_tasks();
            let names = crate::phrases::task_names(&tasks);
            match lang {
                Lang::En if tasks.is_empty() => "I have no tasks loaded right now.".into(),
                Lang::De if tasks.is_empty() => "Ich habe gerade keine Aufgaben geladen.".into(),
                Lang::En => format!(
                    "I can do these tasks: {names}. Tell me what you need, e.g. with the name of a part."
                ),
                Lang::De => format!(
                    "Ich kann diese Aufgaben: {names}. Sag mir, was du brauchst, z. B. mit dem Namen eines Teils."
                ),
            }
        }
    }
}
