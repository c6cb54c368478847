//! The KB service as a real process, queried by other processes over Zenoh on
//! loopback; acknowledged updates survive `kill -9`.

use skillmesh_integration_tests::*;
use skillmesh_proto::kb::{Change, ChangeSet, InstanceView};
use skillmesh_proto::service::UpdateReply;
use skillmesh_proto::{keys, Empty, ErrorCode};
use std::path::Path;
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

fn start_kb(dir: &Path, ep: &str) -> Proc {
    let kb = repo().join("kb/mrk40");
    let state = dir.join("state");
    Proc::spawn(
        Path::new(BIN),
        "kb",
        dir,
        &[
            "service",
            "kb",
            "--kb",
            kb.to_str().unwrap(),
            "--state-dir",
            state.to_str().unwrap(),
            "--listen",
            ep,
        ],
    )
}

#[tokio::test(flavor = "multi_thread")]
async fn kb_service_serves_updates_and_keeps_acknowledged_changes_across_kill_9() {
    let dir = scratch("kb-service");
    let ep = free_tcp_endpoint();
    let mut kb = start_kb(&dir, &ep);
    let bus = client(&ep).await;
    wait_service(&bus, "kb", Duration::from_secs(20)).await;

    // A second process reads an instance.
    let shown = cli_json(
        Path::new(BIN),
        &["kb", "show", "edelgold_b_minus", "--json", "--connect", &ep],
    );
    assert_eq!(shown["id"], "edelgold_b_minus");
    assert_eq!(
        location_of(&shown),
        "storage",
        "components start in the storage"
    );
    let base_revision = shown["revision"].as_u64().unwrap();

    // Updates from another process and from this one.
    let set = cli_json(
        Path::new(BIN),
        &[
            "kb",
            "set",
            "edelgold_b_minus",
            "location",
            "workbench",
            "--json",
            "--connect",
            &ep,
        ],
    );
    assert_eq!(set["revision"].as_u64().unwrap(), base_revision + 1);
    let second: UpdateReply = bus
        .query(
            keys::KB_UPDATE,
            &ChangeSet {
                expected_revision: Some(base_revision + 1),
                changes: vec![Change::SetProperty {
                    id: "crystalclear_45mm".into(),
                    property: "location".into(),
                    value: "yumi_cell".into(),
                }],
            },
            Duration::from_secs(5),
        )
        .await
        .unwrap();
    assert_eq!(second.revision, base_revision + 2);

    // A stale expected revision, an unknown id and garbage are refused with structured errors...
    let stale = bus
        .query::<_, UpdateReply>(
            keys::KB_UPDATE,
            &ChangeSet {
                expected_revision: Some(base_revision),
                changes: vec![Change::SetProperty {
                    id: "edelgold_b_minus".into(),
                    property: "location".into(),
                    value: "shipping".into(),
                }],
            },
            Duration::from_secs(5),
        )
        .await
        .unwrap_err();
    assert_eq!(stale.remote().unwrap().code, ErrorCode::Conflict);
    let unknown = bus
        .query::<_, UpdateReply>(
            keys::KB_UPDATE,
            &ChangeSet {
                expected_revision: None,
                changes: vec![Change::SetProperty {
                    id: "no_such_thing".into(),
                    property: "location".into(),
                    value: "shipping".into(),
                }],
            },
            Duration::from_secs(5),
        )
        .await
        .unwrap_err();
    assert!(
        unknown.remote().unwrap().message.contains("no_such_thing"),
        "{unknown}"
    );
    let garbage = bus
        .query::<_, UpdateReply>(
            keys::KB_UPDATE,
            &serde_json::json!({"changes": 7}),
            Duration::from_secs(5),
        )
        .await
        .unwrap_err();
    assert_eq!(garbage.remote().unwrap().code, ErrorCode::BadRequest);
    let missing = bus
        .query::<_, InstanceView>(
            &keys::kb_instance("no_such_thing"),
            &Empty {},
            Duration::from_secs(5),
        )
        .await
        .unwrap_err();
    assert_eq!(missing.remote().unwrap().code, ErrorCode::NotFound);

    // ...and changed nothing.
    let view: InstanceView = bus
        .query(
            &keys::kb_instance("edelgold_b_minus"),
            &Empty {},
            Duration::from_secs(5),
        )
        .await
        .unwrap();
    assert_eq!(view.revision, base_revision + 2);

    // kill -9 and restart: every acknowledged change is there.
    kb.kill9();
    let _kb = start_kb(&dir, &ep);
    bus.close().await;
    let bus = client(&ep).await;
    wait_service(&bus, "kb", Duration::from_secs(20)).await;
    let shown = cli_json(
        Path::new(BIN),
        &["kb", "show", "edelgold_b_minus", "--json", "--connect", &ep],
    );
    assert_eq!(location_of(&shown), "workbench");
    assert_eq!(shown["revision"].as_u64().unwrap(), base_revision + 2);
    let glass = cli_json(
        Path::new(BIN),
        &[
            "kb",
            "show",
            "crystalclear_45mm",
            "--json",
            "--connect",
            &ep,
        ],
    );
    assert_eq!(location_of(&glass), "yumi_cell");
    bus.close().await;
}

#[test]
fn kb_check_reports_every_problem_with_file_and_line() {
    let ok = run_cli(
        Path::new(BIN),
        &[
            "kb",
            "check",
            repo().join("kb/examples/screws").to_str().unwrap(),
        ],
    );
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let fixtures = repo().join("kb/fixtures/broken");
    let mut checked = 0;
    for entry in std::fs::read_dir(&fixtures).unwrap().flatten() {
        let out = run_cli(
            Path::new(BIN),
            &["kb", "check", entry.path().to_str().unwrap(), "--json"],
        );
        assert!(
            !out.status.success(),
            "{} must fail the check",
            entry.path().display()
        );
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let first = report["errors"][0].as_str().unwrap();
        // file:line: key: message
        let mut parts = first.splitn(3, ':');
        let file = parts.next().unwrap();
        let line: usize = parts
            .next()
            .unwrap()
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("no line number in `{first}`"));
        assert!(file.ends_with(".yaml"), "{first}");
        assert!(line > 0, "{first}");
        checked += 1;
    }
    assert!(
        checked >= 5,
        "expected a broken fixture per error kind, found {checked}"
    );
}
