//! Manual work (thesis §7.5 steps 4 and 7): the worker screws the clockwork in and attaches
//! the band by hand. No robot task records that, yet the shipping step needs a finished watch
//! (`ship_object` requires `FinishedWristwatch`). The dialogue recognises the worker's
//! statement without an intent ("I have screwed the clockwork in", "done, the band is on",
//! "ich habe das Uhrwerk eingeschraubt") and reports the join to the KB with the same
//! properties the glue skill's effects write (`joined_to`, `location` = the workpiece); when
//! the workpiece then holds every part its kind needs, it gains the finished concept.

use crate::ctx::DialogueContext;
use crate::lang::Lang;
use crate::text::{has_phrase, has_word_part, padded, words};
use serde_json::json;
use skillmesh_proto::kb::Change;
use std::collections::BTreeSet;

/// Which parts make which kind of workpiece finished.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyRule {
    /// The workpiece must be one of these (`Housing`).
    pub base: String,
    /// One part of each of these concepts must be joined to it.
    pub parts: Vec<String>,
    /// Concept added when complete.
    pub finished: String,
}

impl Default for AssemblyRule {
    /// The MRK4.0 wristwatch: housing + clockwork + cover glass + band.
    fn default() -> Self {
        AssemblyRule {
            base: "Housing".into(),
            parts: vec!["Clockwork".into(), "CoverGlass".into(), "Band".into()],
            finished: "FinishedWristwatch".into(),
        }
    }
}

/// Past participles of joining by hand (whole words or word ends).
const DONE_EN: [&str; 10] = [
    "screwed",
    "attached",
    "mounted",
    "fitted",
    "fastened",
    "glued",
    "installed",
    "assembled",
    "inserted",
    "fixed",
];
const DONE_DE: [&str; 9] = [
    "geschraubt",
    "verschraubt",
    "montiert",
    "angebracht",
    "befestigt",
    "eingesetzt",
    "geklebt",
    "angelegt",
    "eingebaut",
];
/// Statements of a state ("the band is on").
const STATE_EN: [&str; 6] = [
    "is on",
    "is in",
    "are on",
    "are in",
    "is attached",
    "is done",
];
const STATE_DE: [&str; 5] = [
    "ist dran",
    "ist drauf",
    "ist drin",
    "sind dran",
    "ist fertig montiert",
];
/// A statement about oneself or the part, not a request.
const SPEAKER_EN: [&str; 9] = [
    "i have",
    "i've",
    "i just",
    "i already",
    "have been",
    "has been",
    "is now",
    "done",
    "finished",
];
const SPEAKER_DE: [&str; 8] = [
    "ich habe",
    "hab",
    "habe",
    "ist jetzt",
    "sind jetzt",
    "wurde",
    "fertig",
    "erledigt",
];
/// Requests that merely use a participle ("I need the glass glued on").
const REQUEST: [&str; 14] = [
    "need",
    "want",
    "please",
    "can you",
    "could you",
    "would you",
    "should",
    "brauche",
    "möchte",
    "bitte",
    "kannst",
    "könntest",
    "soll",
    "würdest",
];

/// Whether the words report a join done by hand.
pub fn is_manual_report(text: &str) -> bool {
    let p = padded(text);
    let ws = words(text);
    if has_phrase(&p, &REQUEST) {
        return false;
    }
    let participle =
        ws.iter().any(|w| DONE_EN.contains(&w.as_str())) || has_word_part(&ws, &DONE_DE);
    // A state only at the end ("the band is on"), not "which housing is in stock".
    let state = STATE_EN.iter().chain(STATE_DE.iter()).any(|s| {
        p.ends_with(&format!(" {s} "))
            || p.contains(&format!(" {s} now "))
            || p.contains(&format!(" {s} jetzt "))
    });
    let speaker = has_phrase(&p, &SPEAKER_EN) || has_phrase(&p, &SPEAKER_DE);
    (participle && speaker) || state
}

/// The concepts of `rule.parts` that the words name ("clockwork", "Armband").
pub fn named_part_concepts(
    ctx: &dyn DialogueContext,
    rule: &AssemblyRule,
    text: &str,
) -> Vec<String> {
    let ws = words(text);
    let p = padded(text);
    rule.parts
        .iter()
        .filter(|c| {
            [Lang::En, Lang::De]
                .iter()
                .filter_map(|l| ctx.label(c, *l))
                .chain(std::iter::once(c.to_string()))
                .any(|l| {
                    let l = words(&l).join(" ");
                    // "armband" also names "Lederarmband"; multi-word labels must appear as such.
                    !l.is_empty()
                        && (p.contains(&format!(" {l} "))
                            || (!l.contains(' ') && ws.iter().any(|w| w.ends_with(&l))))
                })
        })
        .cloned()
        .collect()
}

/// Parts joined to `workpiece`: what the KB says (`joined_to` / `attached_to`) and what this
/// session saw.
pub fn joined_parts(
    ctx: &dyn DialogueContext,
    rule: &AssemblyRule,
    workpiece: &str,
    session_joined: &BTreeSet<(String, String)>,
) -> BTreeSet<String> {
    let mut out: BTreeSet<String> = session_joined
        .iter()
        .filter(|(_, w)| w == workpiece)
        .map(|(p, _)| p.clone())
        .collect();
    for c in &rule.parts {
        for id in ctx.instances_of(c) {
            let on = |prop: &str| {
                ctx.property(&id, prop)
                    .and_then(|v| v.as_str().map(|s| s == workpiece))
                    .unwrap_or(false)
            };
            if on("joined_to") || on("attached_to") {
                out.insert(id);
            }
        }
    }
    out
}

/// Whether the workpiece holds one part of every concept the rule asks for.
pub fn is_complete(
    ctx: &dyn DialogueContext,
    rule: &AssemblyRule,
    workpiece: &str,
    parts: &BTreeSet<String>,
) -> bool {
    ctx.isa(workpiece, &rule.base)
        && rule
            .parts
            .iter()
            .all(|c| parts.iter().any(|p| ctx.isa(p, c)))
}

/// The changes that record `part` as joined to `workpiece` by hand.
pub fn join_changes(part: &str, workpiece: &str) -> Vec<Change> {
    let set = |property: &str, value| Change::SetProperty {
        id: part.into(),
        property: property.into(),
        value,
    };
    vec![
        set("joined_to", json!(workpiece)),
        set("location", json!(workpiece)),
        set("joined_by", json!("hand")),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statements_of_manual_work_are_told_from_requests() {
        for yes in [
            "I have screwed the clockwork in",
            "I've attached the band",
            "done, the band is on",
            "The clockwork is in",
            "Ich habe das Uhrwerk eingeschraubt",
            "Das Armband ist dran",
            "Uhrwerk ist jetzt festgeschraubt",
            "ich hab das Armband angebracht",
        ] {
            assert!(is_manual_report(yes), "{yes}");
        }
        for no in [
            "Screw the cube on the right",
            "I need the Crystalclear 45mm glued onto my workpiece",
            "Glue a Crystalclear 45mm cover glass to my current workpiece.",
            "Hand me the appropriate screws",
            "Die gelbe Kugel bitte links anschrauben",
            "ich brauche das Deckglas auf mein Werkstück geklebt",
            "I am done",
            "What are you doing?",
            "Which housing is in stock?",
        ] {
            assert!(!is_manual_report(no), "{no}");
        }
    }
}
