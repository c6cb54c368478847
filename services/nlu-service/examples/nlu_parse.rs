//! Parses sentences with the model trained from a task folder and a KB folder:
//! `cargo run -p skillmesh-nlu --example nlu_parse -- tasks/study kb/study "Bring me a ball"`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 3 {
        return Err("usage: nlu_parse TASKS_DIR KB_DIR SENTENCE...".into());
    }
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(std::path::Path::new(&args[0]))
        .map_err(|p| p.to_string())?;
    let kb = skillmesh_ontology::fs::load_dir(&args[1])
        .map_err(|e| e.first().map(|e| e.to_string()).unwrap_or_default())?;
    let model = skillmesh_nlu::Model::train(&skillmesh_world::corpus_spec(&lib, &kb))?;
    for s in &args[2..] {
        println!("{}", serde_json::to_string(&model.parse(s, None))?);
    }
    Ok(())
}
