//! `skillmesh bench nlu`: per world (every `tasks/<w>/` with `eval/` and a `kb/<w>/`), the
//! engine's and a TF-IDF baseline's figures on every held-out set (marked tuned-against or
//! never-tuned), training time, parse latency in-process and over the bus, and memory.
//!
//! In-process: the model trained from `tasks/<scenario>` + `kb/<scenario>` parses the
//! held-out sentences (`tasks/<scenario>/eval/*.yaml`) round-robin. Over the bus: an
//! embedded router, the KB service and the NLU service run in this process, each with its
//! own Zenoh session on loopback TCP, and a client session queries `skillmesh/nlu/parse`
//! one request after the other, so the figure is the round trip a dialogue session sees.

use serde_json::json;
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_nlu::{eval::load_cases, evaluate, Baseline, EvalCase, Lang, Model, Prediction};
use skillmesh_proto::keys;
use skillmesh_proto::nlu::{ParseReply, ParseRequest};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use tokio::sync::watch;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON (the only form of this benchmark's report).
    #[arg(long)]
    pub json: bool,
    /// Folder holding `tasks/` and `kb/` (default: the source checkout, else `.`).
    #[arg(long)]
    pub root: Option<PathBuf>,
    /// Training runs per scenario (the report gives the median and the fastest).
    #[arg(long, default_value_t = 5)]
    pub train_runs: usize,
    /// In-process parses per scenario.
    #[arg(long, default_value_t = 5000)]
    pub parses: usize,
    /// Parses over the bus (mrk40).
    #[arg(long, default_value_t = 500)]
    pub bus_parses: usize,
}

/// The worlds: every `tasks/<name>/` with an `eval/` folder and a `kb/<name>/`.
fn worlds(root: &Path) -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(root.join("tasks"))
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("eval").is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| root.join("kb").join(n).is_dir())
        .collect();
    out.sort();
    out
}

/// p50/p99/max/mean of latencies in microseconds.
fn percentiles(mut us: Vec<f64>) -> serde_json::Value {
    if us.is_empty() {
        return json!(null);
    }
    us.sort_by(f64::total_cmp);
    let at = |q: f64| us[((us.len() as f64 - 1.0) * q).round() as usize];
    let mean = us.iter().sum::<f64>() / us.len() as f64;
    json!({
        "count": us.len(),
        "p50_us": round(at(0.5)),
        "p99_us": round(at(0.99)),
        "max_us": round(*us.last().unwrap()),
        "mean_us": round(mean),
    })
}

