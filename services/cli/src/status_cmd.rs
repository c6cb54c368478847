//! `skillmesh status` and `skillmesh watch`: what is alive, and the traffic on the bus.

use crate::args::ClientArgs;
use crate::output::emit;
use clap::Args;
use skillmesh_bus::zenoh::sample::SampleKind;
use skillmesh_proto::executor::JobList;
use skillmesh_proto::service::ServiceInfo;
use skillmesh_proto::{keys, Empty};
use std::process::ExitCode;
use std::time::Duration;

#[derive(Args)]
pub struct StatusArgs {
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub client: ClientArgs,
}

#[derive(Args)]
pub struct WatchArgs {
    /// Key expression to follow.
    #[arg(default_value = "skillmesh/**")]
    pub key: String,
    #[arg(long)]
    pub json: bool,
    /// Stop after this many samples (default: until Ctrl-C).
    #[arg(long)]
    pub count: Option<u64>,
    #[command(flatten)]
    pub client: ClientArgs,
}

pub async fn status(a: StatusArgs) -> anyhow::Result<ExitCode> {
    let bus = a.client.open().await?;
    let alive = bus.alive(keys::ALL, Duration::from_secs(1)).await?;
    let infos = bus
        .query_n::<_, ServiceInfo>(
            keys::SERVICE_INFO_ANY,
            &Empty {},
            Duration::from_millis(800),
            1,
        )
        .await
        .unwrap_or_default();
    let jobs = bus
        .query::<_, JobList>(keys::EXECUTOR_JOBS, &Empty {}, Duration::from_secs(2))
        .await
        .ok();
    bus.close().await;
    let services: Vec<ServiceInfo> = infos.into_iter().filter_map(|(_, r)| r.ok()).collect();
    let robots: Vec<String> = alive
        .iter()
        .filter_map(|k| k.strip_suffix("/alive").and_then(keys::robot_id_of))
        .map(str::to_string)
        .collect();
    let detail = |name: &str, field: &str| {
        services
            .iter()
            .find(|s| s.name == name)
            .and_then(|s| s.details.get(field).cloned())
    };
    let report = serde_json::json!({
        "services": services,
        "robots": robots,
        "kb_revision": detail("kb", "revision"),
        "nlu_model_version": detail("nlu", "model_version"),
        "jobs": jobs.as_ref().map(|j| j.jobs.iter().map(|j| serde_json::json!({"job_id": j.job_id, "state": j.state, "call": j.call})).collect::<Vec<_>>()),
    });
    emit(a.json, &report, |_| {
        let mut s = String::new();
        if services.is_empty() {
            return "no skillmesh services answer on this bus (is the mesh running? `skillmesh up`)".into();
        }
        for svc in &services {
            let d: Vec<String> = svc
                .details
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect();
            s.push_str(&format!(
                "service {:<10} pid {:<7} {}\n",
                svc.name,
                svc.pid,
                d.join(" ")
            ));
        }
        s.push_str(&format!("robots alive: {}\n", robots.join(", ")));
        if let Some(j) = &jobs {
            let running = j.jobs.iter().filter(|j| !j.state.is_final()).count();
            s.push_str(&format!("jobs: {} ({} running)", j.jobs.len(), running));
        }
        s
    });
    Ok(ExitCode::SUCCESS)
}

pub async fn watch(a: WatchArgs) -> anyhow::Result<ExitCode> {
    let bus = a.client.open().await?;
    let sub = bus
        .session()
        .declare_subscriber(&a.key)
        .await
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let alive = bus.watch_alive(&a.key).await?;
    let mut seen = 0u64;
    let print = |kind: &str, key: &str, payload: Option<serde_json::Value>, raw: String| {
        if a.json {
            println!(
                "{}",
                serde_json::json!({"kind": kind, "key": key, "payload": payload.unwrap_or(serde_json::Value::String(raw))})
            );
        } else {
            let body = payload.map(|p| p.to_string()).unwrap_or(raw);
            println!("{kind:<6} {key}  {body}");
        }
    };
    loop {
        tokio::select! {
            s = sub.recv_async() => {
                let Ok(s) = s else { break };
                let bytes = s.payload().to_bytes();
                let raw = String::from_utf8_lossy(&bytes).into_owned();
                print("put", s.key_expr().as_str(), serde_json::from_slice(&bytes).ok(), raw);
            }
            s = alive.recv_async() => {
                let Ok(s) = s else { break };
                let kind = if s.kind() == SampleKind::Put { "alive" } else { "gone" };
                print(kind, s.key_expr().as_str(), None, String::new());
            }
            _ = crate::args::shutdown_signal() => break,
        }
        seen += 1;
        if a.count.is_some_and(|c| seen >= c) {
            break;
        }
    }
    bus.close().await;
    Ok(ExitCode::SUCCESS)
}
