//! Development tool for tuning the recognizer on clips `skillmesh bench voice --clips DIR`
//! kept: `cargo run --release -p skillmesh-voice --example tune -- DIR [clean]` prints the
//! bench's figures and every clip's hypothesis (`synth` makes the clips first, `clean` skips
//! the noisy set). Knobs: `SKILLMESH_SPHINX_ARGS` (arguments of every decoder),
//! `SKILLMESH_GRAMMAR_ARGS` / `SKILLMESH_LOOP_ARGS` (of the grammar's / the phone loop's
//! decoder only), `MINCONF` (0 prints every hypothesis, to re-tune the bar offline) /
//! `MIDPOINT` / `NOISE_RAISE` (rejection), `RUST_LOG=skillmesh_voice_service=debug` (each
//! decode's hypothesis, score gap, confidence and estimated SNR), `SKILLMESH_SPHINX_SCORER=library`
//! (the library's senone scorer instead of ours, to compare).
use std::path::PathBuf;

use skillmesh_voice_service::bench::{run_clips, sentences, summary, Clip, Voice};
use skillmesh_voice_service::{ModelPaths, Recognizer};

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .with_writer(std::io::stderr)
        .init();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = PathBuf::from(&args[0]);
    let clean_only = args.iter().any(|a| a == "clean");
    if args.iter().any(|a| a == "synth") {
        skillmesh_voice_service::bench::make_clips(
            &dir,
            &[Voice::EspeakUs, Voice::EspeakUsM3, Voice::Flite],
            10.0,
        )?;
    }
    let (jsgf, model) =
        skillmesh_voice_service::offline::nlu_for("kb/mrk40".as_ref(), "tasks/mrk40".as_ref())?;
    if let Ok(p) = std::env::var("DUMP") {
        std::fs::write(p, &jsgf)?;
    }
    let mut clips = vec![];
    for (i, (text, command, held_out)) in sentences().into_iter().enumerate() {
        for v in [Voice::EspeakUs, Voice::EspeakUsM3, Voice::Flite] {
            for noisy in [false, true] {
                if noisy && clean_only {
                    continue;
                }
                let base = format!("{i:02}-{:?}", v).to_lowercase();
                let path = dir.join(if noisy {
                    format!("{base}.noisy.wav")
                } else {
                    format!("{base}.wav")
                });
                clips.push(Clip {
                    text: text.to_string(),
                    command,
                    voice: v,
                    noisy,
                    held_out,
                    path,
                });
            }
        }
    }
    let mut rec = Recognizer::new(&ModelPaths::en_us())?;
    if let Some(p) = std::env::var("NOISE_RAISE")
        .ok()
        .and_then(|g| g.parse().ok())
    {
        rec.calibration.noise_raise_per_db = p;
    }
    if let Some(p) = std::env::var("MINCONF").ok().and_then(|g| g.parse().ok()) {
        rec.calibration.min_confidence = p;
    }
    if let Some(p) = std::env::var("MIDPOINT").ok().and_then(|g| g.parse().ok()) {
        rec.calibration.fit_midpoint = p;
    }
    rec.set_grammar(&jsgf)?;
    let outcomes = run_clips(&mut rec, &clips, &|a, b| {
        skillmesh_voice_service::offline::same_command(&model, a, b)
    })?;
    for o in &outcomes {
        let ok = if o.command {
            o.command_correct && o.word_errors == 0
        } else {
            !o.accepted
        };
        println!(
            "{} {}{} {:<18} {:<5} acc={:<5} conf={:.2} s={:>6.1} snr={:>4.1} {:>6.1}ms g={:>6.1} l={:>6.1} f={:>4.1} r={} we={} cc={} | {} | {}",
            if ok { "  " } else { "XX" },
            if o.command { "C" } else { "O" },
            if o.held_out { "H" } else { "T" },
            o.voice.name(),
            o.noisy,
            o.accepted,
            o.confidence,
            o.score.unwrap_or(-99.0),
            o.snr_db,
            o.decode_ms,
            o.grammar_ms,
            o.loop_ms,
            o.rescore_ms,
            u8::from(o.retried),
            o.word_errors,
            u8::from(o.command_correct),
            o.reference,
            o.hypothesis
        );
    }
    let s = summary(&outcomes, &[]);
    println!("clean {}", s["clean"]);
    println!("noisy {}", s["noisy_10db"]);
    println!("held_out {}", s["held_out"]);
    println!("latency {}", s["latency"]);
    Ok(())
}
