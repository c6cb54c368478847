//! Development probe: `cargo run -p skillmesh-voice --example probe -- GRAMMAR.jsgf [param:NAME] A.wav ...`
use skillmesh_voice::{wav, Listen, ModelPaths, Recognizer};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let g = std::fs::read_to_string(args.next().expect("grammar"))?;
    let t = std::time::Instant::now();
    let mut r = Recognizer::new(&ModelPaths::en_us())?;
    r.set_grammar(&g)?;
    eprintln!("loaded in {:?}", t.elapsed());
    std::fs::write("/tmp/voice.dict", r.dictionary_text())?;
    let mut listen = Listen::Command;
    for a in args {
        if let Some(p) = a.strip_prefix("param:") {
            listen = Listen::Parameter(p.to_string());
            continue;
        }
        let audio = wav::for_model(&std::fs::read(&a)?, &a)?;
        let rec = r.recognize(&audio, &listen)?;
        println!("{a}\t{:.3}\t{:.3}\t{:.1}ms\t{}", rec.gap, rec.confidence, rec.decode_ms, rec.text);
    }
    Ok(())
}
