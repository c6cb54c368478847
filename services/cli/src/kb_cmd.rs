//! `skillmesh kb ...`: offline validation and queries against the running KB service.

use crate::args::ClientArgs;
use crate::output::{emit, parse_value, plain};
use clap::Subcommand;
use skillmesh_proto::kb::{
    Change, ChangeSet, ConceptView, FilterOp, FindQuery, InstanceView, KbAnswer, KbQuery,
    PropertyFilter, ResolvedProperty, ValueOrigin,
};
use skillmesh_proto::service::UpdateReply;
use skillmesh_proto::{keys, Empty, ErrorCode};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(5);

#[derive(Subcommand)]
pub enum KbCommand {
    /// Validate a knowledge-base folder offline; every problem as file:line: key: message.
    Check {
        dir: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Show one instance (or concept) with its resolved properties and their origin.
    Show {
        id: String,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        client: ClientArgs,
    },
    /// Find instances of a concept, filtered by properties, nearest to a location first.
    Find {
        concept: String,
        /// PROP=VALUE (also !=, <, <=, >, >=); repeatable.
        #[arg(long = "where")]
        filters: Vec<String>,
        #[arg(long)]
        near: Option<String>,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        client: ClientArgs,
    },
    /// Set one property of an instance (VALUE is JSON when it parses, else text).
    Set {
        id: String,
        property: String,
        value: String,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        client: ClientArgs,
    },
}

pub async fn run(cmd: KbCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        KbCommand::Check { dir, json } => check(&dir, json),
        KbCommand::Show { id, json, client } => {
            let bus = client.open().await?;
            let inst = bus
                .query::<_, InstanceView>(&keys::kb_instance(&id), &Empty {}, DEADLINE)
                .await;
            let code = match inst {
                Ok(v) => {
                    emit(json, &v, human_instance);
                    ExitCode::SUCCESS
                }
                Err(e) if e.remote().is_some_and(|r| r.code == ErrorCode::NotFound) => {
                    match bus
                        .query::<_, ConceptView>(&keys::kb_concept(&id), &Empty {}, DEADLINE)
                        .await
                    {
                        Ok(c) => {
                            emit(json, &c, human_concept);
                            ExitCode::SUCCESS
                        }
                        Err(_) => {
                            eprintln!("error: no instance or concept `{id}` in the knowledge base");
                            ExitCode::from(1)
                        }
                    }
                }
                Err(e) => return Err(e.into()),
            };
            bus.close().await;
            Ok(code)
        }
        KbCommand::Find {
            concept,
            filters,
            near,
            json,
            client,
        } => {
            let filters = filters
                .iter()
                .map(|f| parse_filter(f))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let bus = client.open().await?;
            let q = KbQuery::Find(FindQuery {
                concepts: vec![concept],
                filters,
                near,
                limit: None,
            });
            let answer = bus.query::<_, KbAnswer>(keys::KB_QUERY, &q, DEADLINE).await;
            bus.close().await;
            let KbAnswer::Found(found) = answer? else {
                anyhow::bail!("the KB answered a find with something else")
            };
            emit(json, &found, |found| {
                if found.is_empty() {
                    return "nothing found".into();
                }
                found
                    .iter()
                    .map(|f| match f.distance_m {
                        Some(d) => format!("{}  ({d:.1} m)", f.id),
                        None => f.id.clone(),
                    })
                    .collect::<Vec<_>>()
                    .join("\n")
            });
            Ok(ExitCode::SUCCESS)
        }
        KbCommand::Set {
            id,
            property,
            value,
            json,
            client,
        } => {
            let bus = client.open().await?;
            let cs = ChangeSet {
                expected_revision: None,
                changes: vec![Change::SetProperty {
                    id: id.clone(),
                    property: property.clone(),
                    value: parse_value(&value),
                }],
            };
            let reply = bus
                .query::<_, UpdateReply>(keys::KB_UPDATE, &cs, DEADLINE)
                .await;
            bus.close().await;
            let reply = reply?;
            emit(json, &reply, |r| {
                format!("{id}.{property} = {value} (revision {})", r.revision)
            });
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn check(dir: &std::path::Path, json: bool) -> anyhow::Result<ExitCode> {
    match skillmesh_ontology::fs::load_dir(dir) {
        Ok(kb) => {
            let snap = kb.snapshot();
            let robots = kb.robots().len();
            let warnings = skillmesh_world::planning_gaps(&kb);
            let summary = serde_json::json!({
                "ok": true, "dir": dir.display().to_string(),
                "concepts": snap.concepts.len(), "instances": snap.instances.len(), "robots": robots,
                "warnings": warnings,
            });
            emit(json, &summary, |_| {
                let mut text = format!(
                    "{}: ok — {} concepts, {} instances, {robots} robots",
                    dir.display(),
                    snap.concepts.len(),
                    snap.instances.len()
                );
                for w in &warnings {
                    text.push_str(&format!("\nwarning: {w}"));
                }
                text
            });
            Ok(ExitCode::SUCCESS)
        }
        Err(errors) => {
            let lines: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
            let report =
                serde_json::json!({"ok": false, "dir": dir.display().to_string(), "errors": lines});
            emit(json, &report, |_| {
                format!(
                    "{}\n{} problem(s) in {}",
                    lines.join("\n"),
                    lines.len(),
                    dir.display()
                )
            });
            Ok(ExitCode::from(1))
        }
    }
}

fn parse_filter(text: &str) -> anyhow::Result<PropertyFilter> {
    for (sym, op) in [
        ("!=", FilterOp::Ne),
        ("<=", FilterOp::Le),
        (">=", FilterOp::Ge),
        ("=", FilterOp::Eq),
        ("<", FilterOp::Lt),
        (">", FilterOp::Gt),
    ] {
        if let Some((p, v)) = text.split_once(sym) {
            anyhow::ensure!(
                !p.is_empty(),
                "--where {text}: property name missing before `{sym}`"
            );
            return Ok(PropertyFilter {
                property: p.trim().into(),
                op,
                value: parse_value(v.trim()),
            });
        }
    }
    anyhow::bail!("--where {text}: expected PROP=VALUE (or !=, <, <=, >, >=)")
}

fn human_properties(props: &[ResolvedProperty]) -> String {
    let mut out = String::new();
    for p in props {
        let origin = match &p.value_from {
            ValueOrigin::Instance => "instance".to_string(),
            ValueOrigin::Concept(c) => c.clone(),
        };
        out.push_str(&format!(
            "  {:<32} {:<24} (from {origin})\n",
            p.qualified_name(),
            plain(&p.value)
        ));
    }
    out
}

fn human_labels(labels: &skillmesh_proto::kb::Labels) -> String {
    labels
        .iter()
        .map(|(lang, l)| format!("{lang}: {}", l.join(", ")))
        .collect::<Vec<_>>()
        .join("; ")
}

fn human_instance(v: &InstanceView) -> String {
    let mut out = format!("{} — {}\n", v.id, v.concepts.join(", "));
    if !v.labels.is_empty() {
        out.push_str(&format!("labels: {}\n", human_labels(&v.labels)));
    }
    out.push_str(&format!("is: {}\n", v.ancestors.join(", ")));
    out.push_str("properties:\n");
    out.push_str(&human_properties(&v.properties));
    if let Some(skills) = &v.skillset {
        out.push_str("skills:\n");
        for s in skills.skills() {
            out.push_str(&format!(
                "  {:<10} {}\n",
                s.capability,
                s.locations.iter().cloned().collect::<Vec<_>>().join(", ")
            ));
        }
    }
    out.push_str(&format!("(revision {})", v.revision));
    out
}

fn human_concept(c: &ConceptView) -> String {
    let mut out = format!(
        "concept {}{}\n",
        c.name,
        if c.builtin { " (built in)" } else { "" }
    );
    out.push_str(&format!("parents: {}\n", c.parents.join(", ")));
    if !c.children.is_empty() {
        out.push_str(&format!("children: {}\n", c.children.join(", ")));
    }
    out.push_str("properties:\n");
    out.push_str(&human_properties(&c.properties));
    out.push_str(&format!(
        "instances: {}\n(revision {})",
        c.instances.join(", "),
        c.revision
    ));
    out
}
