//! The KB properties the adapter reads (documented in the crate README): a robot's VDA
//! 5050 identity, and the VDA 5050 node of every KB `Location`.

use serde_json::Value;
use skillmesh_adapter_sdk::{number, RobotInfo};
use skillmesh_proto::kb::InstanceView;
use std::collections::BTreeMap;
use std::time::Duration;

// --- robots ---------------------------------------------------------------------------
/// Required: the vehicle's `manufacturer` (header field and topic level).
pub const MANUFACTURER: &str = "vda_manufacturer";
/// Required: the vehicle's `serialNumber` (header field and topic level).
pub const SERIAL_NUMBER: &str = "vda_serial_number";
/// `interfaceName`, the first topic level; default `uagv`.
pub const INTERFACE_NAME: &str = "vda_interface_name";
/// Protocol version in headers: `2.0.0` (default) or `2.1.0`; topics use `v2`.
pub const VERSION: &str = "vda_version";
/// The vehicle's broker (`mqtt://host:port`); default: the adapter's `broker`.
pub const BROKER: &str = "vda_broker";
/// Map of the robot's nodes when a location names none; default `local`.
pub const MAP_ID: &str = "vda_map_id";
/// `loadType` of pick/drop actions; default `EPAL`.
pub const LOAD_TYPE: &str = "vda_load_type";
/// Seconds without a `state` after which the vehicle counts as lost; default: the
/// adapter's `state_timeout_ms`.
pub const STATE_TIMEOUT_S: &str = "vda_state_timeout_s";
/// skill → VDA 5050 `actionType` for skills other than grab/store/place
/// (`{inspect: scanBarcode}`); a skill named like an action of the factsheet maps to it
/// without an entry.
pub const SKILL_ACTIONS: &str = "vda_skill_actions";
/// Known deviations of a vehicle's software from the specification (list of strings).
pub const QUIRKS: &str = "vda_quirks";
/// The quirk of vda-5050-lib 1.4.0: it reads the instant-action array as `instantActions`.
pub const QUIRK_INSTANT_ACTIONS_KEY: &str = "instantActions-key";
/// Travel speed (m/s) for estimates when the factsheet gives no `speedMax`.
pub const SPEED_MPS: &str = "speed_mps";
/// Seconds per command by capability (estimates of pick/drop work).
pub const SKILL_DURATIONS_S: &str = "skill_durations_s";
/// Below this battery charge (percent) the vehicle takes no new command; default 5.
pub const MIN_BATTERY_PCT: &str = "vda_min_battery_pct";

// --- locations ------------------------------------------------------------------------
/// The `nodeId` of a location; default: the location's id.
pub const NODE_ID: &str = "vda_node_id";
/// Orientation (rad) the vehicle takes at the node; default: none (any).
pub const THETA: &str = "vda_theta";
/// `stationType` of pick/drop at the location; default `floor`.
pub const STATION_TYPE: &str = "vda_station_type";
/// `allowedDeviationXY` of the node (m); default: none (the vehicle's own).
pub const DEVIATION_XY: &str = "vda_allowed_deviation_xy";

/// A robot's VDA 5050 identity and settings, from its KB properties.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    pub robot: String,
    pub manufacturer: String,
    pub serial_number: String,
    pub interface_name: String,
    pub version: String,
    pub broker: Option<String>,
    pub map_id: String,
    pub load_type: String,
    pub state_timeout: Option<Duration>,
    pub skill_actions: BTreeMap<String, String>,
    pub legacy_instant_actions_key: bool,
    pub min_battery_pct: f64,
}

fn text(r: &RobotInfo, name: &str) -> Result<Option<String>, String> {
    match r.property(name) {
        None => Ok(None),
        Some(Value::String(s)) if !s.trim().is_empty() => Ok(Some(s.trim().to_string())),
        Some(Value::Number(n)) => Ok(Some(n.to_string())),
        Some(other) => Err(format!(
            "robot `{}`: KB property `{name}` must be a non-empty string, got {other}",
            r.id
        )),
    }
}

/// A VDA 5050 topic level may not contain `/ + #` (nor be empty for these fields).
fn topic_level(r: &RobotInfo, name: &str, v: &str) -> Result<(), String> {
    if v.contains(['/', '+', '#']) {
        return Err(format!(
            "robot `{}`: KB property `{name}` = `{v}` may not contain `/`, `+` or `#` (it is an MQTT topic level)",
            r.id
        ));
    }
    Ok(())
}

