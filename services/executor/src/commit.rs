//! Group commit of the job journal: every job record must be on disk before the
//! command (or answer) depending on it goes out, but one fsync can cover every record
//! queued meanwhile. A writer thread takes whatever has queued up, writes it as one
//! journal line (an array when there are several) and fsyncs once, then acknowledges
//! each waiter. Under load that turns N fsyncs into one; alone, a record costs one fsync
//! as before.

use crate::job::JobRecord;
use serde::{Deserialize, Serialize};
use skillmesh_journal::Journal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use tokio::sync::oneshot;

/// One journal line: a single record, or several committed with one fsync.
#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
pub enum JournalLine {
    Batch(Vec<JobRecord>),
    One(Box<JobRecord>),
}

impl JournalLine {
    pub fn into_records(self) -> Vec<JobRecord> {
        match self {
            JournalLine::Batch(v) => v,
            JournalLine::One(r) => vec![*r],
        }
    }
}

/// Most records one line holds (keeps lines and recovery reads bounded).
const MAX_BATCH: usize = 512;

static FSYNCS: AtomicU64 = AtomicU64::new(0);
static RECORDS: AtomicU64 = AtomicU64::new(0);

/// (fsyncs, records) committed by every group journal of this process, for benchmarks.
pub fn journal_stats() -> (u64, u64) {
    (
        FSYNCS.load(Ordering::Relaxed),
        RECORDS.load(Ordering::Relaxed),
    )
}

type Waiter = (JobRecord, oneshot::Sender<Result<(), String>>);

/// The journal behind its writer thread. Cheap to clone.
#[derive(Clone)]
pub struct GroupJournal {
    tx: mpsc::Sender<Waiter>,
}

impl GroupJournal {
    pub fn start(mut journal: Journal) -> GroupJournal {
        let (tx, rx) = mpsc::channel::<Waiter>();
        std::thread::Builder::new()
            .name("executor-journal".into())
            .spawn(move || {
                while let Ok(first) = rx.recv() {
                    let mut batch = vec![first];
                    while batch.len() < MAX_BATCH {
                        match rx.try_recv() {
                            Ok(w) => batch.push(w),
                            Err(_) => break,
                        }
                    }
                    let written = if batch.len() == 1 {
                        journal.append(&batch[0].0)
                    } else {
                        let recs: Vec<&JobRecord> = batch.iter().map(|(r, _)| r).collect();
                        journal.append(&recs)
                    };
                    FSYNCS.fetch_add(1, Ordering::Relaxed);
                    RECORDS.fetch_add(batch.len() as u64, Ordering::Relaxed);
                    let result = written.map_err(|e| e.to_string());
                    for (_, ack) in batch {
                        let _ = ack.send(result.clone());
                    }
                }
            })
            .expect("spawn the journal writer");
        GroupJournal { tx }
    }

    /// Queues a record; the returned future resolves once it is on disk. Queue while
    /// holding the job's lock (records of one job stay in order), await after.
    pub fn queue(&self, rec: JobRecord) -> impl std::future::Future<Output = Result<(), String>> {
        let (ack, done) = oneshot::channel();
        let sent = self.tx.send((rec, ack));
        async move {
            if sent.is_err() {
                return Err("the journal writer stopped".to_string());
            }
            done.await
                .unwrap_or_else(|_| Err("the journal writer stopped".into()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_and_batched_lines_read_back_in_order() {
        let rec = |seq| -> JobRecord {
            serde_json::from_value(serde_json::json!({
                "job_id": uuid::Uuid::nil(), "run": {}, "in_flight": [], "state": "running",
                "replans": 0, "excluded": [], "seq": seq, "nodes": {}, "created_ms": 1
            }))
            .unwrap()
        };
        let one = serde_json::to_string(&rec(1)).unwrap();
        let many = serde_json::to_string(&vec![rec(2), rec(3)]).unwrap();
        let seqs: Vec<u64> = [one, many]
            .iter()
            .flat_map(|l| {
                serde_json::from_str::<JournalLine>(l)
                    .unwrap()
                    .into_records()
            })
            .map(|r| r.seq)
            .collect();
        assert_eq!(seqs, vec![1, 2, 3]);
    }

    #[tokio::test(flavor = "multi_thread")]
    async fn concurrent_records_share_fsyncs_and_all_reach_the_disk() {
        let dir = std::env::temp_dir().join(format!("exec-commit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (j, _) = Journal::open::<JournalLine>(&dir, "j").unwrap();
        let g = GroupJournal::start(j);
        let mut waits = Vec::new();
        for seq in 0..200u64 {
            let r: JobRecord = serde_json::from_value(serde_json::json!({
                "job_id": uuid::Uuid::new_v4(), "run": {}, "in_flight": [], "state": "running",
                "replans": 0, "excluded": [], "seq": seq, "nodes": {}, "created_ms": 1
            }))
            .unwrap();
            waits.push(g.queue(r));
        }
        for w in waits {
            w.await.unwrap();
        }
        let (_, rec) = Journal::open::<JournalLine>(&dir, "j").unwrap();
        let lines = rec.entries.len();
        let seqs: Vec<u64> = rec
            .entries
            .into_iter()
            .flat_map(JournalLine::into_records)
            .map(|r| r.seq)
            .collect();
        assert_eq!(seqs, (0..200).collect::<Vec<_>>());
        assert!(lines < 200, "200 queued records took {lines} fsyncs");
    }
}
