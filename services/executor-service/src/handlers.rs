//! One handler per executor bus key (`skillmesh/executor/…`), each given the running
//! executor: `submit`, `job/{id}`, `jobs`, `control`, `queue`, and the presence info.

use crate::job::Job;
use crate::service::Exec;
use skillmesh_bus::QueryCtx;
use skillmesh_proto::executor::{
    ControlAction, JobControl, JobList, JobState, JobView, NodeState, QueueReply, SubmitReply,
    SubmitRequest,
};
use skillmesh_proto::{Empty, ErrorCode, ErrorReply};
use std::sync::{Arc, Mutex};
use uuid::Uuid;

/// `executor/submit`: journals the plan as a new job, then answers with its id. A job
/// that cannot be journaled is dropped (nothing of it was sent) and the submit refused.
pub(crate) async fn submit(
    e: Arc<Exec>,
    _ctx: QueryCtx,
    req: SubmitRequest,
) -> Result<SubmitReply, ErrorReply> {
    let t = std::time::Instant::now();
    let mut job = Job::new_with(req.plan, &e.graphs)
        .map_err(|m| ErrorReply::invalid(format!("plan refused: {m}")).with_field("plan"))?;
    let built = t.elapsed();
    e.prime(&mut job);
    let primed = t.elapsed();
    // Answer only once the job is on disk.
    if let Err(problem) = e.journal.queue_first(job.record()).await {
        tracing::error!(plan = %job.plan.plan_id, "submit refused: {problem}");
        return Err(ErrorReply::internal(format!(
            "job not accepted: {problem}; nothing was started or acknowledged, submit again once the journal can be written"
        ))
        .with_details(vec![
            format!("journal: {}", e.journal.path().display()),
            problem,
        ]));
    }
    let persisted = t.elapsed();
    let id = e.start(job);
    tracing::debug!(job = %id, build_us = built.as_micros() as u64, prime_us = (primed - built).as_micros() as u64, persist_us = (persisted - primed).as_micros() as u64, "timing: submit");
    Ok(SubmitReply { job_id: id })
}

/// `executor/job/{id}`: one job's view.
pub(crate) async fn job(e: Arc<Exec>, ctx: QueryCtx, _req: Empty) -> Result<JobView, ErrorReply> {
    let id: Uuid = ctx
        .last_chunk()
        .parse()
        .map_err(|_| ErrorReply::bad_request(format!("`{}` is not a job id", ctx.last_chunk())))?;
    e.view(&id)
        .ok_or_else(|| ErrorReply::not_found(format!("no job {id}")))
}

/// `executor/jobs`: every job in memory, oldest first.
pub(crate) async fn jobs(e: Arc<Exec>, _ctx: QueryCtx, _req: Empty) -> Result<JobList, ErrorReply> {
    let mut jobs: Vec<JobView> = e
        .jobs
        .lock()
        .unwrap()
        .values()
        .map(|h| h.job.lock().unwrap().view())
        .collect();
    jobs.sort_by_key(|j| j.created_ms);
    Ok(JobList { jobs })
}

/// `executor/control`: pause, resume or cancel a job. A change that cannot be
/// journaled holds in this process (a cancelled job's robots are stopped regardless) but
/// is answered with an error: it is not acknowledged.
pub(crate) async fn control(
    e: Arc<Exec>,
    _ctx: QueryCtx,
    c: JobControl,
) -> Result<JobView, ErrorReply> {
    let (job, wake) = {
        let jobs = e.jobs.lock().unwrap();
        let h = jobs
            .get(&c.job_id)
            .ok_or_else(|| ErrorReply::not_found(format!("no job {}", c.job_id)))?;
        (h.job.clone(), h.wake.clone())
    };
    let state = { job.lock().unwrap().state };
    if state.is_final() {
        return Err(ErrorReply::new(
            ErrorCode::Conflict,
            format!("job {} already ended ({state:?})", c.job_id),
        ));
    }
    let journaled = match c.action {
        ControlAction::Pause => {
            job.lock().unwrap().paused = true;
            let saved = e.try_set_state(&job, JobState::Paused, None).await;
            // Fig. 105: nodes not started yet show as paused.
            e.mark_waiting(&job, NodeState::Waiting, NodeState::Paused)
                .await;
            saved
        }
        ControlAction::Resume => {
            let was_paused = std::mem::replace(&mut job.lock().unwrap().paused, false);
            // Resuming a job that is not paused changes nothing (it may be re-planning).
            if was_paused {
                e.mark_waiting(&job, NodeState::Paused, NodeState::Waiting)
                    .await;
                e.try_set_state(&job, JobState::Running, None).await
            } else {
                Ok(())
            }
        }
        ControlAction::Cancel => {
            let saved = e
                .try_set_state(
                    &job,
                    JobState::Cancelled,
                    Some("cancelled by request".into()),
                )
                .await;
            // Robots stop what the job had them do.
            let running: Vec<(String, Uuid)> = job
                .lock()
                .unwrap()
                .in_flight
                .values()
                .map(|f| (f.robot.clone(), f.command_id))
                .collect();
            for (robot, command) in running {
                e.robots.stop(&robot, command, "its job was cancelled");
            }
            saved
        }
    };
    wake.notify_one();
    if let Err(problem) = journaled {
        // The job loop writes it with the job's next record.
        return Err(ErrorReply::internal(format!(
            "{:?} of job {} is not journaled: {problem}; it holds in this executor, which keeps writing it, but a restart before that succeeds would not know it",
            c.action, c.job_id
        ))
        .with_details(vec![format!("journal: {}", e.journal.path().display())]));
    }
    let v = job.lock().unwrap().view();
    Ok(v)
}

/// `executor/queue`: seconds of work queued per robot (running commands and actions of
/// running jobs not begun yet) and the plans submitted in the last minute.
pub(crate) async fn queue(
    e: Arc<Exec>,
    _ctx: QueryCtx,
    _req: Empty,
) -> Result<QueueReply, ErrorReply> {
    let jobs: Vec<Arc<Mutex<Job>>> = e
        .jobs
        .lock()
        .unwrap()
        .values()
        .map(|h| h.job.clone())
        .collect();
    let mut queued_s = e.robots.queued();
    let mut plans = vec![];
    let recent = crate::job::now_ms().saturating_sub(60_000);
    for j in jobs {
        let j = j.lock().unwrap();
        for (robot, s) in j.remaining_work() {
            *queued_s.entry(robot).or_default() += s;
        }
        if j.created_ms >= recent {
            plans.push(j.plan.plan_id);
        }
    }
    Ok(QueueReply { queued_s, plans })
}

/// The service's presence info (`skillmesh/service/executor/{instance}/info`).
pub(crate) fn presence(e: &Exec) -> serde_json::Map<String, serde_json::Value> {
    let jobs = e.jobs.lock().unwrap();
    let running = jobs
        .values()
        .filter(|h| !h.job.lock().unwrap().state.is_final())
        .count();
    let mut m = serde_json::Map::new();
    m.insert("jobs".into(), jobs.len().into());
    m.insert("running".into(), running.into());
    m.insert("robots_alive".into(), e.robots.alive().len().into());
    m
}