fn round(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// A field of /proc/self/status in KiB (`VmRSS`, `VmHWM`); None off Linux.
fn proc_status_kib(field: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with(field) && l[field.len()..].starts_with(':'))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// One held-out file and whether anything was tuned while looking at it (its header line
/// `# tuned: never` or `# tuned: against`).
struct EvalSet {
    file: String,
    tuned: &'static str,
    cases: Vec<EvalCase>,
}

fn eval_sets(dir: &Path) -> anyhow::Result<Vec<EvalSet>> {
    let files = crate::bench_mesh::yaml_files(dir)?;
    let mut sets = vec![];
    for f in files {
        let text = std::fs::read_to_string(&f)?;
        let cases = load_cases(&text).map_err(|e| anyhow::anyhow!("{}: {e}", f.display()))?;
        let tuned = match text.lines().find(|l| l.starts_with("# tuned:")) {
            Some(l) if l.contains("never") => "never",
            Some(l) if l.contains("against") => "against",
            _ => "unmarked",
        };
        sets.push(EvalSet {
            file: f.file_name().unwrap().to_string_lossy().into_owned(),
            tuned,
            cases,
        });
    }
    anyhow::ensure!(
        sets.iter().any(|s| !s.cases.is_empty()),
        "{}: no held-out sentences",
        dir.display()
    );
    Ok(sets)
}

fn held_out(dir: &Path) -> anyhow::Result<Vec<EvalCase>> {
    Ok(eval_sets(dir)?.into_iter().flat_map(|s| s.cases).collect())
}

/// The figures of one parser on one set, overall and per language (each sentence parsed once).
fn figures(cases: &[EvalCase], parse: &mut dyn FnMut(&str) -> Prediction) -> serde_json::Value {
    let said: std::collections::HashMap<&str, Prediction> = cases
        .iter()
        .map(|c| (c.text.as_str(), parse(&c.text)))
        .collect();
    let one = |cases: &[EvalCase]| {
        let r = evaluate(cases, |t| said[t].clone());
        json!({
            "sentences": r.total,
            "intent_accuracy": round3(r.intent_accuracy),
            "entity_exact_rate": round3(r.entity_exact_rate),
            "none_recall": r.none_recall.map(round3),
            "unknown_recall": r.unknown_recall.map(round3),
            "right_confident_rate": round3(r.right_confident_rate),
            "wrong_confident_rate": round3(r.wrong_confident_rate),
            "ece": round3(r.ece),
        })
    };
    let mut out = one(cases);
    for lang in Lang::ALL {
        let part: Vec<EvalCase> = cases
            .iter()
            .filter(|c| c.lang == Some(lang))
            .cloned()
            .collect();
        if !part.is_empty() {
            out[lang.code()] = one(&part);
        }
    }
    out
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// Trains `runs` times from the real tasks and KB, then parses held-out sentences.
fn scenario(root: &Path, name: &str, a: &Args) -> anyhow::Result<(serde_json::Value, Model)> {
    let tasks_dir = root.join("tasks").join(name);
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&tasks_dir)
        .map_err(|p| anyhow::anyhow!("{}: {p}", tasks_dir.display()))?;
    let kb_dir = root.join("kb").join(name);
    let kb = skillmesh_ontology::fs::load_dir(&kb_dir).map_err(|e| {
        anyhow::anyhow!(
            "{}: {}",
            kb_dir.display(),
            e.first().map(|e| e.to_string()).unwrap_or_default()
        )
    })?;
    let t = Instant::now();
    let spec = skillmesh_world::corpus_spec(&lib, &kb);
    let corpus_ms = t.elapsed().as_secs_f64() * 1000.0;
    let mut train_ms = vec![];
    let mut model = None;
    for _ in 0..a.train_runs.max(1) {
        let t = Instant::now();
        let m = Model::train(&spec).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        train_ms.push(t.elapsed().as_secs_f64() * 1000.0);
        model = Some(m);
    }
    let model = model.expect("at least one training run");
    train_ms.sort_by(f64::total_cmp);

    let t = Instant::now();
    let baseline = Baseline::train(&spec).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    let baseline_train_ms = t.elapsed().as_secs_f64() * 1000.0;
    let sets = eval_sets(&tasks_dir.join("eval"))?;
    let mut set_reports = vec![];
    for set in &sets {
        let engine = figures(&set.cases, &mut |t| Prediction::of(&model.parse(t, None)));
        let base = figures(&set.cases, &mut |t| {
            let p = baseline.parse(t);
            Prediction {
                intent: p.intent,
                confidence: p.confidence,
                entities: p.entities,
                ..Default::default()
            }
        });
        let beats = |k: &str| engine[k].as_f64() > base[k].as_f64();
        set_reports.push(json!({
            "file": set.file,
            "tuned": set.tuned,
            "engine": engine,
            "baseline": base,
            "engine_beats_baseline": { "intent": beats("intent_accuracy"), "entities": beats("entity_exact_rate") },
        }));
    }
    let cases: Vec<EvalCase> = sets.iter().flat_map(|s| s.cases.clone()).collect();
    let mut lat = Vec::with_capacity(a.parses);
    for i in 0..a.parses {
        let text = &cases[i % cases.len()].text;
        let t = Instant::now();
        let p = model.parse(text, None);
        lat.push(t.elapsed().as_secs_f64() * 1e6);
        std::hint::black_box(p);
    }
    let model_bytes = serde_json::to_vec(&model).map(|v| v.len()).unwrap_or(0);
    Ok((
        json!({
            "intents": model.intents().len(),
            "slot_values": spec.intents.iter().flat_map(|i| &i.slots).map(|s| s.values.len()).sum::<usize>(),
            "training_sentences": model.stats.sentences,
            "corpus_ms": round(corpus_ms),
            "train_ms_median": round(train_ms[train_ms.len() / 2]),
            "train_ms_min": round(train_ms[0]),
            "train_runs": train_ms.len(),
            "model_json_bytes": model_bytes,
            "baseline_train_ms": round(baseline_train_ms),
            "eval_sets": set_reports,
            "parse_in_process": percentiles(lat),
        }),
        model,
    ))
}

/// The NLU service (with the KB service it mirrors) in this process; `bus_parses` sequential
/// parse queries from a client session.
async fn over_the_bus(root: &Path, a: &Args) -> anyhow::Result<serde_json::Value> {
    let endpoint = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&endpoint)).await?;
    let open = || async { Bus::open(&BusConfig::client(&endpoint)).await };
    let scratch = std::env::temp_dir().join(format!("skillmesh-bench-nlu-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let (stop_tx, stop_rx) = watch::channel(false);
    let stopped = |mut rx: watch::Receiver<bool>| async move {
        let _ = rx.wait_for(|s| *s).await;
    };
    let mut tasks = vec![];
    let kb_cfg = skillmesh_kb_service::KbServiceConfig {
        kb_dir: root.join("kb/mrk40"),
        state_dir: scratch.join("kb"),
    };
    let kb_bus = open().await?;
    tasks.push(tokio::spawn({
        let s = stopped(stop_rx.clone());
        async move {
            if let Err(e) = skillmesh_kb_service::run(kb_cfg, kb_bus, s).await {
                eprintln!("bench: kb: {e}");
            }
        }
    }));
    let nlu_cfg = skillmesh_nlu_service::NluConfig {
        tasks_dir: root.join("tasks/mrk40"),
    };
    let nlu_bus = open().await?;
    let started = Instant::now();
    tasks.push(tokio::spawn({
        let s = stopped(stop_rx.clone());
        async move {
            if let Err(e) = skillmesh_nlu_service::run(nlu_cfg, nlu_bus, s).await {
                eprintln!("bench: nlu: {e}");
            }
        }
    }));

    let client = open().await?;
    let cases = held_out(&root.join("tasks/mrk40/eval"))?;
    let request = |text: &str| ParseRequest {
        text: text.to_string(),
        lang: None,
        intents: vec![],
    };
    // The first answer comes once the KB is mirrored and the model trained.
    let first: ParseReply = client
        .query(
            keys::NLU_PARSE,
            &request(&cases[0].text),
            Duration::from_secs(60),
        )
        .await?;
    let ready_ms = started.elapsed().as_secs_f64() * 1000.0;
    std::hint::black_box(first);
    for c in cases.iter().take(20) {
        let _: ParseReply = client
            .query(keys::NLU_PARSE, &request(&c.text), Duration::from_secs(10))
            .await?;
    }
    let mut lat = Vec::with_capacity(a.bus_parses);
    for i in 0..a.bus_parses {
        let req = request(&cases[i % cases.len()].text);
        let t = Instant::now();
        let _: ParseReply = client
            .query(keys::NLU_PARSE, &req, Duration::from_secs(10))
            .await?;
        lat.push(t.elapsed().as_secs_f64() * 1e6);
    }
    let _ = stop_tx.send(true);
    for t in tasks {
        let _ = tokio::time::timeout(Duration::from_secs(5), t).await;
    }
    client.close().await;
    router.close().await;
    let _ = std::fs::remove_dir_all(&scratch);
    Ok(json!({
        "scenario": "mrk40",
        "service_ready_ms": round(ready_ms),
        "parse_round_trip": percentiles(lat),
    }))
}

pub async fn run(a: Args) -> anyhow::Result<serde_json::Value> {
    let root = crate::bench_mesh::checkout_root(a.root.as_ref());
    let rss_start = proc_status_kib("VmRSS");
    let mut scenarios = serde_json::Map::new();
    let mut models = vec![];
    for name in worlds(&root) {
        let (report, model) = scenario(&root, &name, &a)?;
        scenarios.insert(name, report);
        models.push(model);
    }
    let rss_models = proc_status_kib("VmRSS");
    drop(models);
    let bus = over_the_bus(&root, &a).await?;
    Ok(json!({
        "benchmark": "nlu",
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
        "scenarios": scenarios,
        "over_the_bus": bus,
        "memory": {
            "rss_start_kib": rss_start,
            "rss_with_all_models_kib": rss_models,
            "rss_end_kib": proc_status_kib("VmRSS"),
            "peak_rss_kib": proc_status_kib("VmHWM"),
        },
    }))
}
