//! How a task call is said: "bring the EdelGold B- to you". Used for confirmation questions,
//! announcements and status. A task may bring its own phrases ([`TaskSpec::phrases`]); the
//! phrase book below covers the MRK4.0 and study tasks; anything else gets a generic phrase.

use crate::ctx::{DialogueContext, TaskSpec};
use crate::lang::Lang;
use serde_json::Value;
use std::collections::BTreeMap;

/// Default phrases per task id: (en, de). `{param}` is replaced by the value's label.
const PHRASE_BOOK: &[(&str, &str, &str)] = &[
    (
        "bring_object",
        "bring the {object} to you",
        "{object} zu dir bringen",
    ),
    (
        "move_object",
        "move the {object} to the {destination}",
        "{object} zum Ort „{destination}“ bringen",
    ),
    ("inspect_object", "inspect the {object}", "{object} prüfen"),
    (
        "ship_object",
        "ship the {object} to the customer",
        "{object} an den Kunden versenden",
    ),
    (
        "glue_parts",
        "glue the {part} to the {target}",
        "{part} auf {target} kleben",
    ),
    (
        "hand_screws",
        "bring you the screws that fit the {target}",
        "dir die Schrauben bringen, die zu {target} passen",
    ),
    (
        "paint_object",
        "paint the {object} {colour}",
        "{object} {colour} anmalen",
    ),
    (
        "glue_object",
        "glue the {object} on the {direction}",
        "{object} {direction} ankleben",
    ),
    (
        "screw_object",
        "screw the {object} on the {direction}",
        "{object} {direction} anschrauben",
    ),
    (
        "ship_workpiece",
        "ship the workpiece to the customer",
        "das Werkstück an den Kunden versenden",
    ),
];

/// The label of an argument value: KB label, else the value as written.
pub fn value_label<C: DialogueContext + ?Sized>(ctx: &C, value: &Value, lang: Lang) -> String {
    match value {
        Value::String(s) => ctx.label(s, lang).unwrap_or_else(|| s.clone()),
        Value::Bool(b) => lang
            .pick(
                if *b { "yes" } else { "no" },
                if *b { "ja" } else { "nein" },
            )
            .to_string(),
        other => other.to_string(),
    }
}

/// Fills `{param}` placeholders; `None` when one has no value.
fn fill<C: DialogueContext + ?Sized>(
    template: &str,
    args: &BTreeMap<String, Value>,
    ctx: &C,
    lang: Lang,
) -> Option<String> {
    let mut out = String::new();
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let close = rest[open..].find('}')? + open;
        let name = &rest[open + 1..close];
        out.push_str(&value_label(ctx, args.get(name)?, lang));
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    Some(out)
}

/// The call as a verb phrase in the session language.
pub fn phrase<C: DialogueContext + ?Sized>(
    ctx: &C,
    task: &str,
    spec: Option<&TaskSpec>,
    args: &BTreeMap<String, Value>,
    lang: Lang,
) -> String {
    let own = spec
        .and_then(|s| s.phrases.get(lang.code()))
        .map(String::as_str);
    let book = PHRASE_BOOK
        .iter()
        .find(|(id, ..)| *id == task)
        .map(|(_, en, de)| lang.pick(*en, *de));
    for template in [own, book].into_iter().flatten() {
        if let Some(s) = fill(template, args, ctx, lang) {
            return s;
        }
    }
    generic(ctx, task, args, lang)
}

fn generic<C: DialogueContext + ?Sized>(
    ctx: &C,
    task: &str,
    args: &BTreeMap<String, Value>,
    lang: Lang,
) -> String {
    let name = task.replace('_', " ");
    let parts: Vec<String> = args
        .iter()
        .filter(|(k, _)| !k.starts_with('_'))
        .map(|(k, v)| format!("{k}: {}", value_label(ctx, v, lang)))
        .collect();
    let with = if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join(", "))
    };
    match lang {
        Lang::En => format!("do \"{name}\"{with}"),
        Lang::De => format!("„{name}“ ausführen{with}"),
    }
}
