//! Shared helpers for the integration tests.
#![allow(dead_code)]

use skillmesh_ontology::{load_dir, KnowledgeBase};
use std::path::PathBuf;

pub fn kb_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../kb")
        .join(rel)
}

pub fn load(rel: &str) -> KnowledgeBase {
    match load_dir(kb_path(rel)) {
        Ok(kb) => kb,
        Err(errs) => panic!(
            "{rel} does not load:\n{}",
            errs.iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("\n")
        ),
    }
}
