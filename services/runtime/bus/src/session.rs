//! A Zenoh session with typed JSON helpers.

use crate::config::BusConfig;
use serde::de::DeserializeOwned;
use serde::Serialize;
use skillmesh_proto::{Envelope, ErrorCode, ErrorReply, SCHEMA_VERSION};
use std::future::Future;
use std::sync::Arc;
use std::time::Duration;
use tokio::time::Instant;
use zenoh::bytes::Encoding;
use zenoh::query::{ConsolidationMode, Query, QueryTarget};

/// Requests larger than this are refused with a structured error before parsing.
pub const MAX_PAYLOAD: usize = 4 * 1024 * 1024;

#[derive(Debug, thiserror::Error)]
pub enum BusError {
    #[error("no answer on `{key}` within {waited_ms} ms (is the service running?)")]
    NoReply { key: String, waited_ms: u128 },
    #[error("`{key}` answered with an error: {error}")]
    Remote { key: String, error: ErrorReply },
    #[error("`{key}` sent a reply that is not the expected message: {message}")]
    Decode { key: String, message: String },
    #[error("zenoh: {0}")]
    Zenoh(String),
}

impl BusError {
    /// The structured error a remote service sent, if that is what this is.
    pub fn remote(&self) -> Option<&ErrorReply> {
        match self {
            BusError::Remote { error, .. } => Some(error),
            _ => None,
        }
    }
}

fn zerr(e: impl std::fmt::Display) -> BusError {
    BusError::Zenoh(e.to_string())
}

/// Encodes a message with the schema-version envelope.
pub fn encode<T: Serialize>(msg: &T) -> Vec<u8> {
    serde_json::to_vec(&Envelope::new(msg)).expect("wire types always serialize")
}

/// Decodes an enveloped message; a wrong shape names the JSON path at fault.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ErrorReply> {
    if bytes.len() > MAX_PAYLOAD {
        return Err(ErrorReply::bad_request(format!(
            "payload of {} bytes exceeds the limit of {MAX_PAYLOAD}",
            bytes.len()
        )));
    }
    let value: serde_json::Value = serde_json::from_slice(bytes)
        .map_err(|e| ErrorReply::bad_request(format!("payload is not valid JSON: {e}")))?;
    if let Some(v) = value.get("v") {
        match v.as_u64() {
            Some(v) if v <= SCHEMA_VERSION as u64 => {}
            Some(v) => {
                return Err(ErrorReply::new(
                    ErrorCode::UnsupportedVersion,
                    format!(
                        "message schema version {v} is newer than this service's {SCHEMA_VERSION}"
                    ),
                )
                .with_field("v"))
            }
            None => {
                return Err(
                    ErrorReply::bad_request("`v` must be a schema version number").with_field("v"),
                )
            }
        }
    }
    body(value)
}

/// The message without its envelope. Deserialized from the object with `v` taken out
/// rather than through `Envelope<T>`'s `#[serde(flatten)]`, which would buffer the whole
/// message once more (plans carry their whole execution graph).
fn body<T: DeserializeOwned>(value: serde_json::Value) -> Result<T, ErrorReply> {
    let value = match value {
        // An empty payload (hand-typed `z_get` without `-p`) stands for `{}`.
        serde_json::Value::Null => serde_json::json!({}),
        serde_json::Value::Object(mut o) => {
            o.remove("v");
            serde_json::Value::Object(o)
        }
        other => other,
    };
    serde_json::from_value(value)
        .map_err(|e| ErrorReply::bad_request(format!("payload does not match the message: {e}")))
}

/// An open bus session. Cheap to clone.
#[derive(Clone)]
pub struct Bus {
    session: zenoh::Session,
}

