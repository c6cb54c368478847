//! The only module that reads files: a KB folder is every `*.yaml` in it, sorted.

use crate::error::LoadError;
use crate::kb::KnowledgeBase;
use std::path::Path;

/// Loads all `*.yaml` / `*.yml` files of a folder (not recursive), in name order.
pub fn load_dir(path: impl AsRef<Path>) -> Result<KnowledgeBase, Vec<LoadError>> {
    let path = path.as_ref();
    let io_error = |file: &Path, e: std::io::Error| {
        vec![LoadError {
            file: file.display().to_string(),
            line: 0,
            key: String::new(),
            message: e.to_string(),
        }]
    };
    let mut files: Vec<_> = std::fs::read_dir(path)
        .map_err(|e| io_error(path, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(vec![LoadError {
            file: path.display().to_string(),
            line: 0,
            key: String::new(),
            message: "no *.yaml files in this folder".into(),
        }]);
    }
    let mut sources = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).map_err(|e| io_error(&f, e))?;
        sources.push((f.display().to_string(), text));
    }
    KnowledgeBase::from_sources(&sources)
}
