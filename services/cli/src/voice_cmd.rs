//! `skillmesh listen FILE.wav [--json]` and `skillmesh service voice`: speech input (thesis
//! §5.2.2). The work is in the `skillmesh-voice` crate; this module only parses arguments and
//! prints.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use crate::args::{shutdown_signal, ClientArgs, ServiceBusArgs};

#[derive(clap::Args)]
pub struct ListenArgs {
    /// A WAV file (any rate, mono or stereo, 16-bit PCM).
    pub file: PathBuf,
    /// Print the transcript and confidence as JSON.
    #[arg(long)]
    pub json: bool,
    /// Recognize as an answer in this dialogue session (narrowed to what it awaits).
    #[arg(long)]
    pub session: Option<String>,
    /// Decode here against this JSGF grammar (e.g. `skillmesh nlu export --format jsgf`)
    /// instead of asking the voice service of the mesh.
    #[arg(long)]
    pub grammar: Option<PathBuf>,
    /// With --grammar: listen only for this parameter's values.
    #[arg(long, requires = "grammar")]
    pub parameter: Option<String>,
    #[command(flatten)]
    pub client: ClientArgs,
}

/// `skillmesh listen`.
pub async fn listen(a: ListenArgs) -> anyhow::Result<ExitCode> {
    let v = match &a.grammar {
        Some(g) => {
            let jsgf =
                std::fs::read_to_string(g).map_err(|e| anyhow::anyhow!("{}: {e}", g.display()))?;
            let (file, param) = (a.file.clone(), a.parameter.clone());
            let r = tokio::task::spawn_blocking(move || {
                skillmesh_voice_service::client::listen_local(&file, &jsgf, param.as_deref())
            })
            .await??;
            serde_json::to_value(&r)?
        }
        None => {
            let bus = a.client.open().await?;
            let r = skillmesh_voice_service::client::recognize_file(
                &bus,
                &a.file,
                a.session.as_deref(),
                Duration::from_secs(20),
            )
            .await;
            bus.close().await;
            serde_json::to_value(&r.map_err(|e| {
                anyhow::anyhow!("{e} (is the voice service running? `skillmesh service voice`)")
            })?)?
        }
    };
    let accepted = v["accepted"].as_bool().unwrap_or(false);
    if a.json {
        println!("{}", serde_json::to_string(&v)?);
    } else if accepted {
        println!(
            "{}\t(confidence {:.2}, {:.0} ms)",
            v["text"].as_str().unwrap_or(""),
            v["confidence"].as_f64().unwrap_or(0.0),
            v["decode_ms"].as_f64().unwrap_or(0.0)
        );
    } else {
        println!(
            "(not a command: rejected, {:.0} ms)",
            v["decode_ms"].as_f64().unwrap_or(0.0)
        );
    }
    Ok(if accepted {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(3)
    })
}

/// Arguments of `skillmesh service voice`.
#[derive(clap::Args)]
pub struct VoiceServiceArgs {
    /// Folder of the pocketsphinx en-us model (default: Debian's pocketsphinx-en-us, or
    /// $SKILLMESH_SPHINX_MODEL).
    #[arg(long)]
    pub model: Option<PathBuf>,
    #[command(flatten)]
    pub bus: ServiceBusArgs,
}

/// `skillmesh service voice`: runs until SIGTERM/Ctrl-C.
pub async fn service(a: VoiceServiceArgs) -> anyhow::Result<()> {
    let mut cfg = skillmesh_voice_service::VoiceConfig::default();
    if let Some(m) = a.model {
        cfg.model = skillmesh_voice_service::ModelPaths {
            hmm: m.join("en-us"),
            dict: m.join("cmudict-en-us.dict"),
        };
    }
    let bus = skillmesh_bus::Bus::open(&a.bus.config()).await?;
    let result = skillmesh_voice_service::run(cfg, bus.clone(), shutdown_signal()).await;
    bus.close().await;
    result
}
