//! Bus wiring of the KB service.

use serde::{Deserialize, Serialize};
use skillmesh_bus::{announce, Bus, QueryCtx};
use skillmesh_journal::Journal;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::kb::{
    ChangeSet, ConceptView, InstanceView, KbAnswer, KbEvent, KbQuery, KbSnapshot,
};
use skillmesh_proto::service::{ReloadReply, UpdateReply};
use skillmesh_proto::{keys, Empty, ErrorCode, ErrorReply};
use std::future::Future;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, RwLock};

/// One journal line: a change set and the revision it produced.
#[derive(Debug, Serialize, Deserialize)]
struct Entry {
    revision: u64,
    changes: ChangeSet,
}

#[derive(Clone, Debug)]
pub struct KbServiceConfig {
    /// The YAML folder (`kb/mrk40`).
    pub kb_dir: PathBuf,
    /// Where the journal lives; acknowledged changes survive restarts here.
    pub state_dir: PathBuf,
}

struct State {
    kb: RwLock<Arc<KnowledgeBase>>,
    /// Serializes updates; holds the journal so nothing is acknowledged before it is on disk.
    journal: Mutex<Journal>,
    /// Every change set applied since the YAML was loaded, to re-apply after a reload.
    applied: Mutex<Vec<ChangeSet>>,
    cfg: KbServiceConfig,
}

fn load_errors(errors: Vec<skillmesh_ontology::LoadError>) -> Vec<String> {
    errors.iter().map(|e| e.to_string()).collect()
}

/// Loads the YAML, replays the journal, and opens it for appending.
fn open_state(cfg: &KbServiceConfig) -> anyhow::Result<State> {
    let mut kb = skillmesh_ontology::fs::load_dir(&cfg.kb_dir).map_err(|errs| {
        anyhow::anyhow!(
            "knowledge base {} does not load:\n  {}",
            cfg.kb_dir.display(),
            load_errors(errs).join("\n  ")
        )
    })?;
    let (journal, recovered) = Journal::open::<Entry>(&cfg.state_dir, "kb-journal")?;
    if recovered.truncated_bytes > 0 {
        tracing::warn!(
            bytes = recovered.truncated_bytes,
            "cut a torn, unacknowledged write off the journal"
        );
    }
    if let Some(q) = &recovered.quarantined {
        tracing::error!(file = %q.display(), "journal had a corrupt line; the lines after it were moved aside");
    }
    let mut applied = Vec::new();
    for entry in recovered.entries {
        let mut cs = entry.changes.clone();
        cs.expected_revision = None; // the base YAML may have moved; re-apply by content
        match kb.apply(&cs) {
            Ok(rev) if rev != entry.revision => {
                tracing::warn!(
                    journal = entry.revision,
                    now = rev,
                    "replayed change set got a different revision"
                )
            }
            Ok(_) => {}
            Err(errs) => {
                let errs: Vec<String> = errs.iter().map(|e| e.to_string()).collect();
                tracing::error!(
                    revision = entry.revision,
                    "journaled change set no longer applies: {}",
                    errs.join("; ")
                );
                continue;
            }
        }
        applied.push(cs);
    }
    tracing::info!(
        revision = kb.revision(),
        replayed = applied.len(),
        "knowledge base ready"
    );
    Ok(State {
        kb: RwLock::new(Arc::new(kb)),
        journal: Mutex::new(journal),
        applied: Mutex::new(applied),
        cfg: cfg.clone(),
    })
}

impl State {
    fn kb(&self) -> Arc<KnowledgeBase> {
        self.kb.read().unwrap().clone()
    }

    /// Validates on a copy, journals, then swaps: a refused or unjournaled change set
    /// leaves the running KB exactly as it was.
    fn update(&self, cs: ChangeSet) -> Result<(u64, KbEvent), ErrorReply> {
        let mut journal = self.journal.lock().unwrap();
        let current = self.kb();
        if let Some(expected) = cs.expected_revision {
            if expected != current.revision() {
                return Err(ErrorReply::new(
                    ErrorCode::Conflict,
                    format!(
                        "the KB is at revision {}, the change set expected {expected}",
                        current.revision()
                    ),
                )
                .with_field("expected_revision"));
            }
        }
        let mut next = (*current).clone();
        let revision = next.apply(&cs).map_err(|errs| {
            let first = errs.first().map(|e| e.to_string()).unwrap_or_default();
            let field = errs
                .first()
                .and_then(|e| e.index.map(|i| format!("changes[{i}]")));
            let mut reply = ErrorReply::invalid(format!("change set refused: {first}"))
                .with_details(errs.iter().map(|e| e.to_string()).collect());
            if errs.iter().any(|e| {
                e.message.contains("does not exist") || e.message.contains("unknown instance")
            }) {
                reply.code = ErrorCode::NotFound;
            }
            if let Some(f) = field {
                reply = reply.with_field(f);
            }
            reply
        })?;
        journal
            .append(&Entry {
                revision,
                changes: cs.clone(),
            })
            .map_err(|e| {
                // The journal cut the failed write off again: nothing of it is on disk.
                ErrorReply::internal(format!(
                    "change set not applied: could not write the journal {}: {e}; the KB stays at revision {}",
                    journal.path().display(),
                    current.revision()
                ))
                .with_details(vec![format!("journal: {}", journal.path().display())])
            })?;
        *self.kb.write().unwrap() = Arc::new(next);
        self.applied.lock().unwrap().push(cs.clone());
        Ok((
            revision,
            KbEvent {
                revision,
                changes: cs.changes,
            },
        ))
    }

