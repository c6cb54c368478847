//! The dashboard end to end: a real mesh in-process (router, KB, planner, executor, one
//! simulated adapter per MRK4.0 robot type, each on its own Zenoh session on loopback),
//! the dashboard on a free port, and a real headless Chromium driven over WebDriver
//! (Debian's chromium + chromium-driver). What is asserted is what a shift lead sees.
//!
//! The browser test skips with a message when Chromium is missing and
//! `SKILLMESH_DASHBOARD_REQUIRE` is unset; CI sets it. The HTTP test needs no browser.

mod support;

use serde_json::json;
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_dashboard_service::{Dashboard, DashboardConfig, HttpAuth};
use skillmesh_proto::dialogue::UserUtterance;
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState, JobView, NodeState, SubmitReply, SubmitRequest};
use skillmesh_proto::planner::{PlanReply, PlanRequest};
use skillmesh_proto::{keys, Empty, TaskCall};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use support::{http, read_until, Browser};
use tokio::sync::watch;
use tokio::task::JoinHandle;
use uuid::Uuid;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn until(mut rx: watch::Receiver<bool>) -> impl std::future::Future<Output = ()> + Send {
    async move {
        let _ = rx.wait_for(|s| *s).await;
    }
}

/// A whole mesh in this process.
struct Mesh {
    router: Bus,
    client: Bus,
    stop: watch::Sender<bool>,
    tasks: Vec<JoinHandle<()>>,
    /// Robot type → (its adapter's own session, its task, its robots).
    adapters: BTreeMap<String, (Bus, JoinHandle<()>, Vec<String>)>,
    dashboard: String,
    dir: PathBuf,
}

