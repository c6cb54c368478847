//! `skillmesh plan`, `run`, `jobs`, `job`, `robots`: the planner and the execution queue.

use crate::args::ClientArgs;
use crate::output::emit;
use clap::Args;
use skillmesh_bus::Bus;
use skillmesh_proto::executor::{
    JobEvent, JobEventKind, JobList, JobState, JobView, SubmitReply, SubmitRequest,
};
use skillmesh_proto::planner::{Plan, PlanReply, PlanRequest, Refusal};
use skillmesh_proto::robot::RobotState;
use skillmesh_proto::{keys, Empty, TaskCall};
use std::process::ExitCode;
use std::time::Duration;

#[derive(Args)]
pub struct PlanArgs {
    /// `TASK(param=value, ...)`, e.g. `inspect_object(object=edelgold_b_minus)`.
    pub call: String,
    #[arg(long)]
    pub json: bool,
    /// Print the stages with counts, the requirement combinations, candidates and rejections.
    #[arg(long)]
    pub explain: bool,
    /// Enumerate every combination instead of the pruned search.
    #[arg(long)]
    pub exhaustive: bool,
    /// With --json: include the unfolded execution graph (large; the executor gets it anyway).
    #[arg(long)]
    pub graph: bool,
    #[command(flatten)]
    pub client: ClientArgs,
}

#[derive(Args)]
pub struct RunArgs {
    pub call: String,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub client: ClientArgs,
}

#[derive(Args)]
pub struct ListArgs {
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub client: ClientArgs,
}

#[derive(Args)]
pub struct JobArgs {
    pub id: String,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub client: ClientArgs,
}

fn parse_call(text: &str) -> anyhow::Result<TaskCall> {
    TaskCall::parse(text).map_err(|e| anyhow::anyhow!("`{text}`: {e}"))
}

/// Asks the planner; `reserve` when the plan will be submitted right away (`run`).
pub async fn request_plan(
    bus: &Bus,
    call: TaskCall,
    exhaustive: bool,
    reserve: bool,
) -> anyhow::Result<PlanReply> {
    let req = PlanRequest {
        call,
        exclude_robots: vec![],
        exhaustive,
        reserve,
        // `run` submits the plan at once; `plan` shows the explanation.
        explain: !reserve,
    };
    Ok(bus
        .query(keys::PLANNER_PLAN, &req, Duration::from_secs(60))
        .await?)
}

fn human_refusal(r: &Refusal) -> String {
    let mut s = format!(
        "refused at {} ({}): {}",
        format!("{:?}", r.stage).to_lowercase(),
        r.cause,
        r.message
    );
    if let Some(p) = &r.parameter {
        s.push_str(&format!(" (parameter `{p}`)"));
    }
    if let Some(de) = r.messages.get("de") {
        s.push_str(&format!("\n  de: {de}"));
    }
    s
}

pub fn human_plan(p: &Plan, explain: bool) -> String {
    let mut out = String::new();
    if explain {
        for line in &p.explanation {
            out.push_str(&format!("- {line}\n"));
        }
        out.push_str("\ntask-requirement combinations:\n");
        for r in &p.requirements {
            out.push_str(&format!(
                "  {}\n    {}\n",
                r.label,
                r.robot_requirements.join("\n    ")
            ));
        }
        out.push_str("\ncandidate robot collections:\n");
        for c in &p.candidates {
            let cols: Vec<String> = c
                .collections
                .iter()
                .map(|c| format!("{{{}}}", c.join(", ")))
                .collect();
            out.push_str(&format!("  {}: {}\n", c.combination, cols.join(" ")));
        }
        if !p.rejected.is_empty() {
            // Grouped by stage and reason: the same check fails in many combinations.
            let mut groups: Vec<(String, Vec<&skillmesh_proto::planner::Rejection>)> = Vec::new();
            for r in &p.rejected {
                let key = format!("[{}] {}", format!("{:?}", r.stage).to_lowercase(), r.reason);
                match groups.iter_mut().find(|(k, _)| *k == key) {
                    Some((_, v)) => v.push(r),
                    None => groups.push((key, vec![r])),
                }
            }
            out.push_str(&format!("\nrejected ({}):\n", p.rejected.len()));
            for (key, rs) in &groups {
                let combos: std::collections::BTreeSet<&str> =
                    rs.iter().map(|r| r.combination.as_str()).collect();
                let examples: Vec<String> = rs
                    .iter()
                    .take(3)
                    .filter(|r| !r.candidate.is_empty())
                    .map(|r| format!("{{{}}}", r.candidate.join(", ")))
                    .collect();
                out.push_str(&format!(
                    "  {key}\n    {} candidate(s) in {} combination(s){}\n",
                    rs.len(),
                    combos.len(),
                    if examples.is_empty() {
                        String::new()
                    } else {
                        format!(", e.g. {}", examples.join(" "))
                    }
                ));
            }
        }
        out.push('\n');
    }
    out.push_str(&format!(
        "plan for {}: {} ({}), cost {:.1}, {} action(s), planned in {:.1} ms\n",
        p.call,
        p.chosen.robots.join(" + "),
        p.itax,
        p.chosen.cost.total,
        p.actions.len(),
        p.planning_ms
    ));
    if !p.chosen.bindings.is_empty() {
        let b: Vec<String> = p
            .chosen
            .bindings
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        out.push_str(&format!("  bindings: {}\n", b.join(", ")));
    }
    for a in &p.actions {
        let obj = a
            .inputs
            .get("object")
            .and_then(|v| v.as_str())
            .map(|o| format!(" {o}"))
            .unwrap_or_default();
        out.push_str(&format!(
            "  {:<14} {:<8}{} at {}  (~{:.0} s)\n",
            a.robot, a.skill, obj, a.location, a.estimate_s
        ));
    }
    for r in &p.chosen.cost.robots {
        out.push_str(&format!(
            "  cost {:<14} runtime {:.1} s × value {:.2} = {:.1}\n",
            r.robot, r.runtime_s, r.value, r.cost
        ));
    }
    out
}

