//! Enforces the architecture invariants of ARCHITECTURE.md that a machine can check:
//! which layer may depend on which, and that every crate says what it is.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Krate {
    name: String,
    dir: PathBuf,
    /// Normal (non-dev, non-build) dependencies by package name.
    deps: Vec<String>,
    roots: Vec<PathBuf>,
}

#[derive(Debug, PartialEq, Clone, Copy)]
enum Layer {
    Wire,
    Core,
    Runtime,
    Service,
    Adapter,
    Binary,
    Harness,
}

fn workspace() -> (PathBuf, Vec<Krate>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(&root)
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: Value = serde_json::from_slice(&out.stdout).unwrap();
    let root = PathBuf::from(meta["workspace_root"].as_str().unwrap());
    let crates = meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let manifest = PathBuf::from(p["manifest_path"].as_str().unwrap());
            Krate {
                name: p["name"].as_str().unwrap().to_string(),
                dir: manifest
                    .parent()
                    .unwrap()
                    .strip_prefix(&root)
                    .unwrap()
                    .to_path_buf(),
                deps: p["dependencies"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|d| d["kind"].is_null())
                    .map(|d| d["name"].as_str().unwrap().to_string())
                    .collect(),
                roots: p["targets"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|t| {
                        let kinds = t["kind"].as_array().unwrap();
                        kinds.iter().any(|k| k == "lib" || k == "bin")
                    })
                    .map(|t| PathBuf::from(t["src_path"].as_str().unwrap()))
                    .collect(),
            }
        })
        .collect();
    (root, crates)
}

fn layer(dir: &Path) -> Layer {
    let d = dir.to_string_lossy();
    if d == "proto-schemas" {
        Layer::Wire
    } else if d.starts_with("services/core/") {
        Layer::Core
    } else if d.starts_with("services/runtime/") {
        Layer::Runtime
    } else if d.starts_with("services/adapters/") {
        Layer::Adapter
    } else if d == "services/cli" {
        Layer::Binary
    } else if d == "integration-tests" {
        Layer::Harness
    } else if d.starts_with("services/") && d.ends_with("-service") {
        Layer::Service
    } else {
        panic!("{d}: a crate outside the layers of ARCHITECTURE.md (core, runtime, *-service, adapters, cli)")
    }
}

/// Which layers a crate of `from` may depend on (normal dependencies only).
fn allowed(from: Layer, to: Layer) -> bool {
    use Layer::*;
    match from {
        Wire => false,
        Core => matches!(to, Wire | Core),
        Runtime => matches!(to, Wire | Core | Runtime),
        Service => matches!(to, Wire | Core | Runtime),
        Adapter => matches!(to, Wire | Core | Runtime | Adapter),
        Binary => to != Harness,
        Harness => matches!(to, Wire | Runtime),
    }
}

/// Third-party crates a core crate must not use: they do IO or need a runtime.
const NOT_IN_CORE: &[&str] = &[
    "tokio", "zenoh", "rumqttc", "axum", "reqwest", "hyper", "mio",
];

#[test]
fn layers_depend_only_downwards() {
    let (_, crates) = workspace();
    let layer_of = |name: &str| {
        crates
            .iter()
            .find(|k| k.name == name)
            .map(|k| layer(&k.dir))
    };
    let mut problems = Vec::new();
    for k in &crates {
        let from = layer(&k.dir);
        for d in &k.deps {
            match layer_of(d) {
                Some(to) if !allowed(from, to) => problems.push(format!(
                    "{} ({:?}, {}) depends on {d} ({to:?})",
                    k.name,
                    from,
                    k.dir.display()
                )),
                None if from == Layer::Core && NOT_IN_CORE.contains(&d.as_str()) => {
                    problems.push(format!(
                        "{} (core, {}) depends on {d}, which does IO",
                        k.name,
                        k.dir.display()
                    ))
                }
                _ => {}
            }
        }
    }
    assert!(
        problems.is_empty(),
        "layering broken:\n{}",
        problems.join("\n")
    );
}

#[test]
fn services_meet_only_on_the_bus() {
    let (_, crates) = workspace();
    let services: Vec<&Krate> = crates
        .iter()
        .filter(|k| layer(&k.dir) == Layer::Service)
        .collect();
    let mut problems = Vec::new();
    for k in &services {
        for d in &k.deps {
            if services.iter().any(|s| &s.name == d) {
                problems.push(format!("{} depends on the service {d}", k.name));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_crate_root_says_what_it_is() {
    let (_, crates) = workspace();
    let mut problems = Vec::new();
    for k in &crates {
        for root in &k.roots {
            let text = std::fs::read_to_string(root).unwrap();
            let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
            if !first.starts_with("//!") {
                problems.push(format!(
                    "{}:1: {} has no `//!` module doc",
                    root.display(),
                    k.name
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_layer_table_names_every_crate() {
    let (root, crates) = workspace();
    let arch = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let missing: Vec<String> = crates
        .iter()
        .filter(|k| !arch.contains(&format!("| `{}` | `{}", k.name, k.dir.display())))
        .map(|k| format!("{} ({})", k.name, k.dir.display()))
        .collect();
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md's crate table lacks: {}",
        missing.join(", ")
    );
}
