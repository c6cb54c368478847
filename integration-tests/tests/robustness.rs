//! Bad input on the bus: malformed, truncated, oversized, wrongly typed and too-new
//! payloads to every queryable and subscribed key. Every service answers with a
//! structured error (or ignores a bad sample with a logged reason) and keeps serving.

use skillmesh_integration_tests::*;
use skillmesh_proto::{ErrorCode, ErrorReply};
use std::path::Path;
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

/// Sends a raw payload as a query and returns the structured error it got.
async fn raw_error(
    bus: &skillmesh_bus::Bus,
    key: &str,
    payload: Vec<u8>,
) -> Result<ErrorReply, String> {
    let replies = bus
        .session()
        .get(key)
        .payload(payload)
        .timeout(Duration::from_secs(10))
        .await
        .map_err(|e| e.to_string())?;
    let reply = replies
        .recv_async()
        .await
        .map_err(|_| format!("{key}: no reply at all (silence)"))?;
    match reply.result() {
        Ok(sample) => Err(format!(
            "{key}: accepted garbage: {}",
            String::from_utf8_lossy(&sample.payload().to_bytes())
        )),
        Err(e) => skillmesh_bus::decode::<ErrorReply>(&e.payload().to_bytes())
            .map_err(|d| format!("{key}: error reply is not an ErrorReply: {}", d.message)),
    }
}

