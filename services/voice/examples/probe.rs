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
        if let Some(sent) = a.strip_prefix("accept:") {
            let net = skillmesh_voice::fsg::compile(&skillmesh_voice::grammar::Jsgf::parse(&g)?)?;
            std::fs::write("/tmp/voice.fsg", skillmesh_voice::recognizer::with_garbage(net.clone(), -8.0).to_fsg("command"))?;
            std::fs::write("/tmp/voice_nog.fsg", net.to_fsg("command"))?;
            println!("{} states, {} arcs; accepts {sent:?}: {}", net.states, net.arcs.len(), net.accepts(sent));
            continue;
        }
        if let Some(p) = a.strip_prefix("param:") {
            listen = Listen::Parameter(p.to_string());
            continue;
        }
        let audio = wav::for_model(&std::fs::read(&a)?, &a)?;
        let c0 = cpu();
        let rec = r.recognize(&audio, &listen)?;
        eprintln!("cpu {:.1} ms", (cpu() - c0) * 1000.0);
        println!("{a}\t{}\t{:.3}\t{:.1}ms\t{}", rec.garbage_phones, rec.confidence, rec.decode_ms, rec.text);
    }
    Ok(())
}

fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<&str> = s.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let t = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (t(11) + t(12)) / 100.0
}
