//! `skillmesh nlu parse|export|eval`.

use crate::args::ClientArgs;
use crate::output::emit;
use clap::Subcommand;
use skillmesh_proto::keys;
use skillmesh_proto::nlu::{ExportReply, ExportRequest, ParseReply, ParseRequest};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

#[derive(Subcommand)]
pub enum NluCommand {
    /// Parse one utterance with the running NLU service.
    Parse {
        text: String,
        #[arg(long)]
        lang: Option<String>,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        client: ClientArgs,
    },
    /// Export the training data the running NLU service generated: rasa, mix (TRSX) or jsgf.
    Export {
        #[arg(long)]
        format: String,
        #[arg(long)]
        lang: Option<String>,
        /// Write to this file instead of standard output.
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
        #[command(flatten)]
        client: ClientArgs,
    },
    /// Evaluate the NLU trained from --tasks and --kb on a file of expected parses (offline).
    Eval {
        file: PathBuf,
        #[arg(long, default_value = "tasks/mrk40")]
        tasks: PathBuf,
        #[arg(long, default_value = "kb/mrk40")]
        kb: PathBuf,
        #[arg(long)]
        json: bool,
    },
}

fn human_parse(p: &ParseReply) -> String {
    let mut s = format!(
        "{} ({:.0} %, {})\n",
        p.intent,
        p.confidence * 100.0,
        p.language
    );
    for e in &p.entities {
        s.push_str(&format!(
            "  {:<12} = {:<22} \"{}\" [{}..{}]\n",
            e.slot.as_deref().unwrap_or("-"),
            e.value,
            e.text,
            e.start,
            e.end
        ));
    }
    if !p.alternatives.is_empty() {
        let alts: Vec<String> = p
            .alternatives
            .iter()
            .map(|a| format!("{} {:.0} %", a.intent, a.confidence * 100.0))
            .collect();
        s.push_str(&format!("  alternatives: {}\n", alts.join(", ")));
    }
    s
}

pub async fn run(cmd: NluCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        NluCommand::Parse {
            text,
            lang,
            json,
            client,
        } => {
            let bus = client.open().await?;
            let reply: Result<ParseReply, _> = bus
                .query(
                    keys::NLU_PARSE,
                    &ParseRequest {
                        text,
                        lang,
                        intents: vec![],
                    },
                    Duration::from_secs(10),
                )
                .await;
            bus.close().await;
            emit(json, &reply?, human_parse);
            Ok(ExitCode::SUCCESS)
        }
        NluCommand::Export {
            format,
            lang,
            output,
            client,
        } => {
            let bus = client.open().await?;
            let reply: Result<ExportReply, _> = bus
                .query(
                    &keys::nlu_export(&format),
                    &ExportRequest { lang },
                    Duration::from_secs(30),
                )
                .await;
            bus.close().await;
            let reply = reply?;
            match output {
                Some(path) => {
                    std::fs::write(&path, &reply.content)?;
                    eprintln!(
                        "wrote {} ({} bytes, model version {})",
                        path.display(),
                        reply.content.len(),
                        reply.model_version
                    );
                }
                None => print!("{}", reply.content),
            }
            Ok(ExitCode::SUCCESS)
        }
        NluCommand::Eval {
            file,
            tasks,
            kb,
            json,
        } => {
            let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&tasks)
                .map_err(|p| anyhow::anyhow!("{}: {p}", tasks.display()))?;
            let kb = skillmesh_ontology::fs::load_dir(&kb).map_err(|e| {
                anyhow::anyhow!(
                    "{}: {}",
                    kb.display(),
                    e.first().map(|e| e.to_string()).unwrap_or_default()
                )
            })?;
            let spec = skillmesh_world::corpus_spec(&lib, &kb);
            let model = skillmesh_nlu::Model::train(&spec).map_err(|e| anyhow::anyhow!("{e}"))?;
            let text = std::fs::read_to_string(&file)
                .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
            let cases = skillmesh_nlu::eval::load_cases(&text)
                .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
            let report = skillmesh_nlu::eval(&model, &cases);
            emit(json, &report, |r| {
                let mut s = format!(
                    "{} sentences: intent accuracy {:.1} %, entity exact match {:.1} %\n",
                    r.total,
                    r.intent_accuracy * 100.0,
                    r.entity_exact_rate * 100.0
                );
                for b in &r.bands {
                    s.push_str(&format!(
                        "  confidence {:<7} {:>3} sentences, {}\n",
                        b.name,
                        b.count,
                        b.accuracy
                            .map(|a| format!("{:.1} % right", a * 100.0))
                            .unwrap_or_else(|| "—".into())
                    ));
                }
                for c in &r.confusions {
                    s.push_str(&format!(
                        "  confused {} → {} ×{}\n",
                        c.expected, c.predicted, c.count
                    ));
                }
                for m in &r.misses {
                    s.push_str(&format!(
                        "  miss: \"{}\" → {} ({:.2})\n",
                        m.text, m.predicted_intent, m.confidence
                    ));
                }
                s
            });
            Ok(ExitCode::SUCCESS)
        }
    }
}
