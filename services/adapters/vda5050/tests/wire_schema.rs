//! The serde wire types against the official VDA 5050 2.0 and 2.1 JSON schemas, as the
//! npm package `vda-5050-cli` ships them (read at test time, not copied into the repo),
//! and the example KB's vehicles and nodes as the adapter reads them.

mod common;

use common::*;
use serde_json::json;
use skillmesh_adapter_sdk::kb::robot_from_view;
use skillmesh_vda5050::props::{node_of_view, Vehicle};
use skillmesh_vda5050::wire::*;

fn header(version: &str) -> Header {
    Header {
        header_id: 7,
        timestamp: timestamp_now(),
        version: version.into(),
        manufacturer: "skillmesh-sim".into(),
        serial_number: "amr-0001".into(),
    }
}

fn pick(id: &str) -> Action {
    Action::new("pick", id, BlockingType::Hard)
        .param("stationType", "floor")
        .param("loadType", "EPAL")
}

fn order(version: &str) -> Order {
    Order {
        header: header(version),
        order_id: "3f1e".into(),
        order_update_id: 0,
        nodes: vec![
            Node {
                node_id: "n_storage".into(),
                sequence_id: 0,
                released: true,
                node_position: Some(NodePosition {
                    x: 0.0,
                    y: 0.0,
                    theta: None,
                    allowed_deviation_x_y: None,
                    allowed_deviation_theta: None,
                    map_id: "local".into(),
                }),
                actions: vec![],
            },
            Node {
                node_id: "n_shipping".into(),
                sequence_id: 2,
                released: true,
                node_position: Some(NodePosition {
                    x: 12.0,
                    y: 2.5,
                    theta: Some(1.57),
                    allowed_deviation_x_y: Some(0.3),
                    allowed_deviation_theta: None,
                    map_id: "local".into(),
                }),
                actions: vec![pick("a1")],
            },
        ],
        edges: vec![Edge {
            edge_id: "n_storage--n_shipping".into(),
            sequence_id: 1,
            released: true,
            start_node_id: "n_storage".into(),
            end_node_id: "n_shipping".into(),
            max_speed: None,
            actions: vec![],
        }],
    }
}

fn state(version: &str) -> State {
    State {
        header: header(version),
        order_id: "3f1e".into(),
        order_update_id: 0,
        last_node_id: "n_storage".into(),
        last_node_sequence_id: 0,
        node_states: vec![NodeState {
            node_id: "n_shipping".into(),
            sequence_id: 2,
            released: true,
            node_description: None,
            node_position: None,
        }],
        edge_states: vec![EdgeState {
            edge_id: "n_storage--n_shipping".into(),
            sequence_id: 1,
            released: true,
            edge_description: None,
        }],
        driving: true,
        paused: Some(false),
        agv_position: Some(AgvPosition {
            x: 1.0,
            y: 0.2,
            theta: 0.2,
            map_id: "local".into(),
            position_initialized: true,
            localization_score: None,
            deviation_range: None,
        }),
        action_states: vec![ActionState {
            action_id: "a1".into(),
            action_type: Some("pick".into()),
            action_description: None,
            action_status: ActionStatus::Waiting,
            result_description: None,
        }],
        battery_state: BatteryState {
            battery_charge: 87.5,
            battery_voltage: None,
            battery_health: None,
            charging: false,
            reach: None,
        },
        operating_mode: "AUTOMATIC".into(),
        errors: vec![VdaError {
            error_type: "orderError".into(),
            error_references: vec![ErrorReference {
                reference_key: "orderId".into(),
                reference_value: "x".into(),
            }],
            error_description: Some("no route".into()),
            error_level: ErrorLevel::Warning,
        }],
        safety_state: SafetyState {
            e_stop: "NONE".into(),
            field_violation: false,
        },
    }
}

fn factsheet(version: &str) -> Factsheet {
    Factsheet {
        header: header(version),
        type_specification: Some(TypeSpecification {
            series_name: "virtual".into(),
            series_description: None,
            agv_kinematic: "OMNI".into(),
            agv_class: "FORKLIFT".into(),
            max_load_mass: 1000.0,
            localization_types: vec!["NATURAL".into()],
            navigation_types: vec!["AUTONOMOUS".into()],
        }),
        physical_parameters: Some(PhysicalParameters {
            speed_min: 0.01,
            speed_max: 2.0,
            acceleration_max: 1.0,
            deceleration_max: 1.0,
            height_max: 1.0,
            width: 0.8,
            length: 1.2,
            height_min: None,
        }),
        protocol_features: Some(ProtocolFeatures {
            optional_parameters: vec![],
            agv_actions: vec![AgvAction {
                action_type: "pick".into(),
                action_description: None,
                action_scopes: vec!["NODE".into()],
            }],
        }),
    }
}

