//! What an adapter knows about one robot and about the site it works in.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use skillmesh_proto::SkillSet;
use std::collections::BTreeMap;

/// `location` of a robot whose KB instance names none.
pub const UNKNOWN_LOCATION: &str = "unknown";

/// One robot served by an adapter: identity, where it is, and its KB properties.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotInfo {
    pub id: String,
    /// The robot concept (`MobiPick`, `Mavic2`...), reported in `RobotState`.
    pub robot_type: String,
    /// Current location id; the SDK updates it after a command whose outcome moves the robot.
    pub location: String,
    /// A robot out of service answers every check with "not ok" and rejects commands.
    #[serde(default = "yes")]
    pub in_service: bool,
    /// Capability → location ids (or zone ids) where the robot may use it. `None` means the
    /// source did not say, and the driver alone decides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skillset: Option<SkillSet>,
    /// Resolved KB properties by plain name and by qualified `Declarer.name`.
    #[serde(default)]
    pub properties: BTreeMap<String, Value>,
}

fn yes() -> bool {
    true
}

impl RobotInfo {
    pub fn new(
        id: impl Into<String>,
        robot_type: impl Into<String>,
        location: impl Into<String>,
    ) -> Self {
        Self {
            id: id.into(),
            robot_type: robot_type.into(),
            location: location.into(),
            in_service: true,
            skillset: None,
            properties: BTreeMap::new(),
        }
    }

    pub fn with_skill(mut self, capability: &str, locations: &[&str]) -> Self {
        self.skillset
            .get_or_insert_with(SkillSet::new)
            .add(capability, locations.iter().map(|l| l.to_string()));
        self
    }

    pub fn with_property(mut self, name: &str, value: Value) -> Self {
        self.properties.insert(name.to_string(), value);
        self
    }

    pub fn property(&self, name: &str) -> Option<&Value> {
        self.properties.get(name).filter(|v| !v.is_null())
    }

    /// A numeric property (numbers, or strings holding a number).
    pub fn number(&self, name: &str) -> Option<f64> {
        number(self.property(name)?)
    }
}

/// A number in a JSON value: `12`, `12.5` or `"12.5"`.
pub fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Number(n) => n.as_f64(),
        Value::String(s) => s.trim().parse().ok(),
        _ => None,
    }
}

/// Planar coordinates of a `Location`, in metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    pub fn distance(&self, other: &Point) -> f64 {
        ((self.x - other.x).powi(2) + (self.y - other.y).powi(2)).sqrt()
    }
}

/// The places robots work at: `Location` coordinates and `Zone` membership.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Site {
    pub locations: BTreeMap<String, Point>,
    /// Zone id → the location ids it contains.
    #[serde(default)]
    pub zones: BTreeMap<String, Vec<String>>,
}

impl Site {
    /// Metres between two locations, `None` when either has no coordinates.
    pub fn distance(&self, from: &str, to: &str) -> Option<f64> {
        if from == to {
            return Some(0.0);
        }
        Some(self.locations.get(from)?.distance(self.locations.get(to)?))
    }

    /// Does a skill's location list (location and zone ids) cover `location`?
    pub fn covers<'a>(
        &self,
        allowed: impl IntoIterator<Item = &'a String>,
        location: &str,
    ) -> bool {
        allowed.into_iter().any(|a| {
            a == location
                || self
                    .zones
                    .get(a)
                    .is_some_and(|z| z.iter().any(|l| l == location))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn distances_and_zone_cover() {
        let mut site = Site::default();
        site.locations.insert("a".into(), Point { x: 0.0, y: 0.0 });
        site.locations.insert("b".into(), Point { x: 3.0, y: 4.0 });
        site.zones.insert("yellow".into(), vec!["a".into()]);
        assert_eq!(site.distance("a", "b"), Some(5.0));
        assert_eq!(site.distance("a", "nowhere"), None);
        let allowed = ["yellow".to_string()];
        assert!(site.covers(&allowed, "a"));
        assert!(!site.covers(&allowed, "b"));
    }

    #[test]
    fn numbers_are_read_from_numbers_and_numeric_strings_only() {
        let r = RobotInfo::new("r", "T", "a")
            .with_property("speed", json!(1.5))
            .with_property("s", json!("2"))
            .with_property("bad", json!("fast"))
            .with_property("none", Value::Null);
        assert_eq!(r.number("speed"), Some(1.5));
        assert_eq!(r.number("s"), Some(2.0));
        assert_eq!(r.number("bad"), None);
        assert_eq!(r.property("none"), None);
    }
}
