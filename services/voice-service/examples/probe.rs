//! Development probe for calibration:
//! `cargo run -p skillmesh-voice --example probe -- GRAMMAR.jsgf [command|answer|param:NAME] A.wav ...`
//! prints per file: loop phones, confidence, decoding time, transcript; `accept:SENTENCE` says whether the compiled network holds it.
use skillmesh_voice_service::{wav, Listen, ModelPaths, Recognizer};

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .with_writer(std::io::stderr)
        .init();
    let mut args = std::env::args().skip(1);
    let g = std::fs::read_to_string(args.next().expect("grammar"))?;
    let t = std::time::Instant::now();
    let mut r = Recognizer::new(&ModelPaths::en_us())?;
    r.set_grammar(&g)?;
    eprintln!("loaded in {:?}", t.elapsed());
    let mut listen = Listen::Command;
    for a in args {
        if let Some(sent) = a.strip_prefix("accept:") {
            let net = skillmesh_voice_service::fsg::compile(
                &skillmesh_voice_service::grammar::Jsgf::parse(&g)?,
            )?;
            println!(
                "{} states, {} arcs; accepts {sent:?}: {}",
                net.states,
                net.arcs.len(),
                net.accepts(sent)
            );
            continue;
        }
        match a.as_str() {
            "command" => listen = Listen::Command,
            "answer" => listen = Listen::Answer,
            _ if a.starts_with("param:") => listen = Listen::Parameter(a[6..].to_string()),
            _ => {
                let audio = wav::for_model(&std::fs::read(&a)?, &a)?;
                let rec = r.recognize(&audio, &listen)?;
                println!(
                    "{a}\t{}\t{:.3}\t{:.1}ms\t{}",
                    rec.garbage_phones, rec.confidence, rec.decode_ms, rec.text
                );
            }
        }
    }
    Ok(())
}
