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

/// Fills `{param}` placeholders; a parameter without a value is "something".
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
        // A value not given yet is "something" ("You want me to bring something to you?").
        let (label, missing) = match args.get(name) {
            Some(v) => (value_label(ctx, v, lang), false),
            None => (lang.pick("something", "etwas").to_string(), true),
        };
        // Words the worker said ("my current workpiece") bring their own determiner.
        let own = missing
            || ["my ", "your ", "this ", "that ", "it"]
                .iter()
                .any(|d| label.to_lowercase().starts_with(d));
        if own && out.ends_with("the ") {
            out.truncate(out.len() - 4);
        }
        out.push_str(&label);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ctx::TaskSpec;

    struct NoKb;
    impl DialogueContext for NoKb {
        fn task(&self, _: &str) -> Option<TaskSpec> {
            None
        }
        fn label(&self, id: &str, lang: Lang) -> Option<String> {
            (id == "edelgold_b_minus").then(|| lang.pick("EdelGold B-", "EdelGold B-").to_string())
        }
        fn is_instance(&self, id: &str) -> bool {
            id == "edelgold_b_minus"
        }
        fn is_concept(&self, _: &str) -> bool {
            false
        }
        fn isa(&self, _: &str, _: &str) -> bool {
            false
        }
        fn concepts_of(&self, _: &str) -> Vec<String> {
            vec![]
        }
        fn instances_of(&self, _: &str) -> Vec<String> {
            vec![]
        }
        fn property(&self, _: &str, _: &str) -> Option<Value> {
            None
        }
    }

    fn args(pairs: &[(&str, Value)]) -> BTreeMap<String, Value> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect()
    }

    #[test]
    fn phrases_fill_labels_and_fall_back() {
        let a = args(&[
            ("part", "crystalclear_45mm".into()),
            ("target", "my current workpiece".into()),
        ]);
        assert_eq!(
            phrase(&NoKb, "glue_parts", None, &a, Lang::En),
            "glue the crystalclear_45mm to my current workpiece"
        );
        let a = args(&[("object", "edelgold_b_minus".into())]);
        assert_eq!(
            phrase(&NoKb, "bring_object", None, &a, Lang::De),
            "EdelGold B- zu dir bringen"
        );
        // A placeholder without a value is "something" (a request still missing a parameter).
        assert_eq!(
            phrase(&NoKb, "move_object", None, &a, Lang::En),
            "move the EdelGold B- to something"
        );
        assert_eq!(
            phrase(&NoKb, "bring_object", None, &args(&[]), Lang::En),
            "bring something to you"
        );
        assert_eq!(
            phrase(&NoKb, "bring_object", None, &args(&[]), Lang::De),
            "etwas zu dir bringen"
        );
        let a = args(&[("n", 3.into()), ("ok", true.into())]);
        assert_eq!(
            phrase(&NoKb, "count_things", None, &a, Lang::De),
            "„count things“ ausführen (n: 3, ok: ja)"
        );
        let mut spec = TaskSpec {
            id: "x".into(),
            description: String::new(),
            parameters: vec![],
            phrases: Default::default(),
        };
        spec.phrases
            .insert("en".into(), "polish the {object}".into());
        let a = args(&[("object", "edelgold_b_minus".into())]);
        assert_eq!(
            phrase(&NoKb, "x", Some(&spec), &a, Lang::En),
            "polish the EdelGold B-"
        );
    }
}
