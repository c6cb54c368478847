//! The KB property names the simulator reads (kb/mrk40, kb/study), and readers for them.

use serde_json::Value;
use skillmesh_adapter_sdk::{number, RobotInfo};
use skillmesh_proto::robot::RobotAction;
use std::collections::BTreeMap;

// --- robots ---------------------------------------------------------------------------
/// Travel speed of a mobile robot; a robot without it is stationary.
pub const SPEED_MPS: &str = "speed_mps";
/// Seconds per high-level command, by capability (`{grab: 12, store: 6}`).
pub const SKILL_DURATIONS_S: &str = "skill_durations_s";
/// `metal` | `textile` (textile is the gentle one).
pub const GRIPPER: &str = "gripper";
/// Heaviest object an arm may grab.
pub const PAYLOAD_G: &str = "payload_g";
/// How many objects a carrier's storage holds.
pub const STORAGE_CAPACITY: &str = "storage_capacity";
/// Heaviest load a carrier's storage takes (all objects in it together).
pub const CARRY_LIMIT_G: &str = "carry_limit_g";

// --- objects --------------------------------------------------------------------------
pub const WEIGHT_G: &str = "weight_g";
pub const FINISH: &str = "finish";
/// Set by `GoldFinish`: the gripper an object must be handled with.
pub const REQUIRED_GRIPPER: &str = "required_gripper";
/// The input of a robot action naming the object it handles.
pub const OBJECT_INPUT: &str = "object";

/// The input of `grab` saying pick (default) or place (put down).
pub const MODE_INPUT: &str = "mode";

/// A `grab` that puts the object down (`mode: place`; quotes of task-model literals tolerated).
pub fn is_place(action: &RobotAction) -> bool {
    action
        .inputs
        .get(MODE_INPUT)
        .and_then(Value::as_str)
        .is_some_and(|m| m.trim_matches(|c| c == '\'' || c == '"') == "place")
}

/// Grippers that count as gentle: they may touch delicate (gold) surfaces.
const GENTLE: [&str; 2] = ["textile", "gentle"];

/// Seconds of the robot's own table of durations for `skill`.
pub fn skill_duration(robot: &RobotInfo, skill: &str) -> Option<f64> {
    robot
        .property(SKILL_DURATIONS_S)?
        .get(skill)
        .and_then(number)
}

/// The object an action handles: its `object` input, or its only resolved object.
pub fn object_of(action: &RobotAction) -> Option<(&str, Option<&BTreeMap<String, Value>>)> {
    if let Some(id) = action.inputs.get(OBJECT_INPUT).and_then(Value::as_str) {
        return Some((id, action.objects.get(id)));
    }
    if action.objects.len() == 1 {
        let (id, props) = action.objects.iter().next()?;
        return Some((id.as_str(), Some(props)));
    }
    None
}

/// A property of an object by plain name, or qualified by its declaring concept
/// (`WatchComponent.weight_g`), whichever the sender used.
pub fn prop<'a>(props: &'a BTreeMap<String, Value>, name: &str) -> Option<&'a Value> {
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

pub fn weight_g(props: Option<&BTreeMap<String, Value>>) -> Option<f64> {
    prop(props?, WEIGHT_G).and_then(number)
}

/// The gripper an object needs: `required_gripper`, or textile for a gold finish.
pub fn required_gripper(props: Option<&BTreeMap<String, Value>>) -> Option<(String, String)> {
    let props = props?;
    let finish = prop(props, FINISH).and_then(Value::as_str).unwrap_or("");
    if let Some(g) = prop(props, REQUIRED_GRIPPER).and_then(Value::as_str) {
        let why = if finish.is_empty() {
            "it".to_string()
        } else {
            format!("its {finish} finish")
        };
        return Some((g.to_string(), why));
    }
    (finish == "gold").then(|| ("textile".to_string(), "its gold finish".to_string()))
}

/// Does a robot's gripper satisfy the required one?
pub fn gripper_fits(has: &str, needs: &str) -> bool {
    has == needs || (GENTLE.contains(&has) && GENTLE.contains(&needs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn props(v: Value) -> BTreeMap<String, Value> {
        serde_json::from_value(v).unwrap()
    }

    #[test]
    fn gold_needs_a_gentle_gripper() {
        let gold = props(json!({"finish": "gold", "weight_g": 180}));
        assert_eq!(required_gripper(Some(&gold)).unwrap().0, "textile");
        let steel = props(json!({"finish": "steel"}));
        assert_eq!(required_gripper(Some(&steel)), None);
        let explicit = props(json!({"finish": "gold", "required_gripper": "vacuum"}));
        assert_eq!(required_gripper(Some(&explicit)).unwrap().0, "vacuum");
        let qualified =
            props(json!({"WatchComponent.finish": "gold", "WatchComponent.weight_g": 180}));
        assert_eq!(required_gripper(Some(&qualified)).unwrap().0, "textile");
        assert_eq!(weight_g(Some(&qualified)), Some(180.0));
        assert!(gripper_fits("gentle", "textile"));
        assert!(!gripper_fits("metal", "textile"));
    }

    #[test]
    fn the_object_is_the_object_input_or_the_only_one() {
        let mut a = RobotAction {
            skill: "grab".into(),
            location: "storage".into(),
            inputs: Default::default(),
            objects: Default::default(),
        };
        assert!(object_of(&a).is_none());
        a.objects
            .insert("h".into(), props(json!({"weight_g": "180"})));
        assert_eq!(weight_g(object_of(&a).unwrap().1), Some(180.0));
        a.objects.insert("g".into(), props(json!({})));
        assert!(object_of(&a).is_none(), "two objects and no `object` input");
        a.inputs.insert("object".into(), json!("g"));
        assert_eq!(object_of(&a).unwrap().0, "g");
    }

    #[test]
    fn durations_come_from_the_robot_table() {
        let r = RobotInfo::new("m", "MobiPick", "storage")
            .with_property(SKILL_DURATIONS_S, json!({"grab": 12}));
        assert_eq!(skill_duration(&r, "grab"), Some(12.0));
        assert_eq!(skill_duration(&r, "store"), None);
    }
}
