//! The KB service on a full disk, in-process on real Zenoh sessions (loopback router):
//! while its journal cannot be written, updates are refused with a structured error
//! naming the journal, and change nothing; the service keeps answering; once the disk
//! has room again updates are accepted, and after a restart exactly the acknowledged
//! changes are there.

use serde_json::json;
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_journal::faults::{self, Fault};
use skillmesh_kb_service::KbServiceConfig;
use skillmesh_proto::kb::{Change, ChangeSet, InstanceView, KbEvent};
use skillmesh_proto::service::UpdateReply;
use skillmesh_proto::{keys, Empty, ErrorCode};
use std::path::Path;
use std::time::Duration;
use tokio::sync::watch;

const WAIT: Duration = Duration::from_secs(20);
const HOUSING: &str = "edelgold_b_minus";

fn move_to(place: &str) -> ChangeSet {
    ChangeSet {
        expected_revision: None,
        changes: vec![Change::SetProperty {
            id: HOUSING.into(),
            property: "location".into(),
            value: json!(place),
        }],
    }
}

async fn location(bus: &Bus) -> (serde_json::Value, u64) {
    let v: InstanceView = bus
        .query(&keys::kb_instance(HOUSING), &Empty {}, WAIT)
        .await
        .unwrap();
    let p = v.properties.iter().find(|p| p.name == "location").unwrap();
    (p.value.clone(), v.revision)
}

/// A KB service on its own session until the returned sender is told to stop.
async fn start(
    ep: &str,
    state_dir: &Path,
) -> (
    watch::Sender<bool>,
    tokio::task::JoinHandle<anyhow::Result<()>>,
) {
    let cfg = KbServiceConfig {
        kb_dir: Path::new(env!("CARGO_MANIFEST_DIR")).join("../../kb/mrk40"),
        state_dir: state_dir.to_path_buf(),
    };
    let bus = Bus::open(&BusConfig::client(ep)).await.unwrap();
    let (stop, mut stopped) = watch::channel(false);
    let task = tokio::spawn(async move {
        let r = skillmesh_kb_service::run(cfg, bus.clone(), async move {
            let _ = stopped.wait_for(|s| *s).await;
        })
        .await;
        bus.close().await;
        r
    });
    (stop, task)
}

async fn stop(
    s: (
        watch::Sender<bool>,
        tokio::task::JoinHandle<anyhow::Result<()>>,
    ),
) {
    let _ = s.0.send(true);
    tokio::time::timeout(Duration::from_secs(10), s.1)
        .await
        .expect("the KB service stops")
        .unwrap()
        .unwrap();
}

#[tokio::test(flavor = "multi_thread")]
async fn updates_are_refused_while_the_journal_cannot_be_written_and_accepted_after() {
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let dir = std::env::temp_dir().join(format!("kb-full-disk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let kb = start(&ep, &dir).await;
    let bus = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    bus.wait_alive(&keys::service_alive("kb", "*"), Duration::from_secs(30))
        .await
        .unwrap();
    let events = bus.subscribe::<KbEvent>(keys::KB_EVENTS).await.unwrap();

    let r: UpdateReply = bus
        .query(keys::KB_UPDATE, &move_to("yumi_cell"), WAIT)
        .await
        .unwrap();
    let acked = r.revision;
    assert_eq!(location(&bus).await, (json!("yumi_cell"), acked));

    for fault in [Fault::DiskFull, Fault::SyncFails, Fault::Broken] {
        let injected = faults::inject(&dir, fault);
        let err = bus
            .query::<_, UpdateReply>(keys::KB_UPDATE, &move_to("kuka_cell"), WAIT)
            .await
            .expect_err("refused while the journal cannot be written");
        let reply = err.remote().unwrap_or_else(|| panic!("{fault:?}: {err}"));
        assert_eq!(reply.code, ErrorCode::Internal, "{fault:?}: {reply}");
        assert!(
            reply.message.contains("kb-journal.jsonl")
                && reply.message.contains("not applied")
                && reply
                    .details
                    .iter()
                    .any(|d| d.contains(&*dir.to_string_lossy())),
            "{fault:?}: {reply:?}"
        );
        if fault == Fault::DiskFull {
            assert!(reply.message.contains("No space left"), "{reply}");
        }
        // Nothing changed, and the service still answers.
        assert_eq!(
            location(&bus).await,
            (json!("yumi_cell"), acked),
            "{fault:?}"
        );
        drop(injected);
    }

    // Room again: accepted.
    let r: UpdateReply = bus
        .query(keys::KB_UPDATE, &move_to("workbench"), WAIT)
        .await
        .unwrap();
    assert_eq!(
        r.revision,
        acked + 1,
        "the refused updates took no revision"
    );
    assert_eq!(location(&bus).await, (json!("workbench"), acked + 1));
    // Only acknowledged change sets were published.
    let mut published = vec![];
    while let Ok(Some(ev)) = tokio::time::timeout(Duration::from_millis(500), events.recv()).await {
        published.push(ev.msg.unwrap().revision);
    }
    assert_eq!(published, vec![acked, acked + 1]);

    // After a restart exactly the acknowledged changes are there.
    stop(kb).await;
    let journal = std::fs::read_to_string(dir.join("kb-journal.jsonl")).unwrap();
    assert_eq!(journal.lines().count(), 2, "{journal}");
    assert!(!journal.contains("kuka_cell"), "{journal}");
    let kb = start(&ep, &dir).await;
    bus.wait_alive(&keys::service_alive("kb", "*"), Duration::from_secs(30))
        .await
        .unwrap();
    assert_eq!(location(&bus).await, (json!("workbench"), acked + 1));
    stop(kb).await;

    bus.close().await;
    router.close().await;
    let _ = std::fs::remove_dir_all(&dir);
}
