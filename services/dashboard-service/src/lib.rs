//! skillmesh-dashboard-service: the live web dashboard for shift leads and integrators.
//!
//! A Zenoh client like every other service that only reads the bus (subscriptions,
//! liveliness and read queries; job control only when allowed, through the executor's own
//! control query) and serves one page over HTTP (axum): the fleet with each robot's state,
//! the jobs with their unfolded task graphs lighting up node by node, the planner's
//! explanation of a dry plan, the workers' conversations, the KB (resolved properties with
//! their origin, the live change log) and the raw bus traffic. The page is static HTML +
//! plain JS + SVG embedded in the binary (no build step); it gets live updates over
//! server-sent events (`/api/events`, `/api/bus/stream`). UI text in English and German,
//! following the browser's language.

mod follow;
pub mod graph;
mod http;
pub mod state;

use anyhow::Context;
use skillmesh_bus::Bus;
use skillmesh_taskmodel::TaskLibrary;
use std::future::{Future, IntoFuture};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

pub use http::MAX_URI;

/// How the HTTP side asks who is there. The page is read-mostly; put it behind one of
/// these when it listens beyond loopback.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HttpAuth {
    /// `Authorization: Bearer TOKEN`, or `?token=TOKEN` once (the page then keeps it in
    /// a cookie, so `EventSource` works).
    Token(String),
    /// HTTP basic authentication (the browser asks for user and password).
    Basic { user: String, password: String },
}

impl HttpAuth {
    /// `USER:PASSWORD` (as `--http-basic` takes it) as basic authentication.
    pub fn basic(user_password: &str) -> anyhow::Result<HttpAuth> {
        match user_password.split_once(':') {
            Some((user, password)) if !user.is_empty() && !password.is_empty() => {
                Ok(HttpAuth::Basic {
                    user: user.to_string(),
                    password: password.to_string(),
                })
            }
            _ => anyhow::bail!(
                "dashboard: basic authentication must be given as USER:PASSWORD, both non-empty"
            ),
        }
    }
}

#[derive(Clone, Debug)]
pub struct DashboardConfig {
    /// Where the HTTP server listens; loopback by default. Port 0 picks a free port.
    pub listen_http: SocketAddr,
    /// The task library, to draw each job's unfolded task graph.
    pub tasks_dir: PathBuf,
    /// Offer pause/resume/cancel (sent as `skillmesh/executor/control`; with the secure
    /// deploy configs the bus refuses them unless the dashboard's user may).
    pub allow_control: bool,
    pub auth: Option<HttpAuth>,
    /// Bus samples kept for the traffic view.
    pub bus_feed_len: usize,
    /// When `listen_http` is taken, listen on a free port of the same address instead of
    /// failing (for `skillmesh up`, where several meshes may run side by side); the URL
    /// is then in the log and in the service's `info` (`details.url`).
    pub fallback_to_free_port: bool,
    /// Live streams (`/api/events`, `/api/bus/stream`) open at once; more get 503.
    pub max_live_streams: usize,
}

impl Default for DashboardConfig {
    fn default() -> Self {
        DashboardConfig {
            listen_http: SocketAddr::from(([127, 0, 0, 1], 8080)),
            tasks_dir: "tasks/mrk40".into(),
            allow_control: true,
            auth: None,
            bus_feed_len: 500,
            fallback_to_free_port: false,
            max_live_streams: 64,
        }
    }
}

/// What the HTTP handlers share.
pub(crate) struct Shared {
    pub bus: Bus,
    pub model: state::Model,
    pub feed: follow::Feed,
    pub tasks: Option<TaskLibrary>,
    pub tasks_problem: Option<String>,
    pub drawings: std::sync::Mutex<std::collections::HashMap<String, Arc<graph::Drawing>>>,
    pub plans: std::sync::Mutex<std::collections::VecDeque<serde_json::Value>>,
    pub kb: tokio::sync::RwLock<Option<skillmesh_kb_mirror::KbMirror>>,
    pub cfg: DashboardConfig,
    pub stop: tokio::sync::watch::Receiver<bool>,
    pub live_streams: Arc<std::sync::atomic::AtomicUsize>,
}

/// A dashboard that is following the bus and has bound its HTTP port, not yet serving.
pub struct Dashboard {
    listener: tokio::net::TcpListener,
    addr: SocketAddr,
    shared: Arc<Shared>,
    stop: tokio::sync::watch::Sender<bool>,
    followers: Followers,
}

/// The bus followers; stopped when the dashboard is dropped or has served.
struct Followers(Vec<tokio::task::JoinHandle<()>>);

impl Drop for Followers {
    fn drop(&mut self) {
        for f in &self.0 {
            f.abort();
        }
    }
}

