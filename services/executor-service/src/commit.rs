//! Group commit of the job journal: every job record must be on disk before the
//! command (or answer) depending on it goes out, but one fsync can cover every record
//! queued meanwhile. A writer thread takes whatever has queued up, writes it as one
//! journal line (an array when there are several) and fsyncs once, then acknowledges
//! each waiter. Under load that turns N fsyncs into one; alone, a record costs one fsync
//! as before.
//!
//! A write that fails is answered with the error to every waiter of its batch (none of
//! their records is in the journal then, see `skillmesh_journal`). A failed record's plan
//! is kept and written with the job's next record, so a later record that leaves the plan
//! out never lands on disk without a plan before it.

use crate::job::JobRecord;
use serde::{Deserialize, Serialize};
use skillmesh_journal::Journal;
use std::collections::HashMap;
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

/// A record to write, whether its plan is kept for the job's next record should the
/// write fail, and who waits for it.
struct Waiter {
    rec: JobRecord,
    keep_plan: bool,
    ack: oneshot::Sender<Result<(), String>>,
}

/// When and how much the journal is compacted: it is rewritten to one record per job
/// (the latest, with its plan) at start and whenever it has grown past `min_bytes` and to
/// twice its size after the last compaction. Finished jobs beyond the newest
/// `keep_finished` are dropped then (they are history; running jobs are always kept).
#[derive(Clone, Copy, Debug)]
pub struct Compaction {
    pub min_bytes: u64,
    pub keep_finished: usize,
}

impl Default for Compaction {
    fn default() -> Self {
        Compaction {
            min_bytes: 64 << 20,
            keep_finished: 1000,
        }
    }
}

/// The latest record of every job, each carrying its plan (later records leave it out).
#[derive(Default)]
struct Latest {
    jobs: HashMap<uuid::Uuid, JobRecord>,
}

impl Latest {
    fn merge(&mut self, mut rec: JobRecord) {
        if rec.plan.is_none() {
            rec.plan = self.jobs.get_mut(&rec.job_id).and_then(|r| r.plan.take());
        }
        self.jobs.insert(rec.job_id, rec);
    }

    /// Forgets finished jobs beyond `keep_finished` and rewrites the journal to the rest.
    fn compact(&mut self, journal: &mut Journal, c: &Compaction) -> std::io::Result<()> {
        let mut finished: Vec<(u64, uuid::Uuid)> = self
            .jobs
            .values()
            .filter(|r| r.state.is_final())
            .map(|r| (r.finished_ms.unwrap_or(r.created_ms), r.job_id))
            .collect();
        finished.sort_unstable_by(|a, b| b.cmp(a));
        for (_, id) in finished.into_iter().skip(c.keep_finished) {
            self.jobs.remove(&id);
        }
        let mut lines: Vec<&JobRecord> = self.jobs.values().collect();
        lines.sort_by_key(|r| (r.created_ms, r.job_id));
        journal.rewrite(&lines)
    }
}

/// The journal behind its writer thread. Cheap to clone.
#[derive(Clone)]
pub struct GroupJournal {
    tx: mpsc::Sender<Waiter>,
    path: std::path::PathBuf,
}

impl GroupJournal {
    /// Starts the writer on `journal`, whose latest state of every job is `current`
    /// (each with its plan; the journal is rewritten to exactly that first, see
    /// [`Compaction`]).
    pub fn start(
        mut journal: Journal,
        current: Vec<JobRecord>,
        compaction: Compaction,
    ) -> std::io::Result<GroupJournal> {
        let mut latest = Latest::default();
        for r in current {
            latest.merge(r);
        }
        if let Err(e) = latest.compact(&mut journal, &compaction) {
            // The journal as it is still holds every job; it is compacted later.
            tracing::error!(
                journal = %journal.path().display(),
                "could not compact the executor journal at start (it is used as it is): {e}"
            );
        }
        let path = journal.path().to_path_buf();
        let (tx, rx) = mpsc::channel::<Waiter>();
        std::thread::Builder::new()
            .name("executor-journal".into())
            .spawn(move || writer(journal, latest, compaction, rx))?;
        Ok(GroupJournal { tx, path })
    }

    /// The journal's file.
    pub fn path(&self) -> &std::path::Path {
        &self.path
    }

    /// Queues a record; the returned future resolves once it is on disk, or with what
    /// went wrong (naming the journal). Queue while holding the job's lock (records of
    /// one job stay in order), await after.
    pub fn queue(&self, rec: JobRecord) -> impl std::future::Future<Output = Result<(), String>> {
        self.send(rec, true)
    }