impl Mesh {
    async fn start(name: &str, sim_speed: f64) -> Mesh {
        let ep = free_tcp_endpoint();
        let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
        let open = || async { Bus::open(&BusConfig::client(&ep)).await.unwrap() };
        let dir = std::env::temp_dir().join(format!("dashboard-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (stop, stopped) = watch::channel(false);
        let mut tasks = vec![];

        let kb = skillmesh_kb_service::KbServiceConfig {
            kb_dir: root().join("kb/mrk40"),
            state_dir: dir.join("kb"),
        };
        let (b, s) = (open().await, until(stopped.clone()));
        tasks.push(tokio::spawn(async move {
            if let Err(e) = skillmesh_kb_service::run(kb, b, s).await {
                eprintln!("kb: {e:#}");
            }
        }));
        let client = open().await;
        let mirror = skillmesh_kb_mirror::KbMirror::connect(&client, Duration::from_secs(30))
            .await
            .expect("the KB service answers");
        let kb = mirror.current();
        let mut types: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for r in kb.robots() {
            let t = kb.instance(&r).unwrap().concepts[0].clone();
            types.entry(t).or_default().push(r);
        }
        drop(mirror);

        let mut adapters = BTreeMap::new();
        for (t, robots) in types {
            let mut cfg = skillmesh_sim_robots::SimConfig::new(&t);
            cfg.sim_speed = sim_speed;
            let b = open().await;
            let s = until(stopped.clone());
            let bc = b.clone();
            let name = t.clone();
            let task = tokio::spawn(async move {
                if let Err(e) = skillmesh_sim_robots::run(cfg, bc, s).await {
                    eprintln!("sim {name}: {e}");
                }
            });
            adapters.insert(t, (b, task, robots));
        }

        let planner = skillmesh_planner_service::PlannerConfig {
            tasks_dir: root().join("tasks/mrk40"),
            cost: Default::default(),
            robot_deadline: Duration::from_secs(2),
        };
        let (b, s) = (open().await, until(stopped.clone()));
        tasks.push(tokio::spawn(async move {
            if let Err(e) = skillmesh_planner_service::run(planner, b, s).await {
                eprintln!("planner: {e:#}");
            }
        }));
        let exec = skillmesh_executor_service::ExecutorConfig {
            state_dir: dir.join("executor"),
            ..Default::default()
        };
        let (b, s) = (open().await, until(stopped.clone()));
        tasks.push(tokio::spawn(async move {
            if let Err(e) = skillmesh_executor_service::run(exec, b, s).await {
                eprintln!("executor: {e:#}");
            }
        }));

        let cfg = DashboardConfig {
            listen_http: "127.0.0.1:0".parse().unwrap(),
            tasks_dir: root().join("tasks/mrk40"),
            ..Default::default()
        };
        let dash = Dashboard::start(cfg, open().await).await.unwrap();
        let dashboard = dash.local_addr().to_string();
        let s = until(stopped.clone());
        tasks.push(tokio::spawn(async move {
            if let Err(e) = dash.serve(s).await {
                eprintln!("dashboard: {e:#}");
            }
        }));

        for svc in ["planner", "executor", "dashboard"] {
            client
                .wait_alive(&keys::service_alive(svc, "*"), Duration::from_secs(60))
                .await
                .unwrap_or_else(|e| panic!("{svc} did not start: {e}"));
        }
        Mesh {
            router,
            client,
            stop,
            tasks,
            adapters,
            dashboard,
            dir,
        }
    }

    fn robots(&self) -> Vec<String> {
        let mut v: Vec<String> = self
            .adapters
            .values()
            .flat_map(|(_, _, r)| r.clone())
            .collect();
        v.sort();
        v
    }

    /// Plans and submits like `skillmesh run`; returns the job id.
    async fn run(&self, call: &str) -> Uuid {
        let reply: PlanReply = self
            .client
            .query(
                keys::PLANNER_PLAN,
                &PlanRequest {
                    call: TaskCall::parse(call).unwrap(),
                    exclude_robots: vec![],
                    exhaustive: false,
                    reserve: true,
                    explain: false,
                },
                Duration::from_secs(60),
            )
            .await
            .unwrap();
        let PlanReply::Planned { plan, .. } = reply else {
            panic!("{call} was refused: {reply:?}")
        };
        let r: SubmitReply = self
            .client
            .query(
                keys::EXECUTOR_SUBMIT,
                &SubmitRequest { plan: *plan },
                Duration::from_secs(20),
            )
            .await
            .unwrap();
        r.job_id
    }

    async fn job(&self, id: Uuid) -> JobView {
        self.client
            .query(
                &keys::executor_job(&id.to_string()),
                &Empty {},
                Duration::from_secs(5),
            )
            .await
            .unwrap()
    }

    /// Like `kill -9` of an adapter process: its session goes, its tokens with it.
    async fn kill_adapter(&mut self, robot_type: &str) -> Vec<String> {
        let (bus, task, robots) = self.adapters.remove(robot_type).unwrap();
        task.abort();
        bus.close().await;
        robots
    }

    async fn stop(self) {
        let _ = self.stop.send(true);
        for (_, (_, t, _)) in self.adapters {
            let _ = tokio::time::timeout(Duration::from_secs(5), t).await;
        }
        for t in self.tasks {
            let _ = tokio::time::timeout(Duration::from_secs(5), t).await;
        }
        self.client.close().await;
        self.router.close().await;
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn state_name(s: NodeState) -> String {
    serde_json::to_value(s).unwrap().as_str().unwrap().to_string()
}

fn browser_or_skip(test: &str) -> Option<(PathBuf, PathBuf)> {
    match support::browser() {
        Ok(b) => Some(b),
        Err(why) => {
            if std::env::var_os("SKILLMESH_DASHBOARD_REQUIRE").is_some() {
                panic!("{test}: SKILLMESH_DASHBOARD_REQUIRE is set but {why}");
            }
            eprintln!("SKIPPED {test}: {why}");
            None
        }
    }
}

/// The graph's node states and the job's state as the page shows them.
const PAGE_JOB: &str = r#"
const nodes = {};
for (const g of document.querySelectorAll('#graph g.node[data-state]')) nodes[g.dataset.node] = g.dataset.state;
return {job: document.querySelector('#job-state').dataset.state || null, nodes,
        drawn: document.querySelectorAll('#graph g.node').length};
"#;

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn a_shift_lead_sees_the_fleet_jobs_and_conversations_live() {
    let Some((chromium, driver)) = browser_or_skip("a_shift_lead_sees_the_fleet_jobs_and_conversations_live") else {
        return;
    };
    let mut mesh = Mesh::start("e2e", 10.0).await;
    let url = format!("http://{}/", mesh.dashboard);
    let artifacts = support::target_dir().join("dashboard-artifacts");
    let browser = Browser::start(&chromium, &driver).await;

    // The fleet: every robot of the KB, online and idle.
    let robots = mesh.robots();
    assert_eq!(robots.len(), 7, "{robots:?}");
    browser.goto(&format!("{url}#/fleet")).await;
    let script = format!(
        "return document.querySelectorAll('#robots tbody tr[data-state=idle]').length === {} && [...document.querySelectorAll('#robots tbody tr')].map(r => r.dataset.robot);",
        robots.len()
    );
    let shown = browser
        .wait_for("every robot idle", Duration::from_secs(30), &script)
        .await;
    assert_eq!(shown, json!(robots));
    let types = browser
        .eval("return [...document.querySelectorAll('#robots tbody tr td:nth-child(2)')].map(t => t.textContent).filter(Boolean).length;")
        .await;
    assert_eq!(types, json!(robots.len()), "every robot shows its type");
    browser.screenshot(&artifacts.join("fleet.png")).await;

    // A job started like `skillmesh run`: it appears, its graph lights up node by node.
    let events = mesh
        .client
        .subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY)
        .await
        .unwrap();
    let job = mesh.run("bring_object(object=crystalclear_45mm)").await;
    browser.goto(&format!("{url}#/jobs")).await;
    browser
        .wait_for(
            "the job in the job table",
            Duration::from_secs(10),
            &format!("return !!document.querySelector('#jobs tr[data-job=\"{job}\"]');"),
        )
        .await;
    browser.goto(&format!("{url}#/job/{job}")).await;
    browser
        .wait_for(
            "the job's graph",
            Duration::from_secs(10),
            "return document.querySelectorAll('#graph g.node').length > 3;",
        )
        .await;
    let start = Instant::now();
    let mut first_running: HashMap<String, Duration> = HashMap::new();
    let mut first_finished: HashMap<String, Duration> = HashMap::new();
    let mut shot = false;
    let page = loop {
        let v = browser.eval(PAGE_JOB).await;
        let t = start.elapsed();
        for (node, st) in v["nodes"].as_object().unwrap() {
            match st.as_str().unwrap() {
                "running" => {
                    first_running.entry(node.clone()).or_insert(t);
                }
                "finished" => {
                    first_finished.entry(node.clone()).or_insert(t);
                }
                _ => {}
            }
        }
        if !shot && v["nodes"].as_object().unwrap().values().any(|s| s == "running") {
            browser.screenshot(&artifacts.join("job-running.png")).await;
            shot = true;
        }
        if matches!(v["job"].as_str(), Some("succeeded" | "failed" | "cancelled" | "exception")) {
            break v;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the job did not end on the page: {v}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    // What the executor says, and in which order its robot nodes finished on the bus.
    let view = mesh.job(job).await;
    assert_eq!(view.state, JobState::Succeeded, "{view:?}");
    assert_eq!(page["job"], "succeeded");
    let mut bus_order = vec![];
    while let Some(i) = events.try_recv() {
        let Ok(ev) = i.msg else { continue };
        if ev.job_id != job {
            continue;
        }
        if let JobEventKind::Node {
            node_id,
            state: NodeState::Finished,
            robot: Some(_),
            ..
        } = ev.kind
        {
            bus_order.push(node_id);
        }
    }
    assert!(!bus_order.is_empty(), "robot nodes ran");
    for n in &view.nodes {
        if page["nodes"].get(&n.node_id).is_some() {
            assert_eq!(
                page["nodes"][&n.node_id],
                json!(state_name(n.state)),
                "node {} on the page vs `skillmesh job {job} --json`",
                n.node_id
            );
        }
    }
    let robot_nodes: Vec<&String> = bus_order.iter().collect();
    assert!(
        robot_nodes.iter().any(|n| first_running.contains_key(*n)),
        "a robot node was seen running: {first_running:?}"
    );
    for n in &robot_nodes {
        let f = first_finished
            .get(*n)
            .unwrap_or_else(|| panic!("{n} was never shown finished"));
        if let Some(r) = first_running.get(*n) {
            assert!(r <= f, "{n}: running shown after finished");
        }
    }
    for w in robot_nodes.windows(2) {
        assert!(
            first_finished[w[0]] <= first_finished[w[1]],
            "{} finished before {} on the bus but not on the page",
            w[0],
            w[1]
        );
    }
    assert!(shot, "a running node was seen on the page");
    browser.screenshot(&artifacts.join("job-finished.png")).await;

    // A worker's line, as `skillmesh chat` publishes it, appears in the transcript.
    let said = "Please bring me the EdelGold B-";
    mesh.client
        .publish(
            &keys::dialogue_user("worker-7"),
            &UserUtterance {
                text: said.into(),
                lang: Some("en".into()),
                asr_confidence: None,
                worker_location: Some("workbench".into()),
                utterance_id: Some(Uuid::new_v4()),
            },
        )
        .await
        .unwrap();
    browser.goto(&format!("{url}#/talk")).await;
    browser
        .wait_for(
            "the worker's line",
            Duration::from_secs(10),
            &format!("return [...document.querySelectorAll('.session[data-session=\"worker-7\"] .line[data-who=worker] .text')].some(t => t.textContent === {});", json!(said)),
        )
        .await;

    // The planner's explanation of a dry plan.
    browser.goto(&format!("{url}#/plans")).await;
    browser
        .eval("document.querySelector('#plan-call').value = 'bring_object(object=edelgold_b_minus)'; return true;")
        .await;
    browser.click("#plan-go").await;
    let plan = browser
        .wait_for(
            "an explained plan",
            Duration::from_secs(60),
            "const p = document.querySelector('#plans .plan'); return p && p.textContent.includes('bring_object') && p.textContent;",
        )
        .await;
    assert!(plan.as_str().unwrap().contains("Chosen"), "{plan}");

    // Cancel from the page cancels the job at the executor.
    let job2 = mesh.run("inspect_object(object=edelgold_b_minus)").await;
    browser.goto(&format!("{url}#/job/{job2}")).await;
    browser
        .wait_for(
            "a running node of the second job",
            Duration::from_secs(30),
            "return !!document.querySelector('#graph g.node[data-state=running]');",
        )
        .await;
    browser.click("#btn-cancel").await;
    browser
        .wait_for(
            "the job cancelled",
            Duration::from_secs(30),
            "return document.querySelector('#job-state').dataset.state === 'cancelled';",
        )
        .await;
    let view2 = mesh.job(job2).await;
    assert_eq!(view2.state, JobState::Cancelled, "{view2:?}");

    // Killing an adapter marks its robots offline within 2 s.
    browser.goto(&format!("{url}#/fleet")).await;
    browser
        .wait_for(
            "the fleet again",
            Duration::from_secs(10),
            "return document.querySelectorAll('#robots tbody tr').length > 0;",
        )
        .await;
    let victim = mesh
        .adapters
        .iter()
        .find(|(_, (_, _, r))| !r.iter().any(|x| view2.robots.contains(x) || view.robots.contains(x)))
        .map(|(t, _)| t.clone())
        .unwrap();
    let t0 = Instant::now();
    let gone = mesh.kill_adapter(&victim).await;
    let sel: Vec<String> = gone
        .iter()
        .map(|r| format!("#robots tr[data-robot=\"{r}\"][data-state=offline]"))
        .collect();
    browser
        .wait_for(
            "the killed adapter's robots offline",
            Duration::from_secs(5),
            &format!("return document.querySelectorAll({}).length === {};", json!(sel.join(",")), gone.len()),
        )
        .await;
    let took = t0.elapsed();
    assert!(took < Duration::from_secs(2), "offline shown after {took:?}");
    eprintln!("adapter {victim} killed: its robots {gone:?} shown offline after {took:?}");
    browser.screenshot(&artifacts.join("fleet-offline.png")).await;

    browser.close().await;
    mesh.stop().await;
}

async fn dashboard(bus: Bus, cfg: DashboardConfig, stop: &watch::Receiver<bool>) -> String {
    let d = Dashboard::start(cfg, bus).await.unwrap();
    let addr = d.local_addr().to_string();
    let s = until(stop.clone());
    tokio::spawn(async move { d.serve(s).await.unwrap() });
    addr
}

#[tokio::test(flavor = "multi_thread")]
async fn bad_http_input_gets_a_clear_4xx_and_changes_nothing() {
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let open = || async { Bus::open(&BusConfig::client(&ep)).await.unwrap() };
    let (stop, stopped) = watch::channel(false);
    let cfg = || DashboardConfig {
        listen_http: "127.0.0.1:0".parse().unwrap(),
        tasks_dir: root().join("tasks/mrk40"),
        ..Default::default()
    };
    let a = dashboard(open().await, cfg(), &stopped).await;
    let a = a.as_str();
    let err = |r: &support::Reply| r.json()["error"].as_str().unwrap_or("").to_string();

    let r = http(a, "GET", "/", &[], None).await;
    assert_eq!(r.status, 200);
    assert!(r.header("content-type").unwrap().starts_with("text/html"));
    assert!(r.body.contains("app.js"));
    let r = http(a, "GET", "/app.js", &[], None).await;
    assert_eq!(r.status, 200);
    assert!(r.body.contains("EventSource"));

    let unknown = Uuid::new_v4();
    let r = http(a, "GET", &format!("/api/jobs/{unknown}"), &[], None).await;
    assert_eq!(r.status, 404);
    assert!(err(&r).contains(&unknown.to_string()), "{}", r.body);
    let r = http(a, "GET", &format!("/api/jobs/{unknown}/graph"), &[], None).await;
    assert_eq!(r.status, 404);
    let r = http(a, "GET", "/api/jobs/not-a-job", &[], None).await;
    assert_eq!(r.status, 400);
    assert!(err(&r).contains("not a job id"), "{}", r.body);

    let huge = format!("/api/robots?filter={}", "x".repeat(20_000));
    let r = http(a, "GET", &huge, &[], None).await;
    assert_eq!(r.status, 414, "{}", r.body);
    assert!(err(&r).contains("at most"), "{}", r.body);

    let r = http(a, "DELETE", "/api/jobs", &[], None).await;
    assert_eq!(r.status, 405);
    assert!(err(&r).contains("DELETE is not allowed"), "{}", r.body);
    let r = http(a, "GET", &format!("/api/jobs/{unknown}/control"), &[], None).await;
    assert_eq!(r.status, 405);
    let r = http(a, "PUT", "/", &[], None).await;
    assert_eq!(r.status, 405);

    let control = format!("/api/jobs/{unknown}/control");
    let r = http(a, "POST", &control, &[], Some("cancel please")).await;
    assert_eq!(r.status, 400);
    assert!(err(&r).contains("not the expected JSON"), "{}", r.body);
    let r = http(a, "POST", &control, &[], Some(r#"{"action":"explode"}"#)).await;
    assert_eq!(r.status, 400);
    assert!(err(&r).contains("explode"), "{}", r.body);
    let big = format!(r#"{{"action":"cancel","x":"{}"}}"#, "y".repeat(40_000));
    let r = http(a, "POST", &control, &[], Some(&big)).await;
    assert_eq!(r.status, 413, "{}", r.body);
    let r = http(a, "POST", &control, &[], Some(r#"{"action":"cancel"}"#)).await;
    assert_eq!(r.status, 404);
    assert!(err(&r).contains("no job"), "{}", r.body);

    let r = http(a, "POST", "/api/plans", &[], Some(r#"{"call":"((("}"#)).await;
    assert_eq!(r.status, 400);
    assert!(err(&r).contains("not a task call"), "{}", r.body);
    let r = http(a, "GET", "/api/kb/instance/a*b", &[], None).await;
    assert_eq!(r.status, 400);
    let r = http(a, "GET", "/api/bus?limit=lots", &[], None).await;
    assert_eq!(r.status, 400);
    let r = http(a, "GET", "/api/sessions/nobody", &[], None).await;
    assert_eq!(r.status, 404);
    let r = http(a, "GET", "/etc/passwd", &[], None).await;
    assert_eq!(r.status, 404);
    assert!(r.header("x-content-type-options").is_some());

    // Nothing changed, and the live stream still opens.
    let r = http(a, "GET", "/api/jobs", &[], None).await;
    assert_eq!((r.status, r.json()), (200, json!([])));
    let sse = read_until(a, "/api/events", "event: hello", Duration::from_secs(5)).await;
    assert!(sse.contains("text/event-stream"), "{sse}");

    // A dashboard without control refuses it; one with a token or basic auth asks for it.
    let ro = dashboard(
        open().await,
        DashboardConfig {
            allow_control: false,
            ..cfg()
        },
        &stopped,
    )
    .await;
    let r = http(&ro, "POST", &control, &[], Some(r#"{"action":"cancel"}"#)).await;
    assert_eq!(r.status, 403);
    let tok = dashboard(
        open().await,
        DashboardConfig {
            auth: Some(HttpAuth::Token("s3cret".into())),
            ..cfg()
        },
        &stopped,
    )
    .await;
    assert_eq!(http(&tok, "GET", "/api/robots", &[], None).await.status, 401);
    let r = http(&tok, "GET", "/api/robots", &[("Authorization", "Bearer s3cret")], None).await;
    assert_eq!(r.status, 200);
    let r = http(&tok, "GET", "/?token=s3cret", &[], None).await;
    assert_eq!(r.status, 200);
    let cookie = r.header("set-cookie").expect("a cookie").split(';').next().unwrap().to_string();
    let r = http(&tok, "GET", "/api/robots", &[("Cookie", &cookie)], None).await;
    assert_eq!(r.status, 200);
    assert_eq!(http(&tok, "GET", "/?token=wrong", &[], None).await.status, 401);
    let basic = dashboard(
        open().await,
        DashboardConfig {
            auth: Some(HttpAuth::Basic {
                user: "lead".into(),
                password: "s3cret".into(),
            }),
            ..cfg()
        },
        &stopped,
    )
    .await;
    let r = http(&basic, "GET", "/", &[], None).await;
    assert_eq!(r.status, 401);
    assert!(r.header("www-authenticate").unwrap().starts_with("Basic"));
    let r = http(&basic, "GET", "/", &[("Authorization", "Basic bGVhZDpzM2NyZXQ=")], None).await;
    assert_eq!(r.status, 200);

    let _ = stop.send(true);
    tokio::time::sleep(Duration::from_millis(100)).await;
    router.close().await;
}

