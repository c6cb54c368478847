//! Shared by the sim tests: the MRK4.0 fixture served by a fake KB on a loopback mesh.
#![allow(dead_code)]

use serde_json::Value;
use skillmesh_adapter_sdk::fake_kb::view;
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_proto::kb::InstanceView;
use skillmesh_proto::robot::{CommandRequest, RobotAction};
use skillmesh_proto::SkillSet;
use std::collections::BTreeMap;
use std::time::Duration;
use uuid::Uuid;

pub const WAIT: Duration = Duration::from_secs(5);

pub struct Fixture {
    pub views: Vec<InstanceView>,
    /// Instance id → its properties, as a planner puts them into `RobotAction.objects`.
    pub props: BTreeMap<String, BTreeMap<String, Value>>,
}

pub fn mrk40() -> Fixture {
    fixture(include_str!("../fixtures/mrk40_views.json"))
}

pub fn study() -> Fixture {
    fixture(include_str!("../fixtures/study_views.json"))
}

fn fixture(text: &str) -> Fixture {
    let raw: Value = serde_json::from_str(text).unwrap();
    let all: Vec<String> = serde_json::from_value(raw["all_locations"].clone()).unwrap();
    let mut views = Vec::new();
    let mut props = BTreeMap::new();
    for inst in raw["instances"].as_array().unwrap() {
        let id = inst["id"].as_str().unwrap();
        let concepts: Vec<&str> = inst["concepts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        let skillset = inst.get("skills").map(|s| {
            let mut set = SkillSet::new();
            for (cap, locs) in s.as_object().unwrap() {
                let locs: Vec<String> = match locs {
                    Value::String(all_) if all_ == "all" => all.clone(),
                    other => serde_json::from_value(other.clone()).unwrap(),
                };
                set.add(cap.clone(), locs);
            }
            set
        });
        props.insert(
            id.to_string(),
            serde_json::from_value(inst["properties"].clone()).unwrap(),
        );
        views.push(view(id, &concepts, inst["properties"].clone(), skillset));
    }
    Fixture { views, props }
}

impl Fixture {
    /// A `grab` that puts `object` down (`mode: place`, as the task models write it).
    pub fn place(&self, location: &str, object: &str) -> RobotAction {
        let mut a = self.action("grab", location, Some(object));
        a.inputs
            .insert("mode".into(), Value::String("'place'".into()));
        a
    }

    /// An action on `object` (its KB properties attached).
    pub fn action(&self, skill: &str, location: &str, object: Option<&str>) -> RobotAction {
        let mut a = RobotAction {
            skill: skill.into(),
            location: location.into(),
            inputs: BTreeMap::new(),
            objects: BTreeMap::new(),
        };
        if let Some(o) = object {
            a.inputs.insert("object".into(), Value::String(o.into()));
            a.objects.insert(o.into(), self.props[o].clone());
        }
        a
    }
}

pub fn command(robot: &str, action: RobotAction) -> CommandRequest {
    CommandRequest {
        command_id: Uuid::new_v4(),
        robot: robot.into(),
        job_id: Uuid::new_v4(),
        node_id: "n".into(),
        action,
    }
}

pub async fn mesh() -> (String, Bus, Bus) {
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let client = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    (ep, router, client)
}

/// A simulated adapter running as its own bus client, like its own process.
pub struct Sim {
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    task: tokio::task::JoinHandle<Result<(), skillmesh_sim_robots::SimError>>,
    pub bus: Bus,
}

impl Sim {
    pub async fn spawn(endpoint: &str, config: skillmesh_sim_robots::SimConfig) -> Sim {
        let bus = Bus::open(&BusConfig::client(endpoint)).await.unwrap();
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let b = bus.clone();
        let task = tokio::spawn(async move {
            skillmesh_sim_robots::run(config, b, async {
                let _ = stopped.await;
            })
            .await
        });
        Sim {
            stop: Some(stop),
            task,
            bus,
        }
    }

    pub async fn stop(mut self) {
        let _ = self.stop.take().unwrap().send(());
        tokio::time::timeout(WAIT, self.task)
            .await
            .expect("stops in time")
            .unwrap()
            .unwrap();
        self.bus.close().await;
    }
}

pub fn sim_config(robot_type: &str, sim_speed: f64) -> skillmesh_sim_robots::SimConfig {
    let mut c = skillmesh_sim_robots::SimConfig::new(robot_type);
    c.sim_speed = sim_speed;
    c.shutdown_grace_ms = 200;
    c
}
