//! The session's jobs as the dialogue follows them (thesis §5.2.6): for status questions,
//! cancel, and telling the end of a job.

use serde_json::Value;
use skillmesh_proto::executor::JobState;
use std::collections::BTreeMap;
use uuid::Uuid;

/// What the session knows about one of its jobs.
#[derive(Clone, Debug, PartialEq)]
pub struct JobInfo {
    pub job_id: Uuid,
    pub task: String,
    pub args: BTreeMap<String, Value>,
    /// The call in words, in the session language ("bring the EdelGold B- to you").
    pub phrase: String,
    pub state: JobState,
    /// Robot and skill of the node running now.
    pub current: Option<(String, String)>,
    /// Highest event sequence number seen (events at or below it are repeats).
    pub last_seq: Option<u64>,
    /// Plan ticket, to find the session's study attachment of this job.
    pub ticket: Option<u64>,
}

impl JobInfo {
    pub fn is_active(&self) -> bool {
        !self.state.is_final()
    }
}

/// Jobs in the order they were started.
#[derive(Clone, Debug, Default)]
pub struct JobTracker {
    jobs: Vec<JobInfo>,
}

impl JobTracker {
    pub fn get_mut(&mut self, id: Uuid) -> Option<&mut JobInfo> {
        self.jobs.iter_mut().find(|j| j.job_id == id)
    }

    pub fn get(&self, id: Uuid) -> Option<&JobInfo> {
        self.jobs.iter().find(|j| j.job_id == id)
    }

    pub fn insert(&mut self, job: JobInfo) {
        self.jobs.retain(|j| j.job_id != job.job_id);
        self.jobs.push(job);
    }

    /// Jobs not yet finished, oldest first.
    pub fn active(&self) -> impl Iterator<Item = &JobInfo> {
        self.jobs.iter().filter(|j| j.is_active())
    }

    pub fn latest_active(&self) -> Option<&JobInfo> {
        self.jobs.iter().rev().find(|j| j.is_active())
    }

    pub fn all(&self) -> &[JobInfo] {
        &self.jobs
    }
}
