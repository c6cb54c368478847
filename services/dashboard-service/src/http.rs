//! The HTTP side: the page, JSON endpoints mirroring the bus queries, live updates as
//! server-sent events. Every refusal is a 4xx with a JSON body `{"error": "..."}` naming
//! the problem; nothing is changed by a request that is refused.

use crate::state::Update;
use crate::{HttpAuth, Shared};
use axum::body::Bytes;
use axum::extract::{Path, Request, State};
use axum::http::{header, HeaderMap, HeaderValue, Method, StatusCode};
use axum::middleware::Next;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use futures_util::stream::{self, Stream, StreamExt};
use serde_json::{json, Value};
use skillmesh_bus::BusError;
use skillmesh_proto::executor::{ControlAction, JobControl, JobView};
use skillmesh_proto::planner::{PlanReply, PlanRequest};
use skillmesh_proto::{keys, Empty, ErrorCode, TaskCall};
use std::convert::Infallible;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::broadcast;
use uuid::Uuid;

/// Longest request target (path and query) accepted; longer ones get 414.
pub const MAX_URI: usize = 4096;
/// Largest request body accepted (control and plan requests are a few bytes).
const MAX_BODY: usize = 16 * 1024;
/// Recent dry plans kept for the plans view.
const PLANS_KEPT: usize = 20;

const INDEX_HTML: &str = include_str!("../static/index.html");
const APP_JS: &str = include_str!("../static/app.js");
const APP_CSS: &str = include_str!("../static/app.css");

type S = State<Arc<Shared>>;

/// A refusal or failure with its HTTP status.
pub struct ApiError(StatusCode, String);

impl ApiError {
    fn bad(msg: impl Into<String>) -> Self {
        ApiError(StatusCode::BAD_REQUEST, msg.into())
    }
    fn not_found(msg: impl Into<String>) -> Self {
        ApiError(StatusCode::NOT_FOUND, msg.into())
    }
    /// A bus request that failed: the remote service's refusal stays a 4xx, silence is 504.
    fn bus(what: &str, e: BusError) -> Self {
        match &e {
            BusError::NoReply { .. } => {
                ApiError(StatusCode::GATEWAY_TIMEOUT, format!("{what}: {e}"))
            }
            BusError::Remote { error, .. } => {
                let status = match error.code {
                    ErrorCode::NotFound => StatusCode::NOT_FOUND,
                    ErrorCode::BadRequest | ErrorCode::Invalid => StatusCode::BAD_REQUEST,
                    ErrorCode::Conflict | ErrorCode::Refused => StatusCode::CONFLICT,
                    _ => StatusCode::BAD_GATEWAY,
                };
                ApiError(status, format!("{what}: {}", error.message))
            }
            _ => ApiError(StatusCode::BAD_GATEWAY, format!("{what}: {e}")),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.0, Json(json!({"error": self.1}))).into_response()
    }
}

type ApiResult = Result<Response, ApiError>;

fn ok(v: impl serde::Serialize) -> ApiResult {
    Ok(Json(v).into_response())
}

pub fn router(shared: Arc<Shared>) -> Router {
    let api = Router::new()
        .route("/", get(index))
        .route("/index.html", get(index))
        .route("/app.js", get(app_js))
        .route("/app.css", get(app_css))
        .route("/healthz", get(|| async { "ok" }))
        .route("/api/config", get(config))
        .route("/api/state", get(snapshot))
        .route("/api/robots", get(robots))
        .route("/api/jobs", get(jobs))
        .route("/api/jobs/{id}", get(job))
        .route("/api/jobs/{id}/graph", get(job_graph))
        .route("/api/jobs/{id}/control", post(control))
        .route("/api/sessions", get(sessions))
        .route("/api/sessions/{id}", get(session))
        .route("/api/kb", get(kb_index))
        .route("/api/kb/instance/{id}", get(kb_instance))
        .route("/api/kb/concept/{name}", get(kb_concept))
        .route("/api/kb/log", get(kb_log))
        .route("/api/plans", get(plans).post(plan))
        .route("/api/bus", get(bus_recent))
        .route("/api/bus/stream", get(bus_stream))
        .route("/api/events", get(events))
        .fallback(not_found)
        .method_not_allowed_fallback(wrong_method);
    api.layer(axum::middleware::from_fn_with_state(shared.clone(), guard))
        .with_state(shared)
}

