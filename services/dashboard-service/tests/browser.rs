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
use skillmesh_proto::executor::{
    JobEvent, JobEventKind, JobState, JobView, NodeState, SubmitReply, SubmitRequest,
};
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

async fn until(mut rx: watch::Receiver<bool>) {
    let _ = rx.wait_for(|s| *s).await;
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

        let nlu = skillmesh_nlu_service::NluConfig {
            tasks_dir: root().join("tasks/mrk40"),
        };
        let (b, s) = (open().await, until(stopped.clone()));
        tasks.push(tokio::spawn(async move {
            if let Err(e) = skillmesh_nlu_service::run(nlu, b, s).await {
                eprintln!("nlu: {e:#}");
            }
        }));
        let dialogue = skillmesh_dialogue_service::DialogueConfig {
            tasks_dir: root().join("tasks/mrk40"),
            default_worker_location: "workbench".into(),
        };
        let (b, s) = (open().await, until(stopped.clone()));
        tasks.push(tokio::spawn(async move {
            if let Err(e) = skillmesh_dialogue_service::run(dialogue, b, s).await {
                eprintln!("dialogue: {e:#}");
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

/// The browser tests measure timings: one at a time.
static BROWSER: tokio::sync::Mutex<()> = tokio::sync::Mutex::const_new(());

fn state_name(s: NodeState) -> String {
    serde_json::to_value(s)
        .unwrap()
        .as_str()
        .unwrap()
        .to_string()
}

fn browser_or_skip(test: &str) -> Option<(PathBuf, PathBuf)> {
    match support::browser() {
        Ok(b) => Some(b),
        Err(why) => {
            if std::env::var_os("SKILLMESH_DASHBOARD_REQUIRE").is_some() {
                panic!("{test}: SKILLMESH_DASHBOARD_REQUIRE is set but {why}");
            }
            // Straight to stderr: the test harness would swallow `eprintln!` of a passing test.
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED {test}: {why}; set SKILLMESH_DASHBOARD_REQUIRE=1 to make this a failure"
            );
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
    let Some((chromium, driver)) =
        browser_or_skip("a_shift_lead_sees_the_fleet_jobs_and_conversations_live")
    else {
        return;
    };
    let mut mesh = Mesh::start("e2e", 10.0).await;
    let url = format!("http://{}/", mesh.dashboard);
    let artifacts = support::target_dir().join("dashboard-artifacts");
    let _one_browser_test_at_a_time = BROWSER.lock().await;
    let browser = Browser::start(&chromium, &driver, "en-US").await;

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
        if !shot
            && v["nodes"]
                .as_object()
                .unwrap()
                .values()
                .any(|s| s == "running")
        {
            browser.screenshot(&artifacts.join("job-running.png")).await;
            shot = true;
        }
        if matches!(
            v["job"].as_str(),
            Some("succeeded" | "failed" | "cancelled" | "exception")
        ) {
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
    browser
        .screenshot(&artifacts.join("job-finished.png"))
        .await;

    // A worker's line, as `skillmesh chat` publishes it, appears in the transcript with
    // the dialogue's answer: what it asks for.
    for svc in ["nlu", "dialogue"] {
        mesh.client
            .wait_alive(&keys::service_alive(svc, "*"), Duration::from_secs(120))
            .await
            .unwrap_or_else(|e| panic!("{svc} did not start: {e}"));
    }
    let said = "Please bring me";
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
    let answer = browser
        .wait_for(
            "the dialogue's answer",
            Duration::from_secs(60),
            "const l = document.querySelector('.session[data-session=\"worker-7\"] .line[data-who=system]'); return l && l.textContent;",
        )
        .await;
    eprintln!("transcript: {said} → {answer}");
    assert!(
        answer.as_str().unwrap().contains("asked for object"),
        "the page says what the dialogue asked for: {answer}"
    );
    browser
        .screenshot(&artifacts.join("conversation.png"))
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

    // The KB: an instance's resolved properties with where each comes from; the live
    // change log has the effects the job wrote.
    browser.goto(&format!("{url}#/kb")).await;
    browser
        .wait_for(
            "the KB's instances",
            Duration::from_secs(10),
            "return !!document.querySelector('#kb-list li[data-id=crystalclear_45mm]');",
        )
        .await;
    browser
        .click("#kb-list li[data-id=crystalclear_45mm]")
        .await;
    let props = browser
        .wait_for(
            "the instance's properties",
            Duration::from_secs(10),
            "const rows = [...document.querySelectorAll('#kb-props tbody tr')].map(r => [...r.children].map(c => c.textContent)); return rows.length > 0 && rows;",
        )
        .await;
    let location = props
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r[0].as_str().unwrap().ends_with("location"))
        .unwrap_or_else(|| panic!("a location row: {props}"));
    assert_eq!(location[1], "\"workbench\"", "{props}");
    assert_eq!(location[2], "on the instance", "{props}");
    assert!(
        props
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r[2].as_str().unwrap().starts_with("from concept")),
        "{props}"
    );
    browser
        .wait_for(
            "the KB change log",
            Duration::from_secs(5),
            "return [...document.querySelectorAll('#kb-log li')].some(l => l.textContent.includes('crystalclear_45mm'));",
        )
        .await;

    // The bus: live traffic, filtered by key.
    browser.goto(&format!("{url}#/bus")).await;
    browser
        .wait_for(
            "bus traffic",
            Duration::from_secs(10),
            "return [...document.querySelectorAll('#bus tbody tr td:nth-child(3)')].some(k => k.textContent.startsWith('skillmesh/executor/events/'));",
        )
        .await;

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
    browser.click("#btn-pause").await;
    browser
        .wait_for(
            "the job paused",
            Duration::from_secs(15),
            "return document.querySelector('#job-state').dataset.state === 'paused' && !document.querySelector('#btn-resume').disabled;",
        )
        .await;
    assert_eq!(mesh.job(job2).await.state, JobState::Paused);
    browser.click("#btn-resume").await;
    browser
        .wait_for(
            "the job resumed",
            Duration::from_secs(15),
            "return document.querySelector('#job-state').dataset.state === 'running';",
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
        .find(|(_, (_, _, r))| {
            !r.iter()
                .any(|x| view2.robots.contains(x) || view.robots.contains(x))
        })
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
            &format!(
                "return document.querySelectorAll({}).length === {};",
                json!(sel.join(",")),
                gone.len()
            ),
        )
        .await;
    let took = t0.elapsed();
    assert!(
        took < Duration::from_secs(2),
        "offline shown after {took:?}"
    );
    eprintln!("adapter {victim} killed: its robots {gone:?} shown offline after {took:?}");
    browser
        .screenshot(&artifacts.join("fleet-offline.png"))
        .await;

    browser.close().await;

    // German UI text for a browser that prefers German.
    let de = Browser::start(&chromium, &driver, "de-DE").await;
    de.goto(&format!("{url}#/fleet")).await;
    let nav = de
        .wait_for(
            "the German page",
            Duration::from_secs(10),
            "return document.documentElement.lang === 'de' && document.querySelectorAll('#robots tbody tr').length > 0 && document.querySelector('#nav-fleet').textContent;",
        )
        .await;
    assert_eq!(nav, "Flotte");
    let offline = de
        .eval("return document.querySelector('#robots tr[data-state=offline] .state').textContent;")
        .await;
    assert_eq!(offline, "offline");
    let idle = de
        .eval("return document.querySelector('#robots tr[data-state=idle] .state').textContent;")
        .await;
    assert_eq!(idle, "frei");
    de.close().await;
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

    // Live streams are bounded.
    let one = dashboard(
        open().await,
        DashboardConfig {
            max_live_streams: 1,
            ..cfg()
        },
        &stopped,
    )
    .await;
    let (held, _) =
        support::open_until(&one, "/api/events", "event: hello", Duration::from_secs(5)).await;
    let r = http(&one, "GET", "/api/bus/stream", &[], None).await;
    assert_eq!(r.status, 503);
    assert!(err(&r).contains("live streams"), "{}", r.body);
    drop(held);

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
    assert_eq!(
        http(&tok, "GET", "/api/robots", &[], None).await.status,
        401
    );
    let r = http(
        &tok,
        "GET",
        "/api/robots",
        &[("Authorization", "Bearer s3cret")],
        None,
    )
    .await;
    assert_eq!(r.status, 200);
    let r = http(&tok, "GET", "/?token=s3cret", &[], None).await;
    assert_eq!(r.status, 200);
    let cookie = r
        .header("set-cookie")
        .expect("a cookie")
        .split(';')
        .next()
        .unwrap()
        .to_string();
    let r = http(&tok, "GET", "/api/robots", &[("Cookie", &cookie)], None).await;
    assert_eq!(r.status, 200);
    assert_eq!(
        http(&tok, "GET", "/?token=wrong", &[], None).await.status,
        401
    );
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
    let r = http(
        &basic,
        "GET",
        "/",
        &[("Authorization", "Basic bGVhZDpzM2NyZXQ=")],
        None,
    )
    .await;
    assert_eq!(r.status, 200);

    let _ = stop.send(true);
    tokio::time::sleep(Duration::from_millis(100)).await;
    router.close().await;
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i]
}

/// CPU seconds this process has used (user + system).
fn cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<f64> = after
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    // Fields 14 and 15 of the whole line; `after` starts at field 3.
    (f.get(11).unwrap_or(&0.0) + f.get(12).unwrap_or(&0.0)) / 100.0
}

fn epoch_ms() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs_f64()
        * 1000.0
}

/// The bench of issue 19: 50 robots and 20 running jobs publishing at 200 messages/s
/// for 10 s, with the page open. Measures the latency of robot updates from the bus to
/// the browser (p50/p99) and the CPU of this process (router, publishers and dashboard
/// together, an upper bound of the dashboard's). Written to
/// `target/dashboard-artifacts/load.json`.
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn the_page_stays_live_with_50_robots_and_20_running_jobs() {
    let Some((chromium, driver)) =
        browser_or_skip("the_page_stays_live_with_50_robots_and_20_running_jobs")
    else {
        return;
    };
    let _one_browser_test_at_a_time = BROWSER.lock().await;
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let open = || async { Bus::open(&BusConfig::client(&ep)).await.unwrap() };
    let (stop, stopped) = watch::channel(false);
    let robots: Vec<String> = (0..50).map(|i| format!("load_{i:02}")).collect();
    let jobs: Vec<Uuid> = (0..20).map(|_| Uuid::new_v4()).collect();

    // The executor's job views (what the dashboard reads once per new job).
    let exec = open().await;
    let known = jobs.clone();
    let _served = exec
        .serve(&keys::executor_job("*"), move |ctx, _: Empty| {
            let known = known.clone();
            async move {
                let id = Uuid::parse_str(ctx.last_chunk())
                    .map_err(|e| skillmesh_proto::ErrorReply::bad_request(e.to_string()))?;
                if !known.contains(&id) {
                    return Err(skillmesh_proto::ErrorReply::new(
                        skillmesh_proto::ErrorCode::NotFound,
                        "no such job",
                    ));
                }
                Ok(JobView {
                    job_id: id,
                    call: "bring_object(object=crystalclear_45mm)".into(),
                    state: JobState::Running,
                    reason: None,
                    session: None,
                    robots: vec![],
                    nodes: vec![],
                    replans: 0,
                    created_ms: epoch_ms() as u64,
                    finished_ms: None,
                })
            }
        })
        .await
        .unwrap();
    let adapters = open().await;
    let mut tokens = vec![];
    for r in &robots {
        tokens.push(adapters.token(&keys::robot_alive(r)).await.unwrap());
    }
    let addr = dashboard(
        open().await,
        DashboardConfig {
            listen_http: "127.0.0.1:0".parse().unwrap(),
            tasks_dir: root().join("tasks/mrk40"),
            ..Default::default()
        },
        &stopped,
    )
    .await;
    let url = format!("http://{addr}/");
    let browser = Browser::start(&chromium, &driver, "en-US").await;
    browser.goto(&format!("{url}#/fleet")).await;
    browser
        .wait_for(
            "50 robots",
            Duration::from_secs(20),
            "return document.querySelectorAll('#robots tbody tr[data-state=idle]').length === 50;",
        )
        .await;
    // A second listener on the page's own origin notes when each robot update arrives.
    browser
        .eval(
            "window.lat = []; const es = new EventSource('api/events'); \
             es.addEventListener('robot', e => { const r = JSON.parse(e.data); \
               if (r.commands_executed > 0) window.lat.push([r.id, r.commands_executed, Date.now()]); }); \
             window.latReady = new Promise(ok => es.addEventListener('hello', ok)); return true;",
        )
        .await;
    browser
        .wait_for(
            "the listener",
            Duration::from_secs(5),
            "return window.lat !== undefined;",
        )
        .await;
    tokio::time::sleep(Duration::from_millis(500)).await;

    let mut sent: HashMap<(String, u64), f64> = HashMap::new();
    let mut seq: HashMap<Uuid, u64> = HashMap::new();
    let cpu0 = cpu_s();
    let t0 = Instant::now();
    let mut tick = tokio::time::interval(Duration::from_millis(50));
    let mut n = 0u64;
    let mut published = 0u64;
    while t0.elapsed() < Duration::from_secs(10) {
        tick.tick().await;
        n += 1;
        // 5 robot states and 5 job events per 50 ms: 100 + 100 messages/s.
        for k in 0..5 {
            let i = ((n * 5 + k) % 50) as usize;
            let count = n * 5 + k;
            let st = skillmesh_proto::robot::RobotState {
                robot: robots[i].clone(),
                robot_type: "LoadBot".into(),
                location: format!("cell_{}", count % 7),
                busy: count & 1 == 0,
                current_command: None,
                commands_executed: count,
            };
            sent.insert((robots[i].clone(), count), epoch_ms());
            adapters
                .publish(&keys::robot_state(&robots[i]), &st)
                .await
                .unwrap();
            let j = jobs[((n * 5 + k) % 20) as usize];
            let s = seq.entry(j).or_insert(0);
            *s += 1;
            let ev = JobEvent {
                job_id: j,
                seq: *s,
                session: None,
                kind: JobEventKind::Node {
                    node_id: format!("fetch/step_{}", *s % 12),
                    state: if *s & 1 == 0 {
                        NodeState::Finished
                    } else {
                        NodeState::Running
                    },
                    robot: Some(robots[(*s % 50) as usize].clone()),
                    skill: Some("move".into()),
                    outcome: None,
                    command_id: None,
                },
            };
            exec.publish(&keys::executor_events(&j.to_string()), &ev)
                .await
                .unwrap();
            published += 2;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_s() - cpu0;
    tokio::time::sleep(Duration::from_secs(1)).await;
    let got = browser.eval("return window.lat;").await;
    let mut lat: Vec<f64> = got
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|x| {
            let key = (x[0].as_str()?.to_string(), x[1].as_u64()?);
            Some(x[2].as_f64()? - sent.get(&key)?)
        })
        .collect();
    lat.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let robot_updates = sent.len();
    let received = lat.len();
    let (p50, p99, max) = (
        percentile(&lat, 0.5),
        percentile(&lat, 0.99),
        lat.last().copied().unwrap_or(f64::NAN),
    );

    // Still live and right: every job shown running, the table holds every robot.
    browser.goto(&format!("{url}#/jobs")).await;
    browser
        .wait_for(
            "20 running jobs",
            Duration::from_secs(10),
            "return document.querySelectorAll('#jobs tbody tr[data-state=running]').length === 20;",
        )
        .await;
    browser.goto(&format!("{url}#/job/{}", jobs[0])).await;
    browser
        .wait_for(
            "a job's graph under load",
            Duration::from_secs(10),
            "return document.querySelectorAll('#graph g.node').length > 3;",
        )
        .await;
    let report = json!({
        "robots": 50, "running_jobs": 20,
        "messages_per_s": (published as f64 / wall).round(),
        "robot_updates_sent": robot_updates, "robot_updates_seen_by_browser": received,
        "bus_to_browser_ms": {"p50": p50, "p99": p99, "max": max},
        "process_cpu_percent_of_one_core": (cpu / wall * 100.0).round(),
        "note": "CPU is of the whole test process: router, publishers and dashboard",
    });
    eprintln!("dashboard load: {report}");
    let artifacts = support::target_dir().join("dashboard-artifacts");
    std::fs::create_dir_all(&artifacts).unwrap();
    std::fs::write(
        artifacts.join("load.json"),
        serde_json::to_string_pretty(&report).unwrap(),
    )
    .unwrap();
    browser.screenshot(&artifacts.join("load-job.png")).await;
    browser.close().await;

    assert!(
        received as f64 >= robot_updates as f64 * 0.99,
        "the browser saw {received} of {robot_updates} robot updates"
    );
    assert!(p99 < 1000.0, "bus → browser p99 {p99:.0} ms");
    let _ = stop.send(true);
    drop(tokens);
    adapters.close().await;
    exec.close().await;
    router.close().await;
}
