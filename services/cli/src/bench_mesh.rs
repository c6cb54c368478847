//! What the benchmarks share: the checkout they read worlds from, its YAML files, and a whole mesh of
//! processes (`skillmesh up --detach` on a free loopback port) that stops when dropped.

use std::path::{Path, PathBuf};

/// `--root`, else the source checkout this binary was built from, else `.`.
pub fn checkout_root(root: Option<&PathBuf>) -> PathBuf {
    if let Some(r) = root {
        return r.clone();
    }
    let checkout = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    if checkout.join("tasks").is_dir() {
        checkout
    } else {
        PathBuf::from(".")
    }
}

/// The `*.yaml` files directly in `dir`, sorted.
pub fn yaml_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    Ok(files)
}

/// A mesh a benchmark started; stopped (`skillmesh down`) and its state removed on drop.
pub struct OwnMesh {
    pub endpoint: String,
    state_dir: PathBuf,
    /// The binary that started it (and stops it).
    bin: PathBuf,
}

impl OwnMesh {
    /// Starts every service and one simulated adapter per robot type of `scenario`, run in
    /// `dir` (where `kb/` and `tasks/` are), robots `sim_speed` times faster than real time.
    pub fn start(dir: &Path, scenario: &str, sim_speed: f64) -> anyhow::Result<OwnMesh> {
        OwnMesh::start_with(&std::env::current_exe()?, dir, scenario, sim_speed)
    }

    /// [`OwnMesh::start`] with another `skillmesh` binary (an older build, to compare).
    pub fn start_with(
        bin: &Path,
        dir: &Path,
        scenario: &str,
        sim_speed: f64,
    ) -> anyhow::Result<OwnMesh> {
        let endpoint = skillmesh_bus::free_tcp_endpoint();
        let state_dir =
            std::env::temp_dir().join(format!("skillmesh-bench-{}-{scenario}", std::process::id()));
        let _ = std::fs::remove_dir_all(&state_dir);
        let out = std::process::Command::new(bin)
            .current_dir(dir)
            .args([
                "up",
                "--detach",
                "--scenario",
                scenario,
                "--listen",
                &endpoint,
            ])
            .arg("--sim-speed")
            .arg(sim_speed.to_string())
            .arg("--state-dir")
            .arg(&state_dir)
            .env("SKILLMESH_LOG", "warn,zenoh=warn")
            .output()?;
        let mesh = OwnMesh {
            endpoint,
            state_dir,
            bin: bin.to_path_buf(),
        };
        anyhow::ensure!(
            out.status.success(),
            "the mesh for {scenario} did not start: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        Ok(mesh)
    }
}

impl Drop for OwnMesh {
    fn drop(&mut self) {
        let _ = std::process::Command::new(&self.bin)
            .arg("down")
            .arg("--state-dir")
            .arg(&self.state_dir)
            .output();
        let _ = std::fs::remove_dir_all(&self.state_dir);
    }
}