async fn not_found(uri: axum::http::Uri) -> ApiError {
    ApiError::not_found(format!("no such page or endpoint: {}", uri.path()))
}

async fn wrong_method(method: Method, uri: axum::http::Uri) -> ApiError {
    ApiError(
        StatusCode::METHOD_NOT_ALLOWED,
        format!("{method} is not allowed on {}", uri.path()),
    )
}

/// Refuses over-long request targets, checks authentication, sets safe headers.
async fn guard(State(s): S, req: Request, next: Next) -> Response {
    let target_len = req
        .uri()
        .path_and_query()
        .map(|p| p.as_str().len())
        .unwrap_or(0);
    if target_len > MAX_URI {
        return ApiError(
            StatusCode::URI_TOO_LONG,
            format!("the request target has {target_len} bytes; at most {MAX_URI} are accepted"),
        )
        .into_response();
    }
    let mut set_cookie = None;
    if let Some(auth) = &s.cfg.auth {
        match authorized(auth, &req) {
            Authorized::Yes => {}
            Authorized::ByQuery(t) => set_cookie = Some(t),
            Authorized::No => {
                let mut r = ApiError(
                    StatusCode::UNAUTHORIZED,
                    "authentication required".to_string(),
                )
                .into_response();
                if matches!(auth, HttpAuth::Basic { .. }) {
                    r.headers_mut().insert(
                        header::WWW_AUTHENTICATE,
                        HeaderValue::from_static("Basic realm=\"skillmesh dashboard\""),
                    );
                }
                return r;
            }
        }
    }
    let mut r = next.run(req).await;
    let h = r.headers_mut();
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static("default-src 'self'; style-src 'self'; img-src 'self' data:"),
    );
    if let Some(t) = set_cookie {
        if let Ok(v) = HeaderValue::from_str(&format!(
            "skillmesh_token={t}; Path=/; HttpOnly; SameSite=Strict"
        )) {
            h.insert(header::SET_COOKIE, v);
        }
    }
    r
}

enum Authorized {
    Yes,
    ByQuery(String),
    No,
}

fn authorized(auth: &HttpAuth, req: &Request) -> Authorized {
    let headers = req.headers();
    let given = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    match auth {
        HttpAuth::Basic { user, password } => {
            let want = format!("Basic {}", base64(format!("{user}:{password}").as_bytes()));
            if eq_const(given.as_bytes(), want.as_bytes()) {
                Authorized::Yes
            } else {
                Authorized::No
            }
        }
        HttpAuth::Token(token) => {
            let bearer = given.strip_prefix("Bearer ").unwrap_or("");
            if !bearer.is_empty() && eq_const(bearer.as_bytes(), token.as_bytes()) {
                return Authorized::Yes;
            }
            if cookie(headers, "skillmesh_token")
                .is_some_and(|c| eq_const(c.as_bytes(), token.as_bytes()))
            {
                return Authorized::Yes;
            }
            match query_param(req.uri().query().unwrap_or(""), "token") {
                Some(q) if eq_const(q.as_bytes(), token.as_bytes()) => {
                    Authorized::ByQuery(token.clone())
                }
                _ => Authorized::No,
            }
        }
    }
}

fn cookie<'a>(headers: &'a HeaderMap, name: &str) -> Option<&'a str> {
    headers
        .get_all(header::COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(';'))
        .filter_map(|kv| kv.trim().split_once('='))
        .find(|(k, _)| *k == name)
        .map(|(_, v)| v)
}