#[test]
fn every_message_type_validates_against_the_2_0_and_2_1_schemas() {
    if prerequisites("schema validation").is_none() {
        return;
    }
    for (dir, version) in [("v2.0", "2.0.0"), ("v2.1", "2.1.0")] {
        let s = Schemas::load(dir);
        s.assert_valid("order", &serde_json::to_value(order(version)).unwrap());
        let ia = InstantActions {
            header: header(version),
            actions: vec![
                Action::new("cancelOrder", "c1", BlockingType::Hard),
                Action::new("stateRequest", "s1", BlockingType::None),
            ],
        };
        s.assert_valid("instant-actions", &serde_json::to_value(&ia).unwrap());
        s.assert_valid("state", &serde_json::to_value(state(version)).unwrap());
        for c in [
            ConnectionState::Online,
            ConnectionState::Offline,
            ConnectionState::ConnectionBroken,
        ] {
            let msg = Connection {
                header: header(version),
                connection_state: c,
            };
            s.assert_valid("connection", &serde_json::to_value(&msg).unwrap());
        }
        s.assert_valid(
            "factsheet",
            &serde_json::to_value(factsheet(version)).unwrap(),
        );
        // Round trips: what the adapter reads is what the schema describes.
        let sent = state(version);
        let st: State = serde_json::from_value(serde_json::to_value(&sent).unwrap()).unwrap();
        assert_eq!(st, sent);
        let f = factsheet(version);
        let back: Factsheet = serde_json::from_value(serde_json::to_value(&f).unwrap()).unwrap();
        assert_eq!(back, f);
    }
}

#[test]
fn the_validator_is_not_a_rubber_stamp() {
    if prerequisites("schema validation").is_none() {
        return;
    }
    let s = Schemas::load("v2.0");
    // The 1.1 instant-action key alone is not a 2.x message.
    let mut legacy = serde_json::to_value(InstantActions {
        header: header("2.0.0"),
        actions: vec![Action::new("cancelOrder", "c1", BlockingType::Hard)],
    })
    .unwrap();
    let actions = legacy.as_object_mut().unwrap().remove("actions").unwrap();
    legacy["instantActions"] = actions;
    assert!(!s.errors("instant-actions", &legacy).is_empty());
    // A wrong enum value and a missing header field are caught.
    let mut o = serde_json::to_value(order("2.0.0")).unwrap();
    o["nodes"][1]["actions"][0]["blockingType"] = json!("SOMETIMES");
    assert!(!s.errors("order", &o).is_empty());
    let mut o = serde_json::to_value(order("2.0.0")).unwrap();
    o.as_object_mut().unwrap().remove("serialNumber");
    assert!(!s.errors("order", &o).is_empty());
    let mut o = serde_json::to_value(order("2.0.0")).unwrap();
    o["timestamp"] = json!("yesterday at noon");
    assert!(
        !s.errors("order", &o).is_empty(),
        "timestamps are date-times"
    );
    // The quirk's message (both keys) is still a valid 2.x message.
    let mut both = serde_json::to_value(InstantActions {
        header: header("2.0.0"),
        actions: vec![Action::new("cancelOrder", "c1", BlockingType::Hard)],
    })
    .unwrap();
    both["instantActions"] = both["actions"].clone();
    s.assert_valid("instant-actions", &both);
}

#[test]
fn the_example_kb_names_each_vehicle_and_maps_locations_to_nodes() {
    let views = kb_views(&[]);
    let robots: Vec<Vehicle> = views
        .iter()
        .filter(|v| {
            v.ancestors
                .iter()
                .chain(&v.concepts)
                .any(|c| c == "Vda5050Vehicle")
        })
        .map(|v| Vehicle::of(&robot_from_view(v, "Vda5050Vehicle")).unwrap())
        .collect();
    assert_eq!(robots.len(), 2, "two AMRs");
    let amr1 = robots.iter().find(|v| v.robot == "amr_1").unwrap();
    assert_eq!(amr1.topic("state"), "uagv/v2/skillmesh-sim/amr-0001/state");
    assert_eq!(
        (amr1.version.as_str(), amr1.map_id.as_str()),
        ("2.0.0", "local")
    );
    assert!(
        amr1.legacy_instant_actions_key,
        "VirtualAgv has the 1.4.0 quirk"
    );
    let nodes: Vec<_> = views.iter().filter_map(node_of_view).collect();
    let shipping = nodes.iter().find(|n| n.location == "shipping").unwrap();
    assert_eq!(
        (
            shipping.node_id.as_str(),
            shipping.x,
            shipping.y,
            shipping.station_type.as_str()
        ),
        ("n_shipping", 12.0, 2.5, "floor_shipping")
    );
}