impl Vehicle {
    /// Reads the identity; the error names the robot and the property.
    pub fn of(r: &RobotInfo) -> Result<Vehicle, String> {
        let required = |name: &str| -> Result<String, String> {
            text(r, name)?.ok_or_else(|| {
                format!(
                    "robot `{}` has no KB property `{name}` (a VDA 5050 vehicle needs `{MANUFACTURER}` and `{SERIAL_NUMBER}`)",
                    r.id
                )
            })
        };
        let manufacturer = required(MANUFACTURER)?;
        let serial_number = required(SERIAL_NUMBER)?;
        let interface_name = text(r, INTERFACE_NAME)?.unwrap_or_else(|| "uagv".into());
        for (name, v) in [
            (MANUFACTURER, &manufacturer),
            (SERIAL_NUMBER, &serial_number),
            (INTERFACE_NAME, &interface_name),
        ] {
            topic_level(r, name, v)?;
        }
        let version = text(r, VERSION)?.unwrap_or_else(|| "2.0.0".into());
        let version = match version.as_str() {
            "2" | "2.0" | "2.0.0" => "2.0.0".to_string(),
            "2.1" | "2.1.0" => "2.1.0".to_string(),
            other => {
                return Err(format!(
                    "robot `{}`: KB property `{VERSION}` = `{other}` is not a supported VDA 5050 version (2.0.0, 2.1.0)",
                    r.id
                ))
            }
        };
        let state_timeout = match r.property(STATE_TIMEOUT_S) {
            None => None,
            Some(v) => match number(v) {
                Some(s) if s > 0.0 && s.is_finite() => Some(Duration::from_secs_f64(s)),
                _ => {
                    return Err(format!(
                        "robot `{}`: KB property `{STATE_TIMEOUT_S}` must be a positive number of seconds, got {v}",
                        r.id
                    ))
                }
            },
        };
        let mut skill_actions = BTreeMap::new();
        if let Some(v) = r.property(SKILL_ACTIONS) {
            let Some(map) = v.as_object() else {
                return Err(format!(
                    "robot `{}`: KB property `{SKILL_ACTIONS}` must map skills to action types, got {v}",
                    r.id
                ));
            };
            for (skill, action) in map {
                let Some(a) = action.as_str() else {
                    return Err(format!(
                        "robot `{}`: KB property `{SKILL_ACTIONS}.{skill}` must be an action type (string), got {action}",
                        r.id
                    ));
                };
                skill_actions.insert(skill.clone(), a.to_string());
            }
        }
        let quirks: Vec<String> = match r.property(QUIRKS) {
            None => Vec::new(),
            Some(Value::Array(a)) => a
                .iter()
                .filter_map(|q| q.as_str().map(str::to_string))
                .collect(),
            Some(Value::String(s)) => vec![s.clone()],
            Some(other) => {
                return Err(format!(
                    "robot `{}`: KB property `{QUIRKS}` must be a list of strings, got {other}",
                    r.id
                ))
            }
        };
        for q in &quirks {
            if q != QUIRK_INSTANT_ACTIONS_KEY {
                return Err(format!(
                    "robot `{}`: KB property `{QUIRKS}` names unknown quirk `{q}` (known: {QUIRK_INSTANT_ACTIONS_KEY})",
                    r.id
                ));
            }
        }
        Ok(Vehicle {
            robot: r.id.clone(),
            manufacturer,
            serial_number,
            interface_name,
            version,
            broker: text(r, BROKER)?,
            map_id: text(r, MAP_ID)?.unwrap_or_else(|| "local".into()),
            load_type: text(r, LOAD_TYPE)?.unwrap_or_else(|| "EPAL".into()),
            state_timeout,
            skill_actions,
            legacy_instant_actions_key: quirks.iter().any(|q| q == QUIRK_INSTANT_ACTIONS_KEY),
            min_battery_pct: r.number(MIN_BATTERY_PCT).unwrap_or(5.0),
        })
    }

    /// `interfaceName/v2/manufacturer/serialNumber/{sub}`.
    pub fn topic(&self, sub: &str) -> String {
        format!(
            "{}/v2/{}/{}/{sub}",
            self.interface_name, self.manufacturer, self.serial_number
        )
    }

    /// What identifies the vehicle on its broker.
    pub fn key(&self) -> (String, String, String) {
        (
            self.interface_name.clone(),
            self.manufacturer.clone(),
            self.serial_number.clone(),
        )
    }
}

