//! Scripted conversations (tests/conversations/*.yaml) against the scenarios' real KB and task
//! files: each step feeds one event and lists the exact actions expected. Every script runs;
//! the failures are listed together.

mod common;

use std::path::Path;

#[test]
fn scripted_conversations() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conversations");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    files.sort();
    let files: Vec<_> = files
        .into_iter()
        .filter(|f| f.extension().is_some_and(|e| e == "yaml"))
        .collect();
    assert!(
        !files.is_empty(),
        "no conversation scripts in {}",
        dir.display()
    );
    let mut failed = vec![];
    for f in &files {
        if std::panic::catch_unwind(|| common::run_script(f)).is_err() {
            failed.push(f.file_name().unwrap().to_string_lossy().to_string());
        }
    }
    assert!(
        failed.is_empty(),
        "{} of {} scripts failed: {failed:?}",
        failed.len(),
        files.len()
    );
}