    /// Reads the YAML again; a broken folder changes nothing.
    fn reload(&self) -> Result<ReloadReply, ErrorReply> {
        let _journal = self.journal.lock().unwrap();
        let mut kb = skillmesh_ontology::fs::load_dir(&self.cfg.kb_dir).map_err(|errs| {
            let details = load_errors(errs);
            ErrorReply::invalid(format!(
                "{} has {} problem(s); the running KB is unchanged",
                self.cfg.kb_dir.display(),
                details.len()
            ))
            .with_details(details)
        })?;
        for cs in self.applied.lock().unwrap().iter() {
            if let Err(errs) = kb.apply(cs) {
                tracing::warn!(
                    "after reload an acknowledged change set no longer applies: {}",
                    errs[0]
                );
            }
        }
        let snapshot = kb.snapshot();
        let reply = ReloadReply {
            revision: kb.revision(),
            concepts: snapshot.concepts.len(),
            instances: snapshot.instances.len(),
        };
        *self.kb.write().unwrap() = Arc::new(kb);
        Ok(reply)
    }
}

/// Runs the KB service until `shutdown` resolves.
pub async fn run(
    cfg: KbServiceConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    let state = Arc::new(open_state(&cfg)?);

    let s = state.clone();
    let _snapshot = bus.serve(keys::KB_SNAPSHOT, move |_ctx, _req: Empty| {
        let kb = s.kb();
        async move { Ok::<KbSnapshot, ErrorReply>(kb.snapshot()) }
    });
    let _snapshot = _snapshot.await?;

    let s = state.clone();
    let _instance = bus
        .serve(keys::KB_INSTANCE_ANY, move |ctx: QueryCtx, _req: Empty| {
            let kb = s.kb();
            async move {
                let id = ctx.last_chunk();
                if kb.instance(id).is_none() {
                    return Err(ErrorReply::not_found(format!(
                        "no instance `{id}` in the knowledge base"
                    ))
                    .with_field("id"));
                }
                kb.instance_view(id)
                    .map_err(|e| ErrorReply::invalid(e.0))
                    .map(|v: InstanceView| v)
            }
        })
        .await?;

    let s = state.clone();
    let _concept = bus
        .serve(keys::KB_CONCEPT_ANY, move |ctx: QueryCtx, _req: Empty| {
            let kb = s.kb();
            async move {
                let name = ctx.last_chunk();
                kb.concept_view(name)
                    .map_err(|_| {
                        ErrorReply::not_found(format!("no concept `{name}` in the knowledge base"))
                            .with_field("name")
                    })
                    .map(|v: ConceptView| v)
            }
        })
        .await?;

    let s = state.clone();
    let _query = bus
        .serve(keys::KB_QUERY, move |_ctx, q: KbQuery| {
            let kb = s.kb();
            async move {
                kb.answer(&q)
                    .map_err(|e| ErrorReply::invalid(e.0))
                    .map(|a: KbAnswer| a)
            }
        })
        .await?;

    let s = state.clone();
    let events_bus = bus.clone();
    let _update = bus
        .serve(keys::KB_UPDATE, move |_ctx, cs: ChangeSet| {
            let s = s.clone();
            let bus = events_bus.clone();
            async move {
                let (revision, event) = s.update(cs)?;
                tracing::info!(
                    revision,
                    changes = event.changes.len(),
                    "applied change set"
                );
                if let Err(e) = bus.publish(keys::KB_EVENTS, &event).await {
                    tracing::warn!("could not publish kb event: {e}");
                }
                Ok(UpdateReply { revision })
            }
        })
        .await?;

    let s = state.clone();
    let _reload = bus
        .serve(keys::KB_RELOAD, move |_ctx, _req: Empty| {
            let s = s.clone();
            async move { s.reload() }
        })
        .await?;

    let s = state.clone();
    let _presence = announce(&bus, "kb", move || {
        let mut m = serde_json::Map::new();
        m.insert("revision".into(), s.kb().revision().into());
        m.insert("kb_dir".into(), s.cfg.kb_dir.display().to_string().into());
        m
    })
    .await?;

    shutdown.await;
    tracing::info!("kb service stopping");
    Ok(())
}
