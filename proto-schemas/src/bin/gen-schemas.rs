//! Rewrites `proto-schemas/schemas/*.json` from the message types.
fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("schemas");
    std::fs::create_dir_all(&dir).expect("create schemas/");
    for entry in std::fs::read_dir(&dir).expect("read schemas/").flatten() {
        if entry.path().extension().is_some_and(|e| e == "json") {
            std::fs::remove_file(entry.path()).expect("remove stale schema");
        }
    }
    let files = skillmesh_proto::schemas::rendered();
    for (file, text) in &files {
        std::fs::write(dir.join(file), text).expect("write schema");
    }
    println!("wrote {} schemas to {}", files.len(), dir.display());
}
