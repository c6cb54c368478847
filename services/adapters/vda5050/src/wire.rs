//! VDA 5050 2.0 / 2.1 messages as serde types: what master control sends (`order`,
//! `instantActions`) and what a vehicle sends (`state`, `connection`, `factsheet`).
//!
//! Field names are the specification's (camelCase). Incoming types are tolerant: a field
//! the specification makes optional is `Option`/defaulted, and unknown fields (vendor
//! extensions, 2.1 additions) are ignored, so a 2.1 vehicle's state reads as well as a
//! 2.0 one's. A test validates every type against the official JSON schemas.

use serde::{Deserialize, Serialize};

/// Protocol versions this adapter speaks (`version` in every header; topics use `v2`).
pub const VERSIONS: [&str; 2] = ["2.0.0", "2.1.0"];

/// The header every message starts with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Header {
    pub header_id: u64,
    /// ISO 8601, UTC (`2026-12-20T12:01:49.123Z`).
    pub timestamp: String,
    pub version: String,
    pub manufacturer: String,
    pub serial_number: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum BlockingType {
    None,
    Soft,
    Hard,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ActionParameter {
    pub key: String,
    pub value: serde_json::Value,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Action {
    pub action_type: String,
    pub action_id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action_description: Option<String>,
    pub blocking_type: BlockingType,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub action_parameters: Vec<ActionParameter>,
}

impl Action {
    pub fn new(action_type: &str, action_id: impl Into<String>, blocking: BlockingType) -> Self {
        Self {
            action_type: action_type.to_string(),
            action_id: action_id.into(),
            action_description: None,
            blocking_type: blocking,
            action_parameters: Vec::new(),
        }
    }

    pub fn param(mut self, key: &str, value: impl Into<serde_json::Value>) -> Self {
        self.action_parameters.push(ActionParameter {
            key: key.to_string(),
            value: value.into(),
        });
        self
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct NodePosition {
    pub x: f64,
    pub y: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allowed_deviation_x_y: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allowed_deviation_theta: Option<f64>,
    pub map_id: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Node {
    pub node_id: String,
    pub sequence_id: u64,
    pub released: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node_position: Option<NodePosition>,
    pub actions: Vec<Action>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Edge {
    pub edge_id: String,
    pub sequence_id: u64,
    pub released: bool,
    pub start_node_id: String,
    pub end_node_id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
    pub actions: Vec<Action>,
}

/// `…/order`, master control → vehicle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Order {
    #[serde(flatten)]
    pub header: Header,
    pub order_id: String,
    pub order_update_id: u64,
    pub nodes: Vec<Node>,
    pub edges: Vec<Edge>,
}

/// `…/instantActions`, master control → vehicle. 2.x names the array `actions`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct InstantActions {
    #[serde(flatten)]
    pub header: Header,
    pub actions: Vec<Action>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum ConnectionState {
    Online,
    Offline,
    #[serde(rename = "CONNECTIONBROKEN")]
    ConnectionBroken,
}

/// `…/connection`, vehicle → master control (retained; the vehicle's last will says
/// `CONNECTIONBROKEN`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Connection {
    #[serde(flatten)]
    pub header: Header,
    pub connection_state: ConnectionState,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct NodeState {
    pub node_id: String,
    pub sequence_id: u64,
    pub released: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node_description: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node_position: Option<NodePosition>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct EdgeState {
    pub edge_id: String,
    pub sequence_id: u64,
    pub released: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_description: Option<String>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum ActionStatus {
    Waiting,
    Initializing,
    Running,
    Paused,
    Finished,
    Failed,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ActionState {
    pub action_id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action_type: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action_description: Option<String>,
    pub action_status: ActionStatus,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result_description: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct AgvPosition {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub map_id: String,
    pub position_initialized: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub localization_score: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deviation_range: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BatteryState {
    pub battery_charge: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery_voltage: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery_health: Option<f64>,
    pub charging: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum ErrorLevel {
    Warning,
    Fatal,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ErrorReference {
    pub reference_key: String,
    pub reference_value: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct VdaError {
    pub error_type: String,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub error_references: Vec<ErrorReference>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error_description: Option<String>,
    pub error_level: ErrorLevel,
}

impl VdaError {
    /// `errorType: errorDescription`, for command messages and logs.
    pub fn text(&self) -> String {
        match &self.error_description {
            Some(d) if !d.is_empty() => format!("{}: {d}", self.error_type),
            _ => self.error_type.clone(),
        }
    }

    pub fn references(&self, key: &str, value: &str) -> bool {
        self.error_references
            .iter()
            .any(|r| r.reference_key == key && r.reference_value == value)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SafetyState {
    pub e_stop: String,
    pub field_violation: bool,
}

/// `…/state`, vehicle → master control.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct State {
    #[serde(flatten)]
    pub header: Header,
    pub order_id: String,
    pub order_update_id: u64,
    pub last_node_id: String,
    pub last_node_sequence_id: u64,
    pub node_states: Vec<NodeState>,
    pub edge_states: Vec<EdgeState>,
    pub driving: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paused: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub agv_position: Option<AgvPosition>,
    pub action_states: Vec<ActionState>,
    pub battery_state: BatteryState,
    /// AUTOMATIC, SEMIAUTOMATIC, MANUAL, SERVICE, TEACHIN (kept as text: a vehicle
    /// reporting anything else is not driven either).
    pub operating_mode: String,
    pub errors: Vec<VdaError>,
    pub safety_state: SafetyState,
}

impl State {
    pub fn action(&self, action_id: &str) -> Option<&ActionState> {
        self.action_states.iter().find(|a| a.action_id == action_id)
    }

    pub fn fatal(&self) -> Option<&VdaError> {
        self.errors
            .iter()
            .find(|e| e.error_level == ErrorLevel::Fatal)
    }

    /// The vehicle accepts orders from master control only in these modes.
    pub fn mode_ok(&self) -> bool {
        matches!(self.operating_mode.as_str(), "AUTOMATIC" | "SEMIAUTOMATIC")
    }
}

// --- factsheet (the parts the adapter reads; everything else is ignored) ---------------

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct TypeSpecification {
    pub series_name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series_description: Option<String>,
    pub agv_kinematic: String,
    pub agv_class: String,
    /// kg.
    pub max_load_mass: f64,
    pub localization_types: Vec<String>,
    pub navigation_types: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PhysicalParameters {
    pub speed_min: f64,
    pub speed_max: f64,
    pub acceleration_max: f64,
    pub deceleration_max: f64,
    pub height_max: f64,
    pub width: f64,
    pub length: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_min: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct AgvAction {
    pub action_type: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action_description: Option<String>,
    /// INSTANT, NODE, EDGE.
    pub action_scopes: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct OptionalParameter {
    pub parameter: String,
    pub support: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ProtocolFeatures {
    pub optional_parameters: Vec<OptionalParameter>,
    pub agv_actions: Vec<AgvAction>,
}

/// `…/factsheet`, vehicle → master control (2.0+; often retained).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Factsheet {
    #[serde(flatten)]
    pub header: Header,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub type_specification: Option<TypeSpecification>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physical_parameters: Option<PhysicalParameters>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub protocol_features: Option<ProtocolFeatures>,
}

impl Factsheet {
    /// Does the vehicle list `action_type` as a node action?
    pub fn node_action(&self, action_type: &str) -> bool {
        self.protocol_features.as_ref().is_some_and(|p| {
            p.agv_actions.iter().any(|a| {
                a.action_type == action_type
                    && a.action_scopes
                        .iter()
                        .any(|s| s.eq_ignore_ascii_case("node"))
            })
        })
    }
}

/// Now as an ISO 8601 UTC timestamp with milliseconds.
pub fn timestamp_now() -> String {
    let d = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    timestamp(d.as_secs() as i64, d.subsec_millis())
}

/// `secs` since the Unix epoch as `YYYY-MM-DDTHH:MM:SS.mmmZ` (civil-from-days, Howard Hinnant).
pub fn timestamp(secs: i64, millis: u32) -> String {
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}.{millis:03}Z",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_are_iso_8601_utc() {
        assert_eq!(timestamp(0, 0), "1970-01-01T00:00:00.000Z");
        assert_eq!(timestamp(1_798_243_309, 123), "2026-12-26T00:01:49.123Z");
        assert_eq!(timestamp(951_782_400, 5), "2000-02-29T00:00:00.005Z");
    }

    #[test]
    fn instant_actions_use_the_2x_key_and_enums_are_upper_case() {
        let ia = InstantActions {
            header: Header {
                header_id: 1,
                timestamp: timestamp(0, 0),
                version: "2.0.0".into(),
                manufacturer: "m".into(),
                serial_number: "s".into(),
            },
            actions: vec![Action::new("cancelOrder", "a1", BlockingType::Hard)],
        };
        let v = serde_json::to_value(&ia).unwrap();
        assert!(v.get("actions").is_some() && v.get("instantActions").is_none());
        assert_eq!(v["actions"][0]["blockingType"], "HARD");
        assert_eq!(v["serialNumber"], "s");
        let c: Connection = serde_json::from_value(serde_json::json!({
            "headerId": 3, "timestamp": "x", "version": "2.0.0", "manufacturer": "m",
            "serialNumber": "s", "connectionState": "CONNECTIONBROKEN"}))
        .unwrap();
        assert_eq!(c.connection_state, ConnectionState::ConnectionBroken);
    }
}
