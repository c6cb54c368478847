//! `cargo run -p skillmesh-voice --example bench [KB TASKS]`: the voice bench without the CLI.
use skillmesh_voice_service::bench::{run_bench_with, Voice};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let kb = args.first().map(String::as_str).unwrap_or("kb/mrk40");
    let tasks = args.get(1).map(String::as_str).unwrap_or("tasks/mrk40");
    let (jsgf, model) = skillmesh_voice_service::offline::nlu_for(kb.as_ref(), tasks.as_ref())?;
    let dir = std::env::temp_dir().join(format!("skillmesh-voice-bench-{}", std::process::id()));
    // CALIBRATION='{"min_confidence":0.5,...}' tries another rejection calibration.
    let calibration = std::env::var("CALIBRATION")
        .ok()
        .map(|c| serde_json::from_str(&c))
        .transpose()?;
    let v = run_bench_with(
        calibration,
        &jsgf,
        &dir,
        &[Voice::EspeakUs, Voice::EspeakUsM3, Voice::Flite],
        &|a, b| skillmesh_voice_service::offline::same_command(&model, a, b),
    )?;
    let _ = std::fs::remove_dir_all(&dir);
    println!("{}", serde_json::to_string_pretty(&v)?);
    Ok(())
}