fn pids(mesh: &Mesh) -> Vec<(String, u64)> {
    let status = mesh.cli_json(&["status", "--json"]);
    let mut out: Vec<(String, u64)> = status["services"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["name"].as_str().unwrap().to_string(),
                s["pid"].as_u64().unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[tokio::test(flavor = "multi_thread")]
async fn every_queryable_answers_bad_input_with_a_structured_error_and_keeps_serving() {
    let mesh = Mesh::start(Path::new(BIN), "robustness", "mrk40", 50.0);
    let bus = mesh.bus().await;
    let before = pids(&mesh);
    for core in ["kb", "nlu", "dialogue", "planner", "executor"] {
        assert!(
            before.iter().any(|(n, _)| n == core),
            "{core} runs: {before:?}"
        );
    }

    let queryables = [
        "skillmesh/kb/snapshot",
        "skillmesh/kb/query",
        "skillmesh/kb/update",
        "skillmesh/kb/reload",
        "skillmesh/kb/instance/edelgold_b_minus",
        "skillmesh/kb/concept/Housing",
        "skillmesh/nlu/parse",
        "skillmesh/nlu/export/rasa",
        "skillmesh/planner/plan",
        "skillmesh/executor/submit",
        "skillmesh/executor/jobs",
        "skillmesh/executor/control",
        "skillmesh/executor/queue",
        "skillmesh/robot/yumi_1/check",
        "skillmesh/robot/yumi_1/estimate",
        "skillmesh/robot/yumi_1/assess",
        "skillmesh/robot/yumi_1/cancel",
        "skillmesh/robot/yumi_1/command",
        "skillmesh/robot/yumi_1/state",
        "skillmesh/robot/yumi_1/inject",
        "skillmesh/robot/yumi_1/log",
    ];
    // The voice service runs where the recognizer is installed.
    let voice = before.iter().any(|(n, _)| n == "voice");
    let queryables: Vec<&str> = queryables
        .into_iter()
        .chain(voice.then_some("skillmesh/voice/recognize"))
        .collect();
    // The voice service runs where the recognizer is installed.
    let voice = before.iter().any(|(n, _)| n == "voice");
    let queryables: Vec<&str> = queryables
        .into_iter()
        .chain(voice.then_some("skillmesh/voice/recognize"))
        .collect();
    let oversized = format!("{{\"text\": \"{}\"}}", "x".repeat(5 * 1024 * 1024)).into_bytes();
    let cases: Vec<(&str, Vec<u8>, &[ErrorCode])> = vec![
        ("malformed", b"{not json".to_vec(), &[ErrorCode::BadRequest]),
        (
            "truncated",
            br#"{"call": {"task": "bring_obj"#.to_vec(),
            &[ErrorCode::BadRequest],
        ),
        ("oversized", oversized, &[ErrorCode::BadRequest]),
        (
            "too new",
            br#"{"v": 99}"#.to_vec(),
            &[ErrorCode::UnsupportedVersion],
        ),
    ];
    let mut failures = Vec::new();
    for key in queryables {
        for (what, payload, codes) in &cases {
            match raw_error(&bus, key, payload.clone()).await {
                Ok(e) if codes.contains(&e.code) => {}
                Ok(e) => failures.push(format!(
                    "{key} ({what}): unexpected {:?}: {}",
                    e.code, e.message
                )),
                Err(m) => failures.push(format!("{what}: {m}")),
            }
        }
    }
    // Wrongly typed fields are named.
    for (key, body) in [
        ("skillmesh/kb/update", r#"{"changes": "none"}"#),
        ("skillmesh/nlu/parse", r#"{"text": 42}"#),
        ("skillmesh/planner/plan", r#"{"call": {"task": 7}}"#),
        (
            "skillmesh/executor/control",
            r#"{"job_id": "not-a-uuid", "action": "cancel"}"#,
        ),
        (
            "skillmesh/robot/yumi_1/command",
            r#"{"command_id": 1, "robot": "yumi_1"}"#,
        ),
    ] {
        match raw_error(&bus, key, body.as_bytes().to_vec()).await {
            Ok(e) if e.code == ErrorCode::BadRequest => {}
            Ok(e) => failures.push(format!("{key} (wrong type): {:?} {}", e.code, e.message)),
            Err(m) => failures.push(format!("wrong type: {m}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));

    // Garbage on the keys services subscribe to is ignored.
    for key in [
        "skillmesh/dialogue/robustness/user",
        "skillmesh/kb/events",
        "skillmesh/robot/yumi_1/outcome",
        "skillmesh/executor/events/00000000-0000-0000-0000-000000000000",
        "skillmesh/nlu/model",
    ] {
        for payload in [
            &b"{not json"[..],
            br#"{"v": 99}"#,
            br#"{"text": 1, "revision": "x"}"#,
        ] {
            bus.session().put(key, payload.to_vec()).await.unwrap();
        }
    }
    tokio::time::sleep(Duration::from_millis(500)).await;

    // Still serving, nothing restarted, and real work still gets done.
    assert_eq!(pids(&mesh), before, "no service crashed or restarted");
    let out = mesh.cli(&["run", "bring_object(object=edelgold_b_minus)", "--json"]);
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    bus.close().await;
}

fn pid_of(mesh: &Mesh, service: &str) -> Option<u64> {
    pids(mesh)
        .into_iter()
        .find(|(n, _)| n == service)
        .map(|(_, p)| p)
}

#[test]
fn killing_each_service_mid_job_is_survived_the_supervisor_restarts_it_and_the_job_ends() {
    // Slow enough that every job is still running when its service is killed.
    let mesh = Mesh::start(Path::new(BIN), "kill-each", "mrk40", 4.0);
    let objects = [
        "edelgold_b_minus",
        "edelgold_a_plus",
        "berger_classic",
        "precise_clock_b2",
        "crystalclear_40mm",
    ];
    for (service, object) in ["kb", "nlu", "dialogue", "planner", "executor"]
        .into_iter()
        .zip(objects)
    {
        let old = pid_of(&mesh, service).unwrap_or_else(|| panic!("{service} is not running"));
        let (bin, ep) = (mesh.bin.clone(), mesh.endpoint.clone());
        let call = format!("bring_object(object={object})");
        let job =
            std::thread::spawn(move || run_cli(&bin, &["run", &call, "--json", "--connect", &ep]));
        std::thread::sleep(Duration::from_millis(1500));
        let _ = std::process::Command::new("kill")
            .args(["-9", &old.to_string()])
            .status();
        // The supervisor brings it back.
        let start = std::time::Instant::now();
        let restarted = loop {
            if let Some(p) = pid_of(&mesh, service) {
                if p != old {
                    break p;
                }
            }
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "{service} was not restarted"
            );
            std::thread::sleep(Duration::from_millis(200));
        };
        assert_ne!(restarted, old);
        let launcher = mesh.log("launcher");
        assert!(
            launcher
                .lines()
                .any(|l| l.contains("restarting") && l.contains(service)),
            "the restart of {service} is logged by the supervisor:\n{launcher}"
        );
        let out = job.join().unwrap();
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        assert!(
            out.status.success(),
            "job through a {service} crash: {text}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(
            mesh.kb_location(object),
            "workbench",
            "{object} arrived (KB kept the acknowledged effects through a {service} crash)"
        );
    }
}