/// Host and port of `mqtt://host:port`, `tcp://host:port`, `host:port` or `host`.
pub fn parse_broker(url: &str) -> Result<(String, u16), String> {
    let rest = match url.split_once("://") {
        Some(("mqtt" | "tcp", rest)) => rest,
        Some((scheme, _)) => {
            return Err(format!(
                "broker `{url}`: scheme `{scheme}` is not supported (use mqtt://host:port; this build has no TLS)"
            ))
        }
        None => url,
    };
    let rest = rest.trim_end_matches('/');
    let (host, port) = match rest.rsplit_once(':') {
        Some((h, p)) => (
            h,
            p.parse::<u16>()
                .map_err(|_| format!("broker `{url}`: port `{p}` is not a number"))?,
        ),
        None => (rest, 1883),
    };
    if host.is_empty() {
        return Err(format!("broker `{url}` names no host"));
    }
    Ok((host.to_string(), port))
}

/// A KB location as a VDA 5050 node.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeSpec {
    pub location: String,
    pub node_id: String,
    pub x: f64,
    pub y: f64,
    pub theta: Option<f64>,
    pub map_id: Option<String>,
    pub station_type: String,
    pub deviation_xy: Option<f64>,
}

/// The site's nodes: location id → node, and back.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NodeMap {
    pub by_location: BTreeMap<String, NodeSpec>,
}

impl NodeMap {
    pub fn insert(&mut self, n: NodeSpec) {
        self.by_location.insert(n.location.clone(), n);
    }

    pub fn node(&self, location: &str) -> Option<&NodeSpec> {
        self.by_location.get(location)
    }

    /// The location whose node is `node_id`.
    pub fn location_of(&self, node_id: &str) -> Option<&str> {
        self.by_location
            .values()
            .find(|n| n.node_id == node_id)
            .map(|n| n.location.as_str())
    }
}

/// The node of a `Location` instance: needs `x` and `y`; `None` otherwise.
pub fn node_of_view(view: &InstanceView) -> Option<NodeSpec> {
    let props = skillmesh_adapter_sdk::kb::properties_of(view);
    let num = |k: &str| props.get(k).and_then(number);
    let txt = |k: &str| {
        props
            .get(k)
            .and_then(Value::as_str)
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_string)
    };
    Some(NodeSpec {
        location: view.id.clone(),
        node_id: txt(NODE_ID).unwrap_or_else(|| view.id.clone()),
        x: num("x")?,
        y: num("y")?,
        theta: num(THETA),
        map_id: txt(MAP_ID),
        station_type: txt(STATION_TYPE).unwrap_or_else(|| "floor".into()),
        deviation_xy: num(DEVIATION_XY),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn robot() -> RobotInfo {
        RobotInfo::new("amr_1", "Vda5050Vehicle", "storage")
            .with_property(MANUFACTURER, json!("Acme"))
            .with_property(SERIAL_NUMBER, json!("0001"))
    }

    #[test]
    fn identity_defaults_and_topics() {
        let v = Vehicle::of(&robot()).unwrap();
        assert_eq!(v.topic("order"), "uagv/v2/Acme/0001/order");
        assert_eq!(
            (v.version.as_str(), v.load_type.as_str()),
            ("2.0.0", "EPAL")
        );
        assert!(!v.legacy_instant_actions_key);
        let v = Vehicle::of(
            &robot()
                .with_property(VERSION, json!("2.1"))
                .with_property(QUIRKS, json!([QUIRK_INSTANT_ACTIONS_KEY])),
        )
        .unwrap();
        assert_eq!(v.version, "2.1.0");
        assert!(v.legacy_instant_actions_key);
    }

    #[test]
    fn errors_name_the_robot_and_the_property() {
        let e = Vehicle::of(&RobotInfo::new("amr_9", "T", "a")).unwrap_err();
        assert!(e.contains("amr_9") && e.contains(MANUFACTURER), "{e}");
        let e = Vehicle::of(&robot().with_property(VERSION, json!("1.1"))).unwrap_err();
        assert!(e.contains(VERSION) && e.contains("1.1"), "{e}");
        let e = Vehicle::of(&robot().with_property(SERIAL_NUMBER, json!("a/b"))).unwrap_err();
        assert!(
            e.contains(SERIAL_NUMBER) && e.contains("topic level"),
            "{e}"
        );
        let e = Vehicle::of(&robot().with_property(QUIRKS, json!(["fast"]))).unwrap_err();
        assert!(e.contains("fast"), "{e}");
    }

    #[test]
    fn broker_urls() {
        assert_eq!(
            parse_broker("mqtt://10.0.0.5:1884").unwrap(),
            ("10.0.0.5".into(), 1884)
        );
        assert_eq!(
            parse_broker("localhost").unwrap(),
            ("localhost".into(), 1883)
        );
        assert!(parse_broker("mqtts://h:8883").unwrap_err().contains("TLS"));
        assert!(parse_broker("mqtt://h:x").unwrap_err().contains("port"));
    }
}
