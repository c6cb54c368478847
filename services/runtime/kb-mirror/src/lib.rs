//! How services other than the KB read the knowledge base: a local mirror built from
//! `skillmesh/kb/snapshot` and kept current from `skillmesh/kb/events`, plus writes
//! through `skillmesh/kb/update`. Reads are local (planning simulates thousands of
//! steps), writes always go to the KB service, which stays the only owner.

use skillmesh_bus::{Bus, BusError};
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::kb::{ChangeSet, KbEvent, KbSnapshot};
use skillmesh_proto::service::UpdateReply;
use skillmesh_proto::{keys, Empty};
use std::sync::{Arc, RwLock};
use std::time::Duration;
use tokio::sync::watch;

/// A KB mirror. Cheap to clone; all clones share one mirror.
#[derive(Clone)]
pub struct KbMirror {
    bus: Bus,
    kb: Arc<RwLock<Arc<KnowledgeBase>>>,
    revision: watch::Receiver<u64>,
    _task: Arc<tokio::task::JoinHandle<()>>,
}

impl KbMirror {
    /// Fetches a snapshot (waiting up to `deadline` for the KB service) and follows events.
    pub async fn connect(bus: &Bus, deadline: Duration) -> Result<KbMirror, BusError> {
        // Subscribe first so no event between snapshot and subscription is lost.
        let events = bus.subscribe::<KbEvent>(keys::KB_EVENTS).await?;
        let snapshot: KbSnapshot = bus.query(keys::KB_SNAPSHOT, &Empty {}, deadline).await?;
        let kb = KnowledgeBase::from_snapshot(&snapshot).map_err(|e| BusError::Decode {
            key: keys::KB_SNAPSHOT.into(),
            message: format!("{} problems, first: {}", e.len(), e[0]),
        })?;
        let (tx, rx) = watch::channel(kb.revision());
        let shared = Arc::new(RwLock::new(Arc::new(kb)));
        let task = tokio::spawn(follow(bus.clone(), shared.clone(), events, tx));
        Ok(KbMirror {
            bus: bus.clone(),
            kb: shared,
            revision: rx,
            _task: Arc::new(task),
        })
    }

    /// The current KB (an immutable snapshot; take it once per decision).
    pub fn current(&self) -> Arc<KnowledgeBase> {
        self.kb.read().unwrap().clone()
    }

    pub fn revision(&self) -> u64 {
        *self.revision.borrow()
    }

    /// Waits until the mirror has seen at least `revision` (e.g. after our own update).
    pub async fn wait_for(&self, revision: u64, deadline: Duration) -> bool {
        let mut rx = self.revision.clone();
        tokio::time::timeout(deadline, async {
            loop {
                if *rx.borrow_and_update() >= revision {
                    return;
                }
                if rx.changed().await.is_err() {
                    return;
                }
            }
        })
        .await
        .is_ok()
    }

    /// Sends a change set to the KB service; returns the revision once the mirror has it.
    pub async fn update(&self, changes: ChangeSet) -> Result<u64, BusError> {
        let reply: UpdateReply = self
            .bus
            .query(keys::KB_UPDATE, &changes, Duration::from_secs(5))
            .await?;
        if !self.wait_for(reply.revision, Duration::from_secs(2)).await {
            self.resync().await?;
        }
        Ok(reply.revision)
    }

    /// Replaces the mirror with a fresh snapshot (after a missed event).
    pub async fn resync(&self) -> Result<(), BusError> {
        resync(&self.bus, &self.kb).await
    }
}

async fn resync(bus: &Bus, shared: &RwLock<Arc<KnowledgeBase>>) -> Result<(), BusError> {
    let snapshot: KbSnapshot = bus
        .query(keys::KB_SNAPSHOT, &Empty {}, Duration::from_secs(5))
        .await?;
    match KnowledgeBase::from_snapshot(&snapshot) {
        Ok(kb) => {
            *shared.write().unwrap() = Arc::new(kb);
            Ok(())
        }
        Err(e) => Err(BusError::Decode {
            key: keys::KB_SNAPSHOT.into(),
            message: e[0].to_string(),
        }),
    }
}

async fn follow(
    bus: Bus,
    shared: Arc<RwLock<Arc<KnowledgeBase>>>,
    events: skillmesh_bus::Subscription<KbEvent>,
    tx: watch::Sender<u64>,
) {
    while let Some(first) = events.recv().await {
        // Take the whole burst that has arrived (a job's effects come in quick
        // succession) and apply it as one change set: one copy and one re-index.
        let mut burst = vec![first];
        while burst.len() < MAX_BURST {
            match events.try_recv() {
                Some(more) => burst.push(more),
                None => break,
            }
        }
        let current = shared.read().unwrap().clone();
        let mut changes = Vec::new();
        let mut revision = current.revision();
        let mut in_step = true;
        for event in burst.into_iter().filter_map(|i| i.msg.ok()) {
            if event.revision <= revision {
                continue; // already seen (e.g. in the snapshot)
            }
            if event.revision != revision + 1 {
                in_step = false;
                break;
            }
            changes.extend(event.changes);
            revision = event.revision;
        }
        if in_step && revision == current.revision() {
            continue;
        }
        let applied = in_step && {
            let set = ChangeSet {
                expected_revision: None,
                changes,
            };
            match current.applied_through(&set, revision) {
                Ok(next) => {
                    *shared.write().unwrap() = Arc::new(next);
                    true
                }
                Err(_) => false,
            }
        };
        if !applied {
            tracing::info!(revision, "kb mirror out of step; fetching a snapshot");
            if let Err(e) = resync(&bus, &shared).await {
                tracing::warn!("kb mirror resync failed: {e}");
            }
        }
        let rev = shared.read().unwrap().revision();
        let _ = tx.send(rev);
    }
}

/// Most events a mirror applies at once.
const MAX_BURST: usize = 256;
