//! Answers computed in-process from KB data, the way the simulated adapters compute them
//! (`skillmesh-sim-robots`): an estimate is travel (distance ÷ `speed_mps`, from where the
//! robot is) plus the robot's `skill_durations_s` (or the simulator's defaults); a check
//! refuses what is too heavy to lift (`payload_g`) or to carry (`carry_limit_g`) and a
//! gold finish for a gripper that is not gentle. For the benchmark and tests: no bus.
//! (Cargo already in a robot's storage is not modelled: the planner asks before anything
//! is loaded.)

use crate::answers::Answers;
use crate::pipeline::Prepared;
use serde_json::Value;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::robot::RobotAction;
use std::collections::BTreeMap;

/// The simulator's defaults (`SimDefaults`): m/s, and seconds per skill.
const DEFAULT_SPEED_MPS: f64 = 1.0;
const OTHER_SKILL_S: f64 = 10.0;
const DEFAULT_DURATIONS: [(&str, f64); 8] = [
    ("move", 0.0),
    ("grab", 10.0),
    ("store", 5.0),
    ("place", 8.0),
    ("glue", 30.0),
    ("inspect", 20.0),
    ("paint", 15.0),
    ("screw", 20.0),
];
const GENTLE: [&str; 2] = ["textile", "gentle"];

fn number(kb: &KnowledgeBase, id: &str, key: &str) -> Option<f64> {
    kb.value(id, key).ok().and_then(Value::as_f64)
}

/// A property by plain or concept-qualified name (`WatchComponent.weight_g`).
fn prop<'a>(props: &'a BTreeMap<String, Value>, name: &str) -> Option<&'a Value> {
    props
        .get(name)
        .or_else(|| {
            props
                .iter()
                .find(|(k, _)| k.rsplit_once('.').is_some_and(|(_, n)| n == name))
                .map(|(_, v)| v)
        })
        .filter(|v| !v.is_null())
}

fn is_place(a: &RobotAction) -> bool {
    a.inputs
        .get("mode")
        .and_then(Value::as_str)
        .is_some_and(|m| m.trim_matches(|c| c == '\'' || c == '"') == "place")
}

fn speed(kb: &KnowledgeBase, robot: &str, mobile: bool) -> Option<f64> {
    match number(kb, robot, "speed_mps") {
        Some(s) if s > 0.0 => Some(s),
        Some(_) => None,
        None => mobile.then_some(DEFAULT_SPEED_MPS),
    }
}

fn work_s(kb: &KnowledgeBase, robot: &str, a: &RobotAction) -> f64 {
    let table = kb.value(robot, "skill_durations_s").ok();
    let own = |skill: &str| table.and_then(|t| t.get(skill)).and_then(Value::as_f64);
    if a.skill == "grab" && is_place(a) {
        if let Some(s) = own("place") {
            return s.max(0.0);
        }
    }
    own(&a.skill)
        .or_else(|| {
            DEFAULT_DURATIONS
                .iter()
                .find(|(k, _)| *k == a.skill)
                .map(|(_, v)| *v)
        })
        .unwrap_or(OTHER_SKILL_S)
        .max(0.0)
}

/// Seconds for `actions` done in order by `robot` starting where it is now.
pub fn estimate(
    kb: &KnowledgeBase,
    robot: &str,
    mobile: bool,
    actions: &[&RobotAction],
) -> Option<f64> {
    let mut at = kb.location_of(robot).unwrap_or_default();
    let v = speed(kb, robot, mobile);
    let mut total = 0.0;
    for a in actions {
        if at != a.location {
            if let Some(v) = v {
                total += kb.distance(&at, &a.location)? / v;
                at = a.location.clone();
            }
        }
        total += work_s(kb, robot, a);
    }
    Some(total)
}

/// The object limits of one action for `robot`.
pub fn check(kb: &KnowledgeBase, robot: &str, a: &RobotAction) -> Result<(), String> {
    let Some(object) = a.inputs.get("object").and_then(Value::as_str) else {
        return Ok(());
    };
    let Some(facts) = a.objects.get(object) else {
        return Ok(());
    };
    let weight = prop(facts, "weight_g").and_then(Value::as_f64);
    match a.skill.as_str() {
        "grab" => {
            if let (Some(w), Some(limit)) = (weight, number(kb, robot, "payload_g")) {
                if w > limit {
                    return Err(format!(
                        "the {object} weighs {w} g; {robot} can lift at most {limit} g"
                    ));
                }
            }
            let finish = prop(facts, "finish").and_then(Value::as_str).unwrap_or("");
            let needs = prop(facts, "required_gripper")
                .and_then(Value::as_str)
                .map(str::to_string)
                .or_else(|| (finish == "gold").then(|| "textile".to_string()));
            let has = kb
                .value(robot, "gripper")
                .ok()
                .and_then(Value::as_str)
                .map(str::to_string);
            if let (Some(needs), Some(has)) = (needs, has) {
                let fits = has == needs
                    || (GENTLE.contains(&has.as_str()) && GENTLE.contains(&needs.as_str()));
                if !fits {
                    return Err(format!(
                        "the {object} needs a {needs} gripper; {robot} has a {has} gripper"
                    ));
                }
            }
        }
        "store" => {
            if let (Some(w), Some(limit)) = (weight, number(kb, robot, "carry_limit_g")) {
                if w > limit {
                    return Err(format!(
                        "the {object} weighs {w} g; {robot} carries at most {limit} g"
                    ));
                }
            }
        }
        _ => {}
    }
    Ok(())
}

/// Every question of `p` answered from the KB.
pub fn local_answers(p: &Prepared, kb: &KnowledgeBase) -> Answers {
    let q = p.questions();
    let mut a = Answers::default();
    for &(r, id) in &q.checks {
        let robot = &p.robots[r];
        a.checks
            .insert((r, id), check(kb, &robot.id, &p.table.actions[id as usize]));
    }
    for &(r, s) in &q.estimates {
        let robot = &p.robots[r];
        let acts: Vec<&RobotAction> = p.table.segment_actions(s).collect();
        if let Some(sec) = estimate(kb, &robot.id, robot.mobile, &acts) {
            a.estimates.insert((r, s), sec);
        }
    }
    a
}