    /// [`queue`](Self::queue) for the first record of a job that is dropped if it
    /// fails (a refused submit): nothing of it is kept.
    pub fn queue_first(
        &self,
        rec: JobRecord,
    ) -> impl std::future::Future<Output = Result<(), String>> {
        self.send(rec, false)
    }

    fn send(
        &self,
        rec: JobRecord,
        keep_plan: bool,
    ) -> impl std::future::Future<Output = Result<(), String>> {
        let (ack, done) = oneshot::channel();
        let sent = self.tx.send(Waiter {
            rec,
            keep_plan,
            ack,
        });
        let path = self.path.clone();
        async move {
            let stopped = || format!("the journal writer of {} stopped", path.display());
            if sent.is_err() {
                return Err(stopped());
            }
            done.await.unwrap_or_else(|_| Err(stopped()))
        }
    }
}

/// The writer thread: takes what has queued, writes it as one line, fsyncs once,
/// acknowledges; compacts when the journal has grown.
fn writer(
    mut journal: Journal,
    mut latest: Latest,
    compaction: Compaction,
    rx: mpsc::Receiver<Waiter>,
) {
    let mut compacted_at = journal.len_bytes().unwrap_or(0);
    // Plans of records that did not reach the disk, by job: the job's next record
    // carries them.
    let mut unwritten_plans: HashMap<uuid::Uuid, skillmesh_proto::planner::Plan> = HashMap::new();
    while let Ok(first) = rx.recv() {
        let mut batch = vec![first];
        while batch.len() < MAX_BATCH {
            match rx.try_recv() {
                Ok(w) => batch.push(w),
                Err(_) => break,
            }
        }
        for w in &mut batch {
            if w.rec.plan.is_none() {
                if let Some(p) = unwritten_plans.get(&w.rec.job_id) {
                    w.rec.plan = Some(p.clone());
                }
            }
        }
        let written = if batch.len() == 1 {
            journal.append(&batch[0].rec)
        } else {
            let recs: Vec<&JobRecord> = batch.iter().map(|w| &w.rec).collect();
            journal.append(&recs)
        };
        FSYNCS.fetch_add(1, Ordering::Relaxed);
        RECORDS.fetch_add(batch.len() as u64, Ordering::Relaxed);
        let result = written.map_err(|e| {
            format!(
                "could not write the job journal {}: {e}",
                journal.path().display()
            )
        });
        let ok = result.is_ok();
        if !ok {
            tracing::error!(records = batch.len(), "{}", result.as_ref().unwrap_err());
        }
        for w in batch {
            let _ = w.ack.send(result.clone());
            if ok {
                unwritten_plans.remove(&w.rec.job_id);
                latest.merge(w.rec);
            } else if let (true, Some(plan)) = (w.keep_plan, w.rec.plan) {
                unwritten_plans.insert(w.rec.job_id, plan);
            }
        }
        let size = journal.len_bytes().unwrap_or(0);
        if ok && size > compaction.min_bytes.max(compacted_at.saturating_mul(2)) {
            match latest.compact(&mut journal, &compaction) {
                Ok(()) => {
                    compacted_at = journal.len_bytes().unwrap_or(0);
                    tracing::info!(
                        from_bytes = size,
                        to_bytes = compacted_at,
                        jobs = latest.jobs.len(),
                        "executor journal compacted"
                    );
                }
                Err(e) => {
                    // Not again before it has grown as much once more.
                    compacted_at = size;
                    tracing::error!(
                        "compacting the executor journal failed (it keeps growing): {e}"
                    )
                }
            }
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
        let g = GroupJournal::start(j, vec![], Compaction::default()).unwrap();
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

    fn record(job: uuid::Uuid, seq: u64, state: &str, with_plan: bool) -> JobRecord {
        let plan = with_plan.then(|| {
            serde_json::json!({
                "plan_id": job, "call": {"task": "t", "args": {}}, "args": {}, "graph": null,
                "kb_revision": 0, "itax": "", "actions": [], "requirements": [],
                "candidates": [], "rejected": [], "explanation": [],
                "combinations_considered": 0, "planning_ms": 0.0,
                "chosen": {"combination": "c", "robots": [], "assignment": {}, "bindings": {},
                           "cost": {"total": 0.0, "robots": []}}
            })
        });
        serde_json::from_value(serde_json::json!({
            "job_id": job, "plan": plan, "run": {}, "in_flight": [], "state": state,
            "replans": 0, "excluded": [], "seq": seq, "nodes": {}, "created_ms": seq,
            "finished_ms": if state == "succeeded" { Some(seq) } else { None }
        }))
        .unwrap()
    }

    #[tokio::test(flavor = "multi_thread")]
    async fn compaction_keeps_each_jobs_latest_record_with_its_plan_and_the_newest_finished() {
        let dir = std::env::temp_dir().join(format!("exec-compact-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (j, _) = Journal::open::<JournalLine>(&dir, "j").unwrap();
        let c = Compaction {
            min_bytes: 1,
            keep_finished: 2,
        };
        let g = GroupJournal::start(j, vec![], c).unwrap();
        let running = uuid::Uuid::new_v4();
        let done: Vec<uuid::Uuid> = (0..4).map(|_| uuid::Uuid::new_v4()).collect();
        g.queue(record(running, 1, "running", true)).await.unwrap();
        for (i, id) in done.iter().enumerate() {
            let i = i as u64 * 10;
            g.queue(record(*id, 10 + i, "running", true)).await.unwrap();
            for seq in 11..15 {
                g.queue(record(*id, seq + i, "running", false))
                    .await
                    .unwrap();
            }
            g.queue(record(*id, 15 + i, "succeeded", false))
                .await
                .unwrap();
        }
        g.queue(record(running, 99, "running", false))
            .await
            .unwrap();
        drop(g);
        let read = || {
            let (j, rec) = Journal::open::<JournalLine>(&dir, "j").unwrap();
            let records: Vec<JobRecord> = rec
                .entries
                .into_iter()
                .flat_map(JournalLine::into_records)
                .collect();
            let n = records.len();
            let mut latest: HashMap<uuid::Uuid, JobRecord> = HashMap::new();
            for r in records {
                let plan = latest.get_mut(&r.job_id).and_then(|p| p.plan.take());
                let mut r = r;
                r.plan = r.plan.or(plan);
                latest.insert(r.job_id, r);
            }
            (j, n, latest)
        };
        // Compacted while running: far fewer lines than the 26 written, and every job
        // still there reads back at its latest record, with its plan.
        let (j, lines, latest) = read();
        assert!(lines < 20, "{lines} records after compaction");
        assert_eq!(latest[&running].seq, 99);
        assert_eq!(latest[&done[3]].seq, 45);
        assert!(latest.values().all(|r| r.plan.is_some()));
        // At start (what the executor does after recovery): exactly one record per job
        // kept, the running one and the two newest finished.
        let g = GroupJournal::start(j, latest.into_values().collect(), c).unwrap();
        drop(g);
        let (_, lines, latest) = read();
        assert_eq!(lines, 3);
        let mut ids: Vec<&uuid::Uuid> = latest.keys().collect();
        ids.sort();
        let mut want = vec![&running, &done[2], &done[3]];
        want.sort();
        assert_eq!(ids, want);
        assert!(latest.values().all(|r| r.plan.is_some()));
    }

    #[tokio::test(flavor = "multi_thread")]
    async fn a_failed_records_plan_goes_with_the_jobs_next_record() {
        use skillmesh_journal::faults::{self, Fault};
        let dir = std::env::temp_dir().join(format!("exec-unwritten-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (j, _) = Journal::open::<JournalLine>(&dir, "j").unwrap();
        let g = GroupJournal::start(j, vec![], Compaction::default()).unwrap();
        let job = uuid::Uuid::new_v4();
        g.queue(record(job, 1, "running", true)).await.unwrap();
        let full = faults::inject(&dir, Fault::DiskFull);
        // A re-plan's record (with the new plan) fails; so does a refused new job's.
        let err = g.queue(record(job, 2, "running", true)).await.unwrap_err();
        assert!(
            err.contains("j.jsonl") && err.contains("No space left"),
            "{err}"
        );
        let refused = uuid::Uuid::new_v4();
        assert!(g
            .queue_first(record(refused, 1, "running", true))
            .await
            .is_err());
        drop(full);
        // The next record leaves the plan out (it went with the failed one) ...
        g.queue(record(job, 3, "running", false)).await.unwrap();
        drop(g);
        let (_, rec) = Journal::open::<JournalLine>(&dir, "j").unwrap();
        let records: Vec<JobRecord> = rec
            .entries
            .into_iter()
            .flat_map(JournalLine::into_records)
            .collect();
        // ... but carries it on disk; nothing of the refused job is there.
        assert_eq!(
            records
                .iter()
                .map(|r| (r.seq, r.plan.is_some()))
                .collect::<Vec<_>>(),
            vec![(1, true), (3, true)]
        );
        assert!(records.iter().all(|r| r.job_id == job));
        // A start whose compaction fails uses the journal as it is.
        let (j, _) = Journal::open::<JournalLine>(&dir, "j").unwrap();
        let full = faults::inject(&dir, Fault::DiskFull);
        let g = GroupJournal::start(j, records, Compaction::default()).unwrap();
        drop(full);
        g.queue(record(job, 4, "running", false)).await.unwrap();
    }
}
