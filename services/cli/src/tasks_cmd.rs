//! `skillmesh tasks check|show`: offline validation and drawing of task libraries.

use crate::output::emit;
use clap::Subcommand;
use skillmesh_taskmodel::validate::{nlu_template_slots, validate_library, Checks};
use skillmesh_taskmodel::TaskLibrary;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Subcommand)]
pub enum TasksCommand {
    /// Validate every task of a folder against a KB; lists each task with its iTax class.
    Check {
        dir: PathBuf,
        #[arg(long, default_value = "kb/mrk40")]
        kb: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Show one task: unfolded as Graphviz DOT (`--dot`), as JSON, or a summary.
    Show {
        name: String,
        #[arg(long, default_value = "tasks/mrk40")]
        tasks: PathBuf,
        #[arg(long)]
        dot: bool,
        #[arg(long)]
        json: bool,
        /// Draw the task as written, not unfolded.
        #[arg(long)]
        raw: bool,
    },
}

pub fn run(cmd: TasksCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        TasksCommand::Check { dir, kb, json } => {
            let kb = skillmesh_ontology::fs::load_dir(&kb).map_err(|e| {
                anyhow::anyhow!(
                    "{} does not load:\n  {}",
                    kb.display(),
                    e.iter()
                        .map(|e| e.to_string())
                        .collect::<Vec<_>>()
                        .join("\n  ")
                )
            })?;
            let lib = match TaskLibrary::load_dir(&dir) {
                Ok(lib) => lib,
                Err(problems) => {
                    let lines: Vec<String> = problems.0.iter().map(|p| p.to_string()).collect();
                    emit(
                        json,
                        &serde_json::json!({"ok": false, "problems": lines}),
                        |_| format!("{}\n{} problem(s)", lines.join("\n"), lines.len()),
                    );
                    return Ok(ExitCode::from(1));
                }
            };
            let concept_exists = |c: &str| kb.concept(c).is_some() || kb.is_builtin(c);
            let problems = validate_library(
                &lib,
                &Checks {
                    concept_exists: &concept_exists,
                    template_slots: &nlu_template_slots,
                },
            );
            let tasks: Vec<serde_json::Value> = lib
                .tasks
                .values()
                .map(|t| {
                    let itax = skillmesh_taskmodel::classify::classify_in(&lib, &t.id).map(|c| format!("{c:?}")).unwrap_or_else(|p| format!("unfold failed: {p}"));
                    serde_json::json!({"id": t.id, "callable": t.callable, "itax": itax, "file": t.source})
                })
                .collect();
            let lines: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
            let ok = lines.is_empty();
            emit(
                json,
                &serde_json::json!({"ok": ok, "tasks": tasks, "problems": lines}),
                |_| {
                    let mut s = String::new();
                    for t in &tasks {
                        s.push_str(&format!(
                            "{:<20} {:<3} {}\n",
                            t["id"].as_str().unwrap_or(""),
                            t["itax"].as_str().unwrap_or(""),
                            if t["callable"].as_bool().unwrap_or(false) {
                                "callable"
                            } else {
                                ""
                            }
                        ));
                    }
                    if ok {
                        s.push_str(&format!("{}: ok — {} tasks", dir.display(), tasks.len()));
                    } else {
                        s.push_str(&format!("{}\n{} problem(s)", lines.join("\n"), lines.len()));
                    }
                    s
                },
            );
            Ok(if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        TasksCommand::Show {
            name,
            tasks,
            dot,
            json,
            raw,
        } => {
            let lib = TaskLibrary::load_dir(&tasks)
                .map_err(|p| anyhow::anyhow!("{}: {p}", tasks.display()))?;
            let task = if raw {
                lib.get(&name)
                    .cloned()
                    .ok_or_else(|| anyhow::anyhow!("no task `{name}` in {}", tasks.display()))?
            } else {
                skillmesh_taskmodel::unfold(&lib, &name).map_err(|p| anyhow::anyhow!("{p}"))?
            };
            if dot {
                print!("{}", skillmesh_taskmodel::to_dot(&task, None));
                return Ok(ExitCode::SUCCESS);
            }
            emit(json, &task, |t| {
                let mut s = format!(
                    "{} — {} ({:?})\n",
                    t.id,
                    t.description.trim(),
                    skillmesh_taskmodel::classify(t)
                );
                for p in &t.parameters {
                    s.push_str(&format!(
                        "  parameter {} ({:?}{}){}\n",
                        p.name,
                        p.kind,
                        if p.concepts.is_empty() {
                            String::new()
                        } else {
                            format!(": {}", p.concepts.join(" ∧ "))
                        },
                        if p.required { "" } else { ", optional" }
                    ));
                }
                for f in &t.free_variables {
                    s.push_str(&format!("  free variable {}\n", f.name));
                }
                let mut n = 0;
                t.root.walk(&mut |_| n += 1);
                s.push_str(&format!("  {n} nodes; draw with --dot"));
                s
            });
            Ok(ExitCode::SUCCESS)
        }
    }
}