impl Bus {
    pub async fn open(cfg: &BusConfig) -> Result<Bus, BusError> {
        let zcfg = cfg.to_zenoh().map_err(BusError::Zenoh)?;
        let session = zenoh::open(zcfg).await.map_err(|e| {
            let target = match &cfg.config_file {
                Some(f) => format!("with the config {}", f.display()),
                None => format!("at {:?}", cfg.connect),
            };
            BusError::Zenoh(format!(
                "cannot join the bus {target}: {e} (is the mesh running? `skillmesh up`)"
            ))
        })?;
        Ok(Bus { session })
    }

    pub fn session(&self) -> &zenoh::Session {
        &self.session
    }

    pub async fn close(&self) {
        if let Err(e) = self.session.close().await {
            tracing::warn!("closing zenoh session: {e}");
        }
    }

    /// Sends `req` to the queryable on `key` and decodes the first reply.
    /// While nobody answers (a queryable not yet discovered) the query is retried
    /// until `deadline` has passed.
    pub async fn query<Req: Serialize, Rep: DeserializeOwned>(
        &self,
        key: &str,
        req: &Req,
        deadline: Duration,
    ) -> Result<Rep, BusError> {
        let mut replies = self.query_n(key, req, deadline, 1).await?;
        replies.pop().expect("query_n returns at least one reply").1
    }

    /// Like [`Bus::query`] but collects every reply that arrives within one attempt
    /// (e.g. `skillmesh/robot/*/state`), retrying until at least `min` arrived or the
    /// deadline passed. Each reply comes with the key it was sent on.
    pub async fn query_n<Req: Serialize, Rep: DeserializeOwned>(
        &self,
        key: &str,
        req: &Req,
        deadline: Duration,
        min: usize,
    ) -> Result<Vec<(String, Result<Rep, BusError>)>, BusError> {
        let payload = encode(req);
        let start = Instant::now();
        let mut backoff = Duration::from_millis(5);
        let mut best = Vec::new();
        loop {
            let remaining = deadline.saturating_sub(start.elapsed());
            let attempt = remaining.max(Duration::from_millis(1));
            let replies = self
                .session
                .get(key)
                .payload(payload.clone())
                .encoding(Encoding::APPLICATION_JSON)
                .target(QueryTarget::All)
                .consolidation(ConsolidationMode::None)
                .timeout(attempt)
                .await
                .map_err(zerr)?;
            let mut out = Vec::new();
            while let Ok(reply) = replies.recv_async().await {
                match reply.result() {
                    Ok(sample) => {
                        let k = sample.key_expr().to_string();
                        let r = decode::<Rep>(&sample.payload().to_bytes()).map_err(|e| {
                            BusError::Decode {
                                key: k.clone(),
                                message: e.message,
                            }
                        });
                        out.push((k, r));
                    }
                    Err(err) => {
                        let bytes = err.payload().to_bytes();
                        // A router whose own wait for the query ran out says so with an error
                        // reply (it comes a moment before ours runs out, on a loaded machine):
                        // that is no answer, not an answer that is an error.
                        if bytes.as_ref() == b"Timeout" {
                            continue;
                        }
                        let r = match decode::<ErrorReply>(&bytes) {
                            Ok(error) => BusError::Remote {
                                key: key.to_string(),
                                error,
                            },
                            Err(_) => BusError::Remote {
                                key: key.to_string(),
                                error: ErrorReply::internal(
                                    String::from_utf8_lossy(&bytes).into_owned(),
                                ),
                            },
                        };
                        out.push((key.to_string(), Err(r)));
                    }
                }
            }
            // Keep the fullest answer seen: a later attempt with less time left may hear less.
            if out.len() > best.len() {
                best = out;
            }
            if best.len() >= min.max(1) || start.elapsed() >= deadline {
                if best.is_empty() {
                    return Err(BusError::NoReply {
                        key: key.to_string(),
                        waited_ms: start.elapsed().as_millis(),
                    });
                }
                return Ok(best);
            }
            tokio::time::sleep(backoff.min(deadline.saturating_sub(start.elapsed()))).await;
            backoff = (backoff * 2).min(Duration::from_millis(200));
        }
    }

