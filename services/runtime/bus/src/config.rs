//! How a process joins the bus.

use std::path::PathBuf;

/// Default endpoint of the embedded router `skillmesh up` opens on one machine.
pub const DEFAULT_ENDPOINT: &str = "tcp/127.0.0.1:7447";

/// Zenoh session role. Services are clients of their host's router; the launcher and
/// a standalone service started with `--listen` are routers themselves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Client,
    Peer,
    Router,
}

impl Mode {
    fn as_str(self) -> &'static str {
        match self {
            Mode::Client => "client",
            Mode::Peer => "peer",
            Mode::Router => "router",
        }
    }
}

/// Where the session's settings come from, in order of precedence: a Zenoh config
/// file (`--zenoh-config` / `SKILLMESH_ZENOH_CONFIG`) is taken as it is — that is how
/// deployments set TLS, user/password and namespaces; otherwise the endpoints given
/// here, always with multicast scouting off (explicit endpoints are predictable on
/// factory networks and in tests).
#[derive(Clone, Debug)]
pub struct BusConfig {
    pub mode: Mode,
    pub connect: Vec<String>,
    pub listen: Vec<String>,
    pub config_file: Option<PathBuf>,
    /// User/password for Zenoh's `usrpwd` authentication, when no config file is given.
    pub user: Option<(String, String)>,
    /// Services wait for their router forever; a CLI gives up after this long.
    pub connect_timeout_ms: i64,
}

impl BusConfig {
    /// A client of the router at `endpoint`.
    pub fn client(endpoint: impl Into<String>) -> Self {
        Self {
            mode: Mode::Client,
            connect: vec![endpoint.into()],
            listen: Vec::new(),
            config_file: None,
            user: None,
            connect_timeout_ms: -1,
        }
    }

    /// A router listening on `endpoint` (the embedded default of one host).
    pub fn router(endpoint: impl Into<String>) -> Self {
        Self {
            mode: Mode::Router,
            connect: Vec::new(),
            listen: vec![endpoint.into()],
            config_file: None,
            user: None,
            connect_timeout_ms: -1,
        }
    }

    /// Client settings from the environment: `SKILLMESH_ZENOH_CONFIG` (a file), else
    /// `SKILLMESH_CONNECT` (an endpoint), else the default endpoint.
    pub fn from_env() -> Self {
        let mut cfg = Self::client(
            std::env::var("SKILLMESH_CONNECT").unwrap_or_else(|_| DEFAULT_ENDPOINT.to_string()),
        );
        if let Ok(file) = std::env::var("SKILLMESH_ZENOH_CONFIG") {
            if !file.is_empty() {
                cfg.config_file = Some(file.into());
            }
        }
        cfg
    }

    /// A CLI client: fail after `ms` instead of waiting for the router forever.
    pub fn with_connect_timeout(mut self, ms: i64) -> Self {
        self.connect_timeout_ms = ms;
        self
    }

    pub fn to_zenoh(&self) -> Result<zenoh::Config, String> {
        if let Some(path) = &self.config_file {
            return zenoh::Config::from_file(path)
                .map_err(|e| format!("zenoh config {}: {e}", path.display()));
        }
        let mut c = zenoh::Config::default();
        let set = |c: &mut zenoh::Config, k: &str, v: String| {
            c.insert_json5(k, &v)
                .map_err(|e| format!("zenoh config key {k} = {v}: {e}"))
        };
        set(&mut c, "mode", format!("\"{}\"", self.mode.as_str()))?;
        set(&mut c, "scouting/multicast/enabled", "false".into())?;
        // Routers time out the queries they route after this; planning a task for a busy
        // fleet can take longer than Zenoh's 10 s default, and callers set their own deadlines.
        set(&mut c, "queries_default_timeout", "120000".into())?;
        set(
            &mut c,
            "connect/endpoints",
            serde_json::to_string(&self.connect).unwrap(),
        )?;
        set(
            &mut c,
            "listen/endpoints",
            serde_json::to_string(&self.listen).unwrap(),
        )?;
        if self.mode == Mode::Client {
            // Services may start before their router: keep trying (-1) unless told otherwise.
            set(
                &mut c,
                "connect/timeout_ms",
                self.connect_timeout_ms.to_string(),
            )?;
            set(
                &mut c,
                "connect/exit_on_failure",
                (self.connect_timeout_ms >= 0).to_string(),
            )?;
        }
        // Reconnect quickly after a router restart.
        set(
            &mut c,
            "connect/retry",
            "{period_init_ms: 100, period_max_ms: 1000, period_increase_factor: 2}".into(),
        )?;
        if let Some((user, password)) = &self.user {
            set(
                &mut c,
                "transport/auth/usrpwd/user",
                serde_json::to_string(user).unwrap(),
            )?;
            set(
                &mut c,
                "transport/auth/usrpwd/password",
                serde_json::to_string(password).unwrap(),
            )?;
        }
        Ok(c)
    }
}
