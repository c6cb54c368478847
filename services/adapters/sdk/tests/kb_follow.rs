//! Robots from the KB, followed at run time, against a fake KB on the real bus.

mod common;

use common::*;
use serde_json::json;
use skillmesh_adapter_sdk::fake_kb::{view, FakeKb};
use skillmesh_adapter_sdk::{follow_kb, Adapter, AdapterConfig, KbClient};
use skillmesh_proto::kb::{Change, InstanceDef, LocationSpec};
use skillmesh_proto::robot::{CheckReply, CheckRequest, RobotState};
use skillmesh_proto::{keys, Empty, SkillSet};
use std::time::Duration;

fn skills(pairs: &[(&str, &[&str])]) -> SkillSet {
    let mut s = SkillSet::new();
    for (cap, locs) in pairs {
        s.add(*cap, locs.iter().map(|l| l.to_string()));
    }
    s
}

fn fixture() -> Vec<skillmesh_proto::kb::InstanceView> {
    vec![
        view("storage", &["Location"], json!({"x": 0.0, "y": 0.0}), None),
        view(
            "workbench",
            &["Location"],
            json!({"x": 0.0, "y": 5.0}),
            None,
        ),
        view("nowhere", &["Location"], json!({}), None),
        view(
            "drone_zone",
            &["Zone"],
            json!({"locations": ["storage", "workbench"]}),
            None,
        ),
        view(
            "bot_1",
            &["TestBot", "Robot"],
            json!({"location": "storage", "in_service": true, "max_payload": 100}),
            Some(skills(&[("move", &["drone_zone"])])),
        ),
        view(
            "other_1",
            &["OtherBot", "Robot"],
            json!({"location": "storage"}),
            None,
        ),
    ]
}

#[tokio::test(flavor = "multi_thread")]
async fn kb_client_reads_robots_and_the_site() {
    let (router, kbbus, client) = mesh().await;
    let _kb = FakeKb::serve(&kbbus, fixture()).await.unwrap();
    let kb = KbClient::new(client.clone(), WAIT);
    let robots = kb.robots("TestBot").await.unwrap();
    assert_eq!(robots.len(), 1);
    let r = &robots[0];
    assert_eq!(
        (
            r.id.as_str(),
            r.robot_type.as_str(),
            r.location.as_str(),
            r.in_service
        ),
        ("bot_1", "TestBot", "storage", true)
    );
    assert_eq!(r.number("max_payload"), Some(100.0));
    let site = kb.site().await.unwrap();
    assert_eq!(
        site.locations.keys().collect::<Vec<_>>(),
        vec!["storage", "workbench"],
        "no coordinates, no point"
    );
    assert_eq!(site.distance("storage", "workbench"), Some(5.0));
    assert!(site.covers(&["drone_zone".to_string()], "workbench"));
    close([client, kbbus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn robots_added_changed_and_removed_in_the_kb_are_followed() {
    let (router, abus, client) = mesh().await;
    // The adapter starts before the KB: it waits for it.
    let adapter = Adapter::start(
        abus.clone(),
        AdapterConfig::new("TestBot"),
        TestDriver::default(),
    )
    .await
    .unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    let follower = {
        let adapter = adapter.clone();
        tokio::spawn(async move {
            follow_kb(&adapter, "TestBot", Duration::from_millis(500), async {
                let _ = stopped.await;
            })
            .await
        })
    };
    tokio::time::sleep(Duration::from_millis(300)).await;
    let kb = FakeKb::serve(&client, fixture()).await.unwrap();
    client
        .wait_alive(&keys::robot_alive("bot_1"), WAIT)
        .await
        .unwrap();
    assert_eq!(
        adapter.robot_ids(),
        vec!["bot_1"],
        "only robots of the served concept"
    );
    let check = |robot: &'static str, location: &'static str| {
        let client = client.clone();
        async move {
            client
                .query::<_, CheckReply>(
                    &keys::robot_check(robot),
                    &CheckRequest {
                        robot: robot.into(),
                        action: action("move", location),
                    },
                    WAIT,
                )
                .await
                .unwrap()
        }
    };
    assert!(
        check("bot_1", "workbench").await.ok,
        "the zone covers the workbench"
    );
    eventually("the follower subscribed", || async {
        adapter.site().locations.len() == 2
    })
    .await;
    tokio::time::sleep(Duration::from_millis(200)).await;

    // A robot added to the KB at run time is served.
    let mut def = InstanceDef {
        id: "bot_2".into(),
        concepts: vec!["TestBot".into()],
        ..Default::default()
    };
    def.properties.insert("location".into(), json!("workbench"));
    def.skills.insert("move".into(), LocationSpec::All);
    kb.apply(vec![Change::AddInstance { instance: def }])
        .await
        .unwrap();
    client
        .wait_alive(&keys::robot_alive("bot_2"), WAIT)
        .await
        .unwrap();
    let s: RobotState = client
        .query(&keys::robot_state("bot_2"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(s.location, "workbench");
    assert!(check("bot_2", "storage").await.ok);

    // Property changes: out of service, and a location set in the KB.
    kb.apply(vec![
        Change::SetProperty {
            id: "bot_1".into(),
            property: "in_service".into(),
            value: json!(false),
        },
        Change::SetProperty {
            id: "bot_2".into(),
            property: "location".into(),
            value: json!("storage"),
        },
    ])
    .await
    .unwrap();
    eventually("bot_1 out of service", || async {
        !check("bot_1", "workbench").await.ok
    })
    .await;
    eventually("bot_2 relocated", || async {
        adapter.state("bot_2").unwrap().location == "storage"
    })
    .await;

    // A change of another property does not reset where the adapter knows the robot is.
    adapter
        .update_robot("bot_2", |r| r.location = "workbench".into())
        .await;
    kb.apply(vec![Change::SetProperty {
        id: "bot_2".into(),
        property: "max_payload".into(),
        value: json!(7),
    }])
    .await
    .unwrap();
    eventually("bot_2 payload", || async {
        adapter.robot("bot_2").unwrap().number("max_payload") == Some(7.0)
    })
    .await;
    assert_eq!(adapter.state("bot_2").unwrap().location, "workbench");

    // Removed from the KB: no longer served.
    kb.apply(vec![Change::RemoveInstance { id: "bot_1".into() }])
        .await
        .unwrap();
    eventually("bot_1 token gone", || async {
        client
            .alive(&keys::robot_alive("bot_1"), Duration::from_millis(200))
            .await
            .unwrap()
            .is_empty()
    })
    .await;
    assert_eq!(adapter.robot_ids(), vec!["bot_2"]);

    stop.send(()).unwrap();
    follower.await.unwrap().unwrap();
    adapter.shutdown().await;
    drop(kb);
    close([client, abus, router]).await;
}