    /// Publishes a fact others react to.
    pub async fn publish<T: Serialize>(&self, key: &str, msg: &T) -> Result<(), BusError> {
        self.session
            .put(key, encode(msg))
            .encoding(Encoding::APPLICATION_JSON)
            .await
            .map_err(zerr)
    }

    /// Subscribes to `key`; each sample is decoded, a malformed one is reported, not fatal.
    pub async fn subscribe<T: DeserializeOwned + Send + 'static>(
        &self,
        key: &str,
    ) -> Result<Subscription<T>, BusError> {
        let sub = self.session.declare_subscriber(key).await.map_err(zerr)?;
        Ok(Subscription {
            sub,
            _t: std::marker::PhantomData,
        })
    }

    /// Serves queries on `key` with `handler`, one task per query so a slow request
    /// never blocks the next. A payload that does not decode gets a structured
    /// `bad_request` reply without reaching the handler. Runs until the returned
    /// [`Served`] is dropped or the session closes.
    pub async fn serve<Req, Rep, F, Fut>(&self, key: &str, handler: F) -> Result<Served, BusError>
    where
        Req: DeserializeOwned + Send + 'static,
        Rep: Serialize + Send + 'static,
        F: Fn(QueryCtx, Req) -> Fut + Send + Sync + 'static,
        Fut: Future<Output = Result<Rep, ErrorReply>> + Send + 'static,
    {
        let handler = Arc::new(handler);
        let served_key = key.to_string();
        // Each query is spawned straight from Zenoh's callback onto this runtime: one task
        // hand-off per request instead of two (a receiving task, then the answer's task).
        let runtime = tokio::runtime::Handle::current();
        let queryable = self
            .session
            .declare_queryable(key)
            .callback(move |query| {
                let handler = handler.clone();
                let served_key = served_key.clone();
                runtime.spawn(async move { answer(query, &served_key, handler).await });
            })
            .await
            .map_err(zerr)?;
        Ok(Served {
            _queryable: queryable,
        })
    }

    /// Declares a liveliness token (presence); it disappears when dropped or when the
    /// process dies.
    pub async fn token(&self, key: &str) -> Result<zenoh::liveliness::LivelinessToken, BusError> {
        self.session
            .liveliness()
            .declare_token(key)
            .await
            .map_err(zerr)
    }

    /// The keys of every liveliness token alive under `key_expr` right now.
    pub async fn alive(&self, key_expr: &str, timeout: Duration) -> Result<Vec<String>, BusError> {
        let replies = self
            .session
            .liveliness()
            .get(key_expr)
            .timeout(timeout)
            .await
            .map_err(zerr)?;
        let mut keys = Vec::new();
        while let Ok(reply) = replies.recv_async().await {
            if let Ok(sample) = reply.result() {
                keys.push(sample.key_expr().to_string());
            }
        }
        keys.sort();
        keys.dedup();
        Ok(keys)
    }

    /// Waits until a liveliness token matching `key_expr` is alive.
    pub async fn wait_alive(
        &self,
        key_expr: &str,
        deadline: Duration,
    ) -> Result<Vec<String>, BusError> {
        let start = Instant::now();
        loop {
            let keys = self.alive(key_expr, Duration::from_millis(300)).await?;
            if !keys.is_empty() {
                return Ok(keys);
            }
            if start.elapsed() >= deadline {
                return Err(BusError::NoReply {
                    key: key_expr.to_string(),
                    waited_ms: start.elapsed().as_millis(),
                });
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// Follows liveliness tokens under `key_expr`: current ones first, then changes.
    pub async fn watch_alive(
        &self,
        key_expr: &str,
    ) -> Result<
        zenoh::pubsub::Subscriber<zenoh::handlers::FifoChannelHandler<zenoh::sample::Sample>>,
        BusError,
    > {
        self.session
            .liveliness()
            .declare_subscriber(key_expr)
            .history(true)
            .await
            .map_err(zerr)
    }
}

async fn answer<Req, Rep, F, Fut>(query: Query, served_key: &str, handler: Arc<F>)
where
    Req: DeserializeOwned,
    Rep: Serialize,
    F: Fn(QueryCtx, Req) -> Fut,
    Fut: Future<Output = Result<Rep, ErrorReply>>,
{
    let key = query.key_expr().to_string();
    let bytes = query
        .payload()
        .map(|p| p.to_bytes().into_owned())
        .unwrap_or_default();
    let decoded = if bytes.is_empty() {
        decode::<Req>(b"{}")
    } else {
        decode::<Req>(&bytes)
    };
    let result = match decoded {
        Ok(req) => {
            handler(
                QueryCtx {
                    key: key.clone(),
                    parameters: query.parameters().to_string(),
                },
                req,
            )
            .await
        }
        Err(e) => {
            tracing::warn!(key = %key, "refused a malformed request: {}", e.message);
            Err(e)
        }
    };
    let sent = match result {
        Ok(rep) => {
            // Answer on a concrete key where one is known, so a wildcard query
            // (`skillmesh/service/*/*/info`) tells the asker who answered.
            let reply_key = if !key.contains('*') || served_key.contains('*') {
                key.clone()
            } else {
                served_key.to_string()
            };
            query
                .reply(reply_key, encode(&rep))
                .encoding(Encoding::APPLICATION_JSON)
                .await
        }
        Err(mut e) => {
            if e.key.is_none() {
                e.key = Some(key.clone());
            }
            query
                .reply_err(encode(&e))
                .encoding(Encoding::APPLICATION_JSON)
                .await
        }
    };
    if let Err(e) = sent {
        tracing::warn!(key = %key, served = %served_key, "could not send reply: {e}");
    }
}

/// What a handler knows about the query besides its payload.
#[derive(Clone, Debug)]
pub struct QueryCtx {
    /// The key the query was sent to (e.g. `skillmesh/kb/instance/edelgold_b_minus`).
    pub key: String,
    /// Selector parameters after `?`, raw.
    pub parameters: String,
}

impl QueryCtx {
    /// The last chunk of the key, e.g. the id in `skillmesh/kb/instance/{id}`.
    pub fn last_chunk(&self) -> &str {
        self.key.rsplit('/').next().unwrap_or("")
    }
}

/// A running queryable; dropping it stops serving.
pub struct Served {
    /// Undeclared when dropped.
    _queryable: zenoh::query::Queryable<()>,
}

/// One decoded sample of a subscription.
#[derive(Debug)]
pub struct Incoming<T> {
    pub key: String,
    pub msg: Result<T, ErrorReply>,
}

pub struct Subscription<T> {
    sub: zenoh::pubsub::Subscriber<zenoh::handlers::FifoChannelHandler<zenoh::sample::Sample>>,
    _t: std::marker::PhantomData<fn() -> T>,
}

impl<T: DeserializeOwned> Subscription<T> {
    /// The next sample, or `None` when the session closed.
    pub async fn recv(&self) -> Option<Incoming<T>> {
        let sample = self.sub.recv_async().await.ok()?;
        Some(Self::incoming(sample))
    }

    /// A sample that has already arrived, without waiting (to take a burst at once).
    pub fn try_recv(&self) -> Option<Incoming<T>> {
        let sample = self.sub.try_recv().ok()??;
        Some(Self::incoming(sample))
    }

    fn incoming(sample: zenoh::sample::Sample) -> Incoming<T> {
        let key = sample.key_expr().to_string();
        let msg = decode::<T>(&sample.payload().to_bytes());
        if let Err(e) = &msg {
            tracing::warn!(key = %key, "ignored a malformed sample: {}", e.message);
        }
        Incoming { key, msg }
    }
}

/// A free TCP port on loopback, for tests and the launcher's defaults.
pub fn free_tcp_endpoint() -> String {
    let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind loopback");
    format!("tcp/127.0.0.1:{}", l.local_addr().unwrap().port())
}