/// The plan as one line of JSON; the unfolded graph only on request (it is most of the
/// size, and callers that read the output through a pipe should not block on it).
fn plan_json(p: &Plan, graph: bool) -> anyhow::Result<String> {
    let mut v = serde_json::to_value(p)?;
    if !graph {
        let nodes = p
            .graph
            .pointer("/root/nodes")
            .and_then(|n| n.as_object())
            .map_or(0, |n| n.len());
        v["graph"] = serde_json::json!({
            "omitted": "pass --graph to include the unfolded execution graph",
            "task": p.graph.get("id").cloned().unwrap_or_default(),
            "top_level_nodes": nodes,
        });
    }
    Ok(serde_json::to_string(&v)?)
}

pub async fn plan(a: PlanArgs) -> anyhow::Result<ExitCode> {
    let call = parse_call(&a.call)?;
    let bus = a.client.open().await?;
    let reply = request_plan(&bus, call, a.exhaustive, false).await;
    bus.close().await;
    match reply? {
        PlanReply::Planned { plan, .. } => {
            if a.json {
                println!("{}", plan_json(&plan, a.graph)?);
            } else {
                emit(false, &plan, |p| human_plan(p, a.explain));
            }
            Ok(ExitCode::SUCCESS)
        }
        PlanReply::Refused { refusal } => {
            emit(a.json, &refusal, human_refusal);
            Ok(ExitCode::from(1))
        }
    }
}

fn human_event(ev: &JobEvent) -> String {
    match &ev.kind {
        JobEventKind::Node {
            node_id,
            state,
            robot,
            skill,
            outcome,
            ..
        } => format!(
            "  {:<28} {:<9} {}{}{}",
            node_id,
            format!("{state:?}").to_lowercase(),
            robot.as_deref().unwrap_or(""),
            skill.as_ref().map(|s| format!(" {s}")).unwrap_or_default(),
            outcome
                .as_ref()
                .map(|o| format!(" → {o}"))
                .unwrap_or_default()
        ),
        JobEventKind::Job { state, reason } => {
            format!(
                "job {:?}{}",
                state,
                reason
                    .as_ref()
                    .map(|r| format!(": {r}"))
                    .unwrap_or_default()
            )
        }
        JobEventKind::Say { text } => format!("  says: {text}"),
        JobEventKind::Log { text } => format!("  log: {text}"),
    }
}

/// Submits a plan and follows the job to its end; returns its final state and reason.
pub async fn submit_and_follow(
    bus: &Bus,
    plan: Plan,
    mut on_event: impl FnMut(&JobEvent),
) -> anyhow::Result<(JobState, Option<String>)> {
    // Subscribe before submitting so no event is missed.
    let events = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let reply: SubmitReply = bus
        .query(
            keys::EXECUTOR_SUBMIT,
            &SubmitRequest { plan },
            Duration::from_secs(10),
        )
        .await?;
    let job_id = reply.job_id;
    loop {
        let next = tokio::time::timeout(Duration::from_secs(5), events.recv()).await;
        match next {
            Ok(Some(incoming)) => {
                let Ok(ev) = incoming.msg else { continue };
                if ev.job_id != job_id {
                    continue;
                }
                on_event(&ev);
                if let JobEventKind::Job { state, reason } = &ev.kind {
                    if state.is_final() {
                        return Ok((*state, reason.clone()));
                    }
                }
            }
            Ok(None) => anyhow::bail!("the bus closed while following job {job_id}"),
            Err(_) => {
                // Quiet for a while: make sure the job did not end unseen.
                let view: JobView = bus
                    .query(
                        &keys::executor_job(&job_id.to_string()),
                        &Empty {},
                        Duration::from_secs(5),
                    )
                    .await?;
                if view.state.is_final() {
                    return Ok((view.state, view.reason));
                }
            }
        }
    }
}

