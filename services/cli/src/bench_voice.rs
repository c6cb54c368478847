//! `skillmesh bench voice --json`: word error rate and command accuracy on synthetic speech
//! (espeak-ng, two voices, and flite), clean and with white noise at 10 dB SNR; rejection of
//! off-command clips; recognition latency per utterance. Needs espeak-ng, flite, pocketsphinx
//! and pocketsphinx-en-us; no mesh (the grammar and the NLU are built from the folders).

use std::path::PathBuf;

use skillmesh_voice_service::bench::{run_bench, Voice};

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON (the only form of this benchmark's report).
    #[arg(long)]
    pub json: bool,
    #[arg(long, default_value = "kb/mrk40")]
    pub kb: PathBuf,
    #[arg(long, default_value = "tasks/mrk40")]
    pub tasks: PathBuf,
    /// Keep the synthesized clips here (default: a temporary folder, removed).
    #[arg(long)]
    pub clips: Option<PathBuf>,
}

pub async fn run(a: Args) -> anyhow::Result<serde_json::Value> {
    tokio::task::spawn_blocking(move || {
        let (jsgf, model) = skillmesh_voice_service::offline::nlu_for(&a.kb, &a.tasks)?;
        let keep = a.clips.is_some();
        let dir = a.clips.unwrap_or_else(|| {
            std::env::temp_dir().join(format!("skillmesh-bench-voice-{}", std::process::id()))
        });
        let report = run_bench(
            &jsgf,
            &dir,
            &[Voice::EspeakUs, Voice::EspeakUsM3, Voice::Flite],
            &|r, h| skillmesh_voice_service::offline::same_command(&model, r, h),
        );
        if !keep {
            let _ = std::fs::remove_dir_all(&dir);
        }
        Ok(report?)
    })
    .await?
}
