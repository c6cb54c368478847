//! Bus wiring of the NLU gateway: parse and export queries, a model version published on
//! every (re)training, retraining in the running service when the KB changes.

use skillmesh_bus::{announce, Bus, QueryCtx};
use skillmesh_kb_mirror::KbMirror;
use skillmesh_nlu::generate::GenerateOptions;
use skillmesh_nlu::{CorpusSpec, Lang, Model, Parse};
use skillmesh_proto::nlu::{
    ExportReply, ExportRequest, IntentConfidence, ModelEvent, ParseReply, ParseRequest,
    ParsedEntity,
};
use skillmesh_proto::{keys, ErrorReply};
use skillmesh_taskmodel::TaskLibrary;
use skillmesh_world::corpus::corpus_spec_with;
use std::future::Future;
use std::path::PathBuf;
use std::sync::{Arc, RwLock};
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct NluConfig {
    pub tasks_dir: PathBuf,
}

struct Trained {
    model: Arc<Model>,
    spec: CorpusSpec,
    version: u64,
    kb_revision: u64,
}

pub fn to_reply(p: Parse, version: u64) -> ParseReply {
    ParseReply {
        text: p.text,
        intent: p.intent,
        confidence: p.confidence,
        language: p.language.code().to_string(),
        entities: p
            .entities
            .into_iter()
            .map(|e| ParsedEntity {
                slot: e.slot,
                entity: e.entity,
                value: e.value,
                text: e.text,
                start: e.start,
                end: e.end,
                score: e.score,
                alternatives: e.alternatives,
            })
            .collect(),
        alternatives: p
            .alternatives
            .into_iter()
            .map(|a| IntentConfidence {
                intent: a.intent,
                confidence: a.confidence,
            })
            .collect(),
        model_version: version,
        unknown: p.unknown,
    }
}

fn parse_lang(text: Option<&str>) -> Result<Option<Lang>, ErrorReply> {
    text.map(|l| {
        l.parse::<Lang>()
            .map_err(|e| ErrorReply::invalid(e).with_field("lang"))
    })
    .transpose()
}

/// Trains on a blocking thread (training takes a fraction of a second, but not nothing).
async fn train(spec: CorpusSpec) -> anyhow::Result<(Model, f64)> {
    tokio::task::spawn_blocking(move || {
        let t = Instant::now();
        let m = Model::train(&spec).map_err(|e| anyhow::anyhow!("corpus: {e}"))?;
        Ok((m, t.elapsed().as_secs_f64() * 1000.0))
    })
    .await?
}

/// The event announcing a model (built before any await: the state lock is not held across).
fn model_event(t: &Trained, train_ms: f64) -> ModelEvent {
    ModelEvent {
        version: t.version,
        kb_revision: t.kb_revision,
        sentences: t.model.stats.sentences,
        intents: t.model.intents().len(),
        train_ms,
    }
}

async fn publish_model(bus: &Bus, ev: ModelEvent) {
    tracing::info!(
        version = ev.version,
        kb_revision = ev.kb_revision,
        sentences = ev.sentences,
        train_ms = ev.train_ms,
        "nlu model ready"
    );
    if let Err(e) = bus.publish(keys::NLU_MODEL, &ev).await {
        tracing::warn!("could not publish the model version: {e}");
    }
}