impl Dashboard {
    /// Binds the HTTP port, loads the task library and starts following the bus.
    pub async fn start(config: DashboardConfig, bus: Bus) -> anyhow::Result<Dashboard> {
        let listener = match tokio::net::TcpListener::bind(config.listen_http).await {
            Ok(l) => l,
            Err(e) if config.fallback_to_free_port && e.kind() == std::io::ErrorKind::AddrInUse => {
                let free = SocketAddr::new(config.listen_http.ip(), 0);
                let l = tokio::net::TcpListener::bind(free).await.with_context(|| {
                    format!("dashboard: {} is in use and no free port on {} is left", config.listen_http, free.ip())
                })?;
                tracing::warn!(wanted = %config.listen_http, "HTTP address in use, listening on a free port instead");
                l
            }
            Err(e) => {
                return Err(anyhow::Error::new(e).context(format!(
                    "dashboard: cannot listen for HTTP on {} (in use? choose another with --listen-http)",
                    config.listen_http
                )))
            }
        };
        let addr = listener
            .local_addr()
            .context("dashboard: the HTTP listener has no local address")?;
        if !addr.ip().is_loopback() && config.auth.is_none() {
            tracing::warn!(%addr, "the dashboard listens beyond loopback without authentication");
        }
        let (tasks, tasks_problem) = match TaskLibrary::load_dir(&config.tasks_dir) {
            Ok(lib) => (Some(lib), None),
            Err(p) => {
                let msg = format!(
                    "tasks {} do not load, job graphs are not drawn: {p}",
                    config.tasks_dir.display()
                );
                tracing::warn!("{msg}");
                (None, Some(msg))
            }
        };
        let (stop, stop_rx) = tokio::sync::watch::channel(false);
        let shared = Arc::new(Shared {
            bus: bus.clone(),
            model: state::Model::new(),
            feed: follow::Feed::new(config.bus_feed_len.max(1)),
            tasks,
            tasks_problem,
            drawings: Default::default(),
            plans: Default::default(),
            kb: Default::default(),
            cfg: config,
            stop: stop_rx,
            live_streams: Default::default(),
        });
        let followers = follow::start(shared.clone())
            .await
            .context("dashboard: cannot follow the bus")?;
        Ok(Dashboard {
            listener,
            addr,
            shared,
            stop,
            followers: Followers(followers),
        })
    }

    /// The address the HTTP server listens on.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's URL, e.g. `http://127.0.0.1:8080/`.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// Serves the page until `shutdown` completes; announces the service on the bus
    /// (`skillmesh/service/dashboard/{instance}`, its info carries `url`).
    pub async fn serve(self, shutdown: impl Future<Output = ()>) -> anyhow::Result<()> {
        let url = self.url();
        let info_url = url.clone();
        let presence = skillmesh_bus::announce(&self.shared.bus, "dashboard", move || {
            let mut m = serde_json::Map::new();
            m.insert("url".into(), serde_json::Value::String(info_url.clone()));
            m
        })
        .await
        .context("dashboard: cannot announce itself on the bus")?;
        tracing::info!(%url, instance = %presence.instance, "dashboard serving");
        let app = http::router(self.shared.clone());
        let mut stop_rx = self.stop.subscribe();
        let server = axum::serve(self.listener, app).with_graceful_shutdown(async move {
            let _ = stop_rx.wait_for(|s| *s).await;
        });
        let stop = self.stop;
        let mut server = std::pin::pin!(server.into_future());
        let result = tokio::select! {
            r = &mut server => r.context("dashboard: the HTTP server failed"),
            _ = shutdown => {
                // Ends the live streams too, so the graceful shutdown does not wait on them;
                // requests under way get a moment to finish.
                let _ = stop.send(true);
                match tokio::time::timeout(std::time::Duration::from_secs(3), &mut server).await {
                    Ok(r) => r.context("dashboard: the HTTP server failed"),
                    Err(_) => {
                        tracing::warn!("HTTP connections still open 3 s after shutdown: closed");
                        Ok(())
                    }
                }
            }
        };
        let _ = stop.send(true);
        drop(self.followers);
        drop(presence);
        tracing::info!("dashboard stopped");
        result
    }
}

/// Runs the dashboard until `shutdown` completes: `skillmesh service dashboard`.
pub async fn run(
    config: DashboardConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    let dash = Dashboard::start(config, bus).await?;
    dash.serve(shutdown).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basic_auth_is_read_from_user_colon_password() {
        assert_eq!(
            HttpAuth::basic("lead:pa:ss").unwrap(),
            HttpAuth::Basic {
                user: "lead".into(),
                password: "pa:ss".into()
            }
        );
        for bad in ["lead", ":x", "lead:"] {
            let e = HttpAuth::basic(bad).unwrap_err().to_string();
            assert!(e.contains("USER:PASSWORD"), "{e}");
        }
    }

    #[tokio::test(flavor = "multi_thread")]
    async fn a_taken_port_is_an_error_naming_it_or_a_free_port_when_allowed() {
        let ep = skillmesh_bus::free_tcp_endpoint();
        let router = Bus::open(&skillmesh_bus::BusConfig::router(&ep))
            .await
            .unwrap();
        let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = taken.local_addr().unwrap();
        let cfg = DashboardConfig {
            listen_http: addr,
            tasks_dir: "/nonexistent".into(),
            ..Default::default()
        };
        let e = Dashboard::start(cfg.clone(), router.clone())
            .await
            .err()
            .unwrap();
        assert!(format!("{e:#}").contains(&addr.to_string()), "{e:#}");
        let d = Dashboard::start(
            DashboardConfig {
                fallback_to_free_port: true,
                ..cfg
            },
            router.clone(),
        )
        .await
        .unwrap();
        assert_ne!(d.local_addr(), addr);
        assert!(d.url().starts_with("http://127.0.0.1:"));
        drop(d);
        router.close().await;
    }

    /// The CLI spawns `run` on a multi-thread runtime: its future must be `Send`.
    #[allow(dead_code)]
    fn run_is_send(bus: Bus) {
        fn send<T: Send>(_: T) {}
        send(run(DashboardConfig::default(), bus, async {}));
    }
}