/// Compares without stopping at the first difference.
fn eq_const(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            if i <= c.len() {
                out.push(T[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// One parameter of a query string, percent-decoded (`+` as space).
pub(crate) fn query_param(query: &str, name: &str) -> Option<String> {
    query
        .split('&')
        .filter_map(|kv| kv.split_once('=').or(Some((kv, ""))))
        .find(|(k, _)| *k == name)
        .map(|(_, v)| percent_decode(v))
}

fn percent_decode(s: &str) -> String {
    fn hex(c: u8) -> Option<u8> {
        (c as char).to_digit(16).map(|d| d as u8)
    }
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'+' => out.push(b' '),
            b'%' => match (
                b.get(i + 1).and_then(|&c| hex(c)),
                b.get(i + 2).and_then(|&c| hex(c)),
            ) {
                (Some(h), Some(l)) => {
                    out.push(h << 4 | l);
                    i += 2;
                }
                _ => out.push(b'%'),
            },
            c => out.push(c),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn static_file(body: &'static str, mime: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, mime),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
        .into_response()
}

async fn index() -> Response {
    static_file(INDEX_HTML, "text/html; charset=utf-8")
}
async fn app_js() -> Response {
    static_file(APP_JS, "text/javascript; charset=utf-8")
}
async fn app_css() -> Response {
    static_file(APP_CSS, "text/css; charset=utf-8")
}

async fn config(State(s): S) -> ApiResult {
    ok(json!({
        "allow_control": s.cfg.allow_control,
        "tasks_problem": s.tasks_problem,
        "version": env!("CARGO_PKG_VERSION"),
    }))
}

async fn snapshot(State(s): S) -> ApiResult {
    ok(json!({
        "robots": s.model.robots(),
        "jobs": s.model.jobs(),
        "sessions": s.model.sessions(),
        "kb_log": s.model.kb_log(),
        "plans": s.plans.lock().unwrap().iter().cloned().collect::<Vec<_>>(),
        "allow_control": s.cfg.allow_control,
    }))
}

async fn robots(State(s): S) -> ApiResult {
    ok(s.model.robots())
}

async fn jobs(State(s): S) -> ApiResult {
    ok(s.model.jobs())
}

fn job_id(id: &str) -> Result<Uuid, ApiError> {
    Uuid::parse_str(id).map_err(|e| ApiError::bad(format!("`{}` is not a job id: {e}", clip(id))))
}

fn clip(s: &str) -> String {
    if s.len() <= 80 {
        s.to_string()
    } else {
        let mut end = 80;
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        format!("{}…", &s[..end])
    }
}

async fn job(State(s): S, Path(id): Path<String>) -> ApiResult {
    let id = job_id(&id)?;
    match s.model.job(id) {
        Some(j) => ok(j),
        None => Err(ApiError::not_found(format!("no job {id} is known"))),
    }
}

async fn job_graph(State(s): S, Path(id): Path<String>) -> ApiResult {
    let id = job_id(&id)?;
    let job = s
        .model
        .job(id)
        .ok_or_else(|| ApiError::not_found(format!("no job {id} is known")))?;
    let Some(lib) = &s.tasks else {
        return Err(ApiError(
            StatusCode::SERVICE_UNAVAILABLE,
            s.tasks_problem.clone().unwrap_or_default(),
        ));
    };
    let call = TaskCall::parse(&job.call).map_err(|e| {
        ApiError(
            StatusCode::UNPROCESSABLE_ENTITY,
            format!("job {id}: its call `{}` does not parse: {e}", job.call),
        )
    })?;
    if let Some(d) = s.drawings.lock().unwrap().get(&call.task) {
        return ok(&**d);
    }
    let task = skillmesh_taskmodel::unfold::unfold(lib, &call.task).map_err(|p| {
        ApiError(
            StatusCode::UNPROCESSABLE_ENTITY,
            format!("job {id}: task `{}` does not unfold here: {p}", call.task),
        )
    })?;
    let d = Arc::new(crate::graph::layout(&task));
    s.drawings
        .lock()
        .unwrap()
        .insert(call.task.clone(), d.clone());
    ok(&*d)
}

fn json_body<T: serde::de::DeserializeOwned>(body: &Bytes) -> Result<T, ApiError> {
    if body.len() > MAX_BODY {
        return Err(ApiError(
            StatusCode::PAYLOAD_TOO_LARGE,
            format!(
                "the body has {} bytes; at most {MAX_BODY} are accepted",
                body.len()
            ),
        ));
    }
    serde_json::from_slice(body)
        .map_err(|e| ApiError::bad(format!("the body is not the expected JSON: {e}")))
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ControlBody {
    action: ControlAction,
}

async fn control(State(s): S, Path(id): Path<String>, body: Bytes) -> ApiResult {
    let id = job_id(&id)?;
    if !s.cfg.allow_control {
        return Err(ApiError(
            StatusCode::FORBIDDEN,
            "this dashboard may not control jobs (started without control)".into(),
        ));
    }
    let body: ControlBody = json_body(&body)?;
    if s.model.job(id).is_none() {
        return Err(ApiError::not_found(format!("no job {id} is known")));
    }
    tracing::info!(job = %id, action = ?body.action, "job control from the dashboard");
    let seq = s.model.job_seq(id);
    let view: JobView = s
        .bus
        .query(
            keys::EXECUTOR_CONTROL,
            &JobControl {
                job_id: id,
                action: body.action,
            },
            Duration::from_secs(5),
        )
        .await
        .map_err(|e| {
            ApiError::bus(
                &format!(
                    "job {id}: the executor did not take it (with the secure deploy configs a \
                     denied query goes unanswered: may the dashboard's user send \
                     `skillmesh/executor/control`?)"
                ),
                e,
            )
        })?;
    s.model.job_view_since(&view, seq);
    match s.model.job(id) {
        Some(j) => ok(j),
        None => ok(view),
    }
}

async fn sessions(State(s): S) -> ApiResult {
    ok(s.model.sessions())
}

async fn session(State(s): S, Path(id): Path<String>) -> ApiResult {
    match s.model.session(&id) {
        Some(l) => ok(json!({"session": id, "lines": l})),
        None => Err(ApiError::not_found(format!(
            "no conversation of session `{}` was heard",
            clip(&id)
        ))),
    }
}

async fn kb_index(State(s): S) -> ApiResult {
    let guard = s.kb.read().await;
    let Some(m) = &*guard else {
        return Err(ApiError(
            StatusCode::SERVICE_UNAVAILABLE,
            "the KB service has not answered yet".into(),
        ));
    };
    let kb = m.current();
    let instances: Vec<Value> = kb
        .instance_ids()
        .filter_map(|id| kb.instance(id))
        .map(|i| json!({"id": i.id, "concepts": i.concepts}))
        .collect();
    let concepts: Vec<&str> = kb.concept_names().collect();
    ok(json!({"revision": kb.revision(), "concepts": concepts, "instances": instances}))
}

/// A KB id as the key scheme allows it: no wildcards or separators.
fn kb_name(id: &str) -> Result<&str, ApiError> {
    if id.is_empty()
        || id.len() > 200
        || !id
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'))
    {
        return Err(ApiError::bad(format!(
            "`{}` is not a KB id (letters, digits, `_`, `-`, `.`)",
            clip(id)
        )));
    }
    Ok(id)
}

async fn kb_instance(State(s): S, Path(id): Path<String>) -> ApiResult {
    let id = kb_name(&id)?;
    let v: Value = s
        .bus
        .query(&keys::kb_instance(id), &Empty {}, Duration::from_secs(5))
        .await
        .map_err(|e| ApiError::bus(&format!("instance `{id}`"), e))?;
    ok(v)
}

async fn kb_concept(State(s): S, Path(name): Path<String>) -> ApiResult {
    let name = kb_name(&name)?;
    let v: Value = s
        .bus
        .query(&keys::kb_concept(name), &Empty {}, Duration::from_secs(5))
        .await
        .map_err(|e| ApiError::bus(&format!("concept `{name}`"), e))?;
    ok(v)
}

async fn kb_log(State(s): S) -> ApiResult {
    ok(s.model.kb_log())
}

async fn plans(State(s): S) -> ApiResult {
    ok(s.plans.lock().unwrap().iter().cloned().collect::<Vec<_>>())
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanBody {
    call: String,
}

/// A dry plan with the planner's explanation (`skillmesh plan --explain`); nothing is
/// submitted or reserved.
async fn plan(State(s): S, body: Bytes) -> ApiResult {
    let body: PlanBody = json_body(&body)?;
    let call = TaskCall::parse(&body.call)
        .map_err(|e| ApiError::bad(format!("`{}` is not a task call: {e}", clip(&body.call))))?;
    let reply: PlanReply = s
        .bus
        .query(
            keys::PLANNER_PLAN,
            &PlanRequest {
                call,
                exclude_robots: vec![],
                exhaustive: false,
                reserve: false,
                explain: true,
            },
            Duration::from_secs(60),
        )
        .await
        .map_err(|e| ApiError::bus("the planner", e))?;
    let mut entry = json!({"call": body.call, "at_ms": crate::state::now_ms(), "reply": reply});
    // The graph is drawn from the task library; the plan's copy is large and not shown.
    if let Some(p) = entry.pointer_mut("/reply/plan/graph") {
        *p = Value::Null;
    }
    {
        let mut plans = s.plans.lock().unwrap();
        plans.push_front(entry.clone());
        plans.truncate(PLANS_KEPT);
    }
    ok(entry)
}

async fn bus_recent(State(s): S, uri: axum::http::Uri) -> ApiResult {
    let q = uri.query().unwrap_or("");
    let filter = query_param(q, "filter").unwrap_or_default();
    let limit = match query_param(q, "limit") {
        None => 200,
        Some(l) => l
            .parse::<usize>()
            .map_err(|_| ApiError::bad(format!("`limit` must be a count, got `{}`", clip(&l))))?
            .min(2000),
    };
    ok(s.feed.recent(&filter, limit))
}

type EventStream = std::pin::Pin<Box<dyn Stream<Item = Result<Event, Infallible>> + Send>>;

/// One open live stream, counted while it lives.
struct Slot(Arc<AtomicUsize>);

impl Drop for Slot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

fn take_slot(s: &Shared) -> Result<Slot, ApiError> {
    let n = s.live_streams.fetch_add(1, Ordering::SeqCst);
    let slot = Slot(s.live_streams.clone());
    if n >= s.cfg.max_live_streams {
        return Err(ApiError(
            StatusCode::SERVICE_UNAVAILABLE,
            format!(
                "{} live streams are open already, the most this dashboard serves",
                s.cfg.max_live_streams
            ),
        ));
    }
    Ok(slot)
}

/// Ends a live stream when the dashboard stops; holds its slot until then.
fn until_stopped(s: &Shared, st: EventStream, slot: Slot) -> EventStream {
    let mut stop = s.stop.clone();
    Box::pin(
        st.take_until(async move {
            let _ = stop.wait_for(|x| *x).await;
        })
        .map(move |e| {
            let _held = &slot;
            e
        }),
    )
}

fn live<T: Clone + Send + 'static>(
    rx: broadcast::Receiver<T>,
    to_event: impl Fn(T) -> Option<Event> + Send + 'static,
) -> EventStream {
    Box::pin(stream::unfold((rx, to_event), |(mut rx, f)| async move {
        loop {
            match rx.recv().await {
                Ok(x) => {
                    if let Some(e) = f(x) {
                        return Some((Ok(e), (rx, f)));
                    }
                }
                // Too slow a reader: tell the page to read the state again.
                Err(broadcast::error::RecvError::Lagged(n)) => {
                    let e = Event::default().event("resync").data(n.to_string());
                    return Some((Ok(e), (rx, f)));
                }
                Err(broadcast::error::RecvError::Closed) => return None,
            }
        }
    }))
}

/// Live updates: `robot`, `job`, `line`, `kb` (each a full row) and `resync`.
async fn events(State(s): S) -> Result<impl IntoResponse, ApiError> {
    let slot = take_slot(&s)?;
    let rx = s.model.subscribe();
    let hello = stream::once(async { Ok(Event::default().event("hello").data("{}")) });
    let st: EventStream = Box::pin(hello.chain(live(rx, |u: Update| {
        Some(Event::default().event(u.event).data(u.data.to_string()))
    })));
    Ok(Sse::new(until_stopped(&s, st, slot))
        .keep_alive(KeepAlive::new().interval(Duration::from_secs(15))))
}

/// Live bus traffic whose key contains `filter`.
async fn bus_stream(State(s): S, uri: axum::http::Uri) -> Result<impl IntoResponse, ApiError> {
    let slot = take_slot(&s)?;
    let filter = query_param(uri.query().unwrap_or(""), "filter").unwrap_or_default();
    let rx = s.feed.live.subscribe();
    let hello = stream::once(async { Ok(Event::default().event("hello").data("{}")) });
    let st: EventStream = Box::pin(hello.chain(live(rx, move |e: crate::follow::FeedEntry| {
        if !e.key.contains(&filter) {
            return None;
        }
        Some(
            Event::default()
                .event("bus")
                .data(serde_json::to_string(&e).unwrap_or_default()),
        )
    })));
    Ok(Sse::new(until_stopped(&s, st, slot))
        .keep_alive(KeepAlive::new().interval(Duration::from_secs(15))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_examples() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(b"lead:s3cret"), "bGVhZDpzM2NyZXQ=");
    }

    #[test]
    fn query_parameters_are_decoded() {
        assert_eq!(
            query_param("a=1&filter=robot%2Fx+y", "filter").as_deref(),
            Some("robot/x y")
        );
        assert_eq!(query_param("flag", "flag").as_deref(), Some(""));
        assert_eq!(query_param("a=1", "b"), None);
        assert_eq!(query_param("t=%zz%4", "t").as_deref(), Some("%zz%4"));
    }
}