/// Runs the NLU gateway until `shutdown` resolves.
pub async fn run(
    cfg: NluConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    let lib = TaskLibrary::load_dir(&cfg.tasks_dir)
        .map_err(|p| anyhow::anyhow!("tasks {} do not load:\n{p}", cfg.tasks_dir.display()))?;
    let kb = KbMirror::connect(&bus, Duration::from_secs(30)).await?;
    let current = kb.current();
    let words = skillmesh_world::corpus::template_words(&lib);
    let spec = corpus_spec_with(&lib, &words, &current);
    let (model, ms) = train(spec.clone()).await?;
    let state = Arc::new(RwLock::new(Trained {
        model: Arc::new(model),
        spec,
        version: 1,
        kb_revision: current.revision(),
    }));
    let ev = model_event(&state.read().unwrap(), ms);
    publish_model(&bus, ev).await;

    let s = state.clone();
    let _parse = bus
        .serve(keys::NLU_PARSE, move |_ctx, req: ParseRequest| {
            let s = s.clone();
            async move {
                let lang = parse_lang(req.lang.as_deref())?;
                let (model, version) = {
                    let t = s.read().unwrap();
                    (t.model.clone(), t.version)
                };
                let only: Vec<&str> = req.intents.iter().map(String::as_str).collect();
                let p = model.parse_among(
                    &req.text,
                    lang,
                    if only.is_empty() { None } else { Some(&only) },
                );
                Ok(to_reply(p, version))
            }
        })
        .await?;

    let s = state.clone();
    let _export = bus
        .serve(
            &keys::nlu_export("*"),
            move |ctx: QueryCtx, req: ExportRequest| {
                let s = s.clone();
                async move {
                    let lang = parse_lang(req.lang.as_deref())?;
                    let (spec, version) = {
                        let t = s.read().unwrap();
                        (t.spec.clone(), t.version)
                    };
                    let format = ctx.last_chunk().to_string();
                    let opts = GenerateOptions::default();
                    let content = match format.as_str() {
                        "rasa" => skillmesh_nlu::export::rasa(&spec, lang, &opts),
                        "mix" | "trsx" => {
                            skillmesh_nlu::export::trsx(&spec, lang.unwrap_or(Lang::En), &opts)
                        }
                        "jsgf" => skillmesh_nlu::export::jsgf(&spec, lang.unwrap_or(Lang::En)),
                        other => {
                            return Err(ErrorReply::invalid(format!(
                                "unknown export format `{other}` (rasa, mix, jsgf)"
                            ))
                            .with_field("format"))
                        }
                    }
                    .map_err(|e| ErrorReply::internal(e.to_string()))?;
                    Ok(ExportReply {
                        format,
                        lang: lang
                            .map(|l| l.code().to_string())
                            .unwrap_or_else(|| "all".into()),
                        content,
                        model_version: version,
                    })
                }
            },
        )
        .await?;

    // Retrain when the KB changes what the corpus holds (new instances, renamed labels).
    let s = state.clone();
    let b = bus.clone();
    let retrainer = tokio::spawn(async move {
        let mut seen = kb.revision();
        loop {
            tokio::time::sleep(Duration::from_millis(100)).await;
            let rev = kb.revision();
            if rev == seen {
                continue;
            }
            seen = rev;
            let snapshot = kb.current();
            let spec = corpus_spec_with(&lib, &words, &snapshot);
            let unchanged = { s.read().unwrap().spec == spec };
            if unchanged {
                s.write().unwrap().kb_revision = rev;
                continue;
            }
            match train(spec.clone()).await {
                Ok((model, ms)) => {
                    let ev = {
                        let mut t = s.write().unwrap();
                        t.model = Arc::new(model);
                        t.spec = spec;
                        t.version += 1;
                        t.kb_revision = rev;
                        model_event(&t, ms)
                    };
                    publish_model(&b, ev).await;
                }
                Err(e) => tracing::error!("retraining failed, keeping the previous model: {e}"),
            }
        }
    });

    let s = state.clone();
    let _presence = announce(&bus, "nlu", move || {
        let t = s.read().unwrap();
        let mut m = serde_json::Map::new();
        m.insert("model_version".into(), t.version.into());
        m.insert("kb_revision".into(), t.kb_revision.into());
        m.insert("intents".into(), t.model.intents().len().into());
        m
    })
    .await?;
    shutdown.await;
    retrainer.abort();
    tracing::info!("nlu stopping");
    Ok(())
}