pub async fn run(a: RunArgs) -> anyhow::Result<ExitCode> {
    let call = parse_call(&a.call)?;
    let bus = a.client.open().await?;
    let plan = match request_plan(&bus, call, false, true).await? {
        PlanReply::Planned { plan, .. } => *plan,
        PlanReply::Refused { refusal } => {
            emit(
                a.json,
                &serde_json::json!({"type": "refused", "refusal": refusal}),
                |_| human_refusal(&refusal),
            );
            bus.close().await;
            return Ok(ExitCode::from(1));
        }
    };
    if a.json {
        println!(
            "{}",
            serde_json::json!({"type": "plan", "plan_id": plan.plan_id, "robots": plan.chosen.robots, "cost": plan.chosen.cost.total})
        );
    } else {
        print!("{}", human_plan(&plan, false));
    }
    let json = a.json;
    let (state, reason) = submit_and_follow(&bus, plan, |ev| {
        if json {
            println!("{}", serde_json::to_string(ev).unwrap());
        } else {
            println!("{}", human_event(ev));
        }
    })
    .await?;
    bus.close().await;
    if !json {
        println!(
            "{}",
            if state == JobState::Succeeded {
                "done".to_string()
            } else {
                format!("{state:?}: {}", reason.unwrap_or_default())
            }
        );
    }
    Ok(if state == JobState::Succeeded {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn human_job(j: &JobView) -> String {
    let mut s = format!(
        "{}  {:<10} {}  robots: {}{}\n",
        j.job_id,
        format!("{:?}", j.state).to_lowercase(),
        j.call,
        j.robots.join(", "),
        j.reason
            .as_ref()
            .map(|r| format!("  ({r})"))
            .unwrap_or_default()
    );
    for n in &j.nodes {
        s.push_str(&format!(
            "    {:<28} {:<9} {} {}\n",
            n.node_id,
            format!("{:?}", n.state).to_lowercase(),
            n.robot.as_deref().unwrap_or(""),
            n.skill.as_deref().unwrap_or("")
        ));
    }
    s
}

pub async fn jobs(a: ListArgs) -> anyhow::Result<ExitCode> {
    let bus = a.client.open().await?;
    let list: JobList = bus
        .query(keys::EXECUTOR_JOBS, &Empty {}, Duration::from_secs(5))
        .await?;
    bus.close().await;
    emit(a.json, &list, |l| {
        if l.jobs.is_empty() {
            return "no jobs".into();
        }
        l.jobs
            .iter()
            .map(|j| {
                format!(
                    "{}  {:<10} {}",
                    j.job_id,
                    format!("{:?}", j.state).to_lowercase(),
                    j.call
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    Ok(ExitCode::SUCCESS)
}

pub async fn job(a: JobArgs) -> anyhow::Result<ExitCode> {
    let bus = a.client.open().await?;
    let view = bus
        .query::<_, JobView>(
            &keys::executor_job(&a.id),
            &Empty {},
            Duration::from_secs(5),
        )
        .await;
    bus.close().await;
    emit(a.json, &view?, human_job);
    Ok(ExitCode::SUCCESS)
}

pub async fn robots(a: ListArgs) -> anyhow::Result<ExitCode> {
    let bus = a.client.open().await?;
    let alive = bus
        .alive(keys::ROBOT_ALIVE_ANY, Duration::from_secs(1))
        .await?;
    let mut states = Vec::new();
    for key in &alive {
        let Some(id) = keys::robot_id_of(key) else {
            continue;
        };
        match bus
            .query::<_, RobotState>(&keys::robot_state(id), &Empty {}, Duration::from_secs(2))
            .await
        {
            Ok(s) => states.push(serde_json::to_value(&s)?),
            Err(e) => states.push(serde_json::json!({"robot": id, "error": e.to_string()})),
        }
    }
    bus.close().await;
    emit(a.json, &states, |s| {
        if s.is_empty() {
            return "no robots on the bus".into();
        }
        s.iter()
            .map(|r| {
                format!(
                    "{:<16} {:<14} at {:<10} {}",
                    r["robot"].as_str().unwrap_or(""),
                    r["robot_type"].as_str().unwrap_or(""),
                    r["location"].as_str().unwrap_or("?"),
                    if r["busy"].as_bool().unwrap_or(false) {
                        "busy"
                    } else {
                        "idle"
                    }
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    Ok(ExitCode::SUCCESS)
}
