//! Plans and refusals in words: who does what (thesis §5.2.6 — the worker can plan their time)
//! and why a request cannot be done (§5.2.3 — caught before any robot moves).

use crate::ctx::DialogueContext;
use crate::lang::Lang;
use crate::phrases;
use skillmesh_proto::planner::{Plan, PlannedAction, Refusal};

/// Skills that only carry things around; a run of them is said as "brings X to L".
const TRANSPORT: [&str; 4] = ["grab", "move", "store", "place"];
/// Input names that hold the object a skill works on, in order of preference.
const OBJECT_INPUTS: [&str; 4] = ["object", "part", "piece", "target"];

fn label(ctx: &dyn DialogueContext, id: &str, lang: Lang) -> String {
    ctx.label(id, lang).unwrap_or_else(|| id.to_string())
}

/// A place or a robot, not an object a worker deals with. (Every object is a
/// `LocationEntity` — it has a location, §4.1 — so that concept says nothing here.)
pub fn is_place_or_robot(ctx: &dyn DialogueContext, id: &str) -> bool {
    ["Location", "Zone", "Robot"].iter().any(|c| ctx.isa(id, c))
}

fn object_of(ctx: &dyn DialogueContext, a: &PlannedAction) -> Option<String> {
    let named = OBJECT_INPUTS
        .iter()
        .filter_map(|k| a.inputs.get(*k))
        .filter_map(|v| v.as_str());
    let any = a.inputs.values().filter_map(|v| v.as_str());
    named
        .chain(any)
        .find(|v| ctx.is_instance(v) && !is_place_or_robot(ctx, v))
        .map(str::to_string)
}

/// One sentence part per piece of work, briefly (§5.2.6: the worker can plan their time):
/// between two skills that are not transport, each object carried is one part naming every
/// robot that handled it and where it ends up ("Baxter, MiR with toolbox and MobiPick bring
/// the EdelGold B- to the workbench"); other skills are one part each ("YuMi glues the
/// Crystalclear 45mm at the YuMi cell"). Drives without a load are not mentioned unless a
/// stretch has nothing else.
pub fn segments(ctx: &dyn DialogueContext, plan: &Plan, lang: Lang) -> Vec<String> {
    let mut out = vec![];
    let mut run: Vec<&PlannedAction> = vec![];
    let flush = |run: &mut Vec<&PlannedAction>, out: &mut Vec<String>| {
        // Objects in the order they are first handled, with their robots and last place.
        let mut objects: Vec<(String, Vec<String>, String)> = vec![];
        for a in run.iter() {
            let Some(o) = object_of(ctx, a) else { continue };
            let i = match objects.iter().position(|(x, ..)| *x == o) {
                Some(i) => i,
                None => {
                    objects.push((o, vec![], String::new()));
                    objects.len() - 1
                }
            };
            let robot = label(ctx, &a.robot, lang);
            if !objects[i].1.contains(&robot) {
                objects[i].1.push(robot);
            }
            objects[i].2 = a.location.clone();
        }
        if objects.is_empty() {
            for a in run.iter() {
                let s = phrases::segment_skill(
                    lang,
                    &label(ctx, &a.robot, lang),
                    &a.skill,
                    None,
                    &label(ctx, &a.location, lang),
                );
                if out.last() != Some(&s) {
                    out.push(s);
                }
            }
        }
        for (o, robots, place) in objects {
            let s = phrases::segment_bring_by(
                lang,
                &robots,
                &label(ctx, &o, lang),
                &label(ctx, &place, lang),
            );
            if out.last() != Some(&s) {
                out.push(s);
            }
        }
        run.clear();
    };
    for a in &plan.actions {
        if TRANSPORT.contains(&a.skill.as_str()) {
            run.push(a);
        } else {
            flush(&mut run, &mut out);
            let robot = label(ctx, &a.robot, lang);
            let object = object_of(ctx, a).map(|o| label(ctx, &o, lang));
            out.push(phrases::segment_skill(
                lang,
                &robot,
                &a.skill,
                object.as_deref(),
                &label(ctx, &a.location, lang),
            ));
        }
    }
    flush(&mut run, &mut out);
    out
}

/// "Okay: mobipick_1 brings the EdelGold B- to the workbench. That takes about 40 seconds."
pub fn announce(ctx: &dyn DialogueContext, plan: &Plan, phrase: &str, lang: Lang) -> String {
    let parts = segments(ctx, plan, lang);
    if parts.is_empty() {
        return phrases::announce_nothing(lang, phrase);
    }
    let seconds: f64 = plan.actions.iter().map(|a| a.estimate_s).sum();
    phrases::announce(lang, &parts, seconds)
}

/// The planner's refusal as a sentence in the session language.
pub fn refusal_text(refusal: &Refusal, lang: Lang) -> String {
    if let Some(m) = refusal
        .messages
        .get(lang.code())
        .filter(|m| !m.trim().is_empty())
    {
        return m.clone();
    }
    if lang == Lang::En && !refusal.message.trim().is_empty() {
        return refusal.message.clone();
    }
    if let Some(m) = phrases::refusal_by_cause(lang, &refusal.cause, refusal.parameter.as_deref()) {
        return m;
    }
    // No sentence of our own: say so in the session language, the planner's words as detail.
    let detail = refusal.message.trim();
    if detail.is_empty() {
        phrases::refusal_generic(lang)
    } else {
        format!(
            "{} ({detail})",
            phrases::refusal_generic(lang).trim_end_matches('.')
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skillmesh_proto::planner::Stage;

    fn refusal(cause: &str, message: &str, de: Option<&str>) -> Refusal {
        Refusal {
            stage: Stage::Match,
            cause: cause.into(),
            message: message.into(),
            messages: de
                .map(|d| [("de".to_string(), d.to_string())].into())
                .unwrap_or_default(),
            parameter: Some("object".into()),
            data: Default::default(),
        }
    }

    #[test]
    fn refusals_are_said_in_the_session_language() {
        let r = refusal(
            "no_robot",
            "No robot can do this.",
            Some("Kein Roboter kann das."),
        );
        assert_eq!(refusal_text(&r, Lang::En), "No robot can do this.");
        assert_eq!(refusal_text(&r, Lang::De), "Kein Roboter kann das.");
        let r = refusal("no_robot", "No robot can do this.", None);
        assert_eq!(
            refusal_text(&r, Lang::De),
            "Das kann gerade kein Roboter ausführen."
        );
        let r = refusal("bad_arguments", "object: not a housing", None);
        assert_eq!(
            refusal_text(&r, Lang::De),
            "Dieser Wert passt nicht zur Aufgabe (object)."
        );
        let r = refusal("internal", "chosen binding has no trace", None);
        assert_eq!(
            refusal_text(&r, Lang::De),
            "Dafür konnte kein Plan erstellt werden (chosen binding has no trace)"
        );
        let r = refusal("internal", "  ", None);
        assert_eq!(
            refusal_text(&r, Lang::En),
            "The planner could not make a plan for that."
        );
    }
}
