//! Test hook: makes the journal's file operations under a directory fail the way a full
//! or failing disk does, so the services' handling of it can be tested in-process on
//! real files. Nothing is injected unless a test calls [`inject`]; the check is one
//! atomic load then.
//!
//! Every write and fsync of a journal (appends, compaction, quarantine files, directory
//! syncs) goes through this module.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// How the disk misbehaves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// A full disk: a write takes half of its bytes, then fails with `ENOSPC` (a torn
    /// write, as the kernel does when space runs out mid-write). Truncation still works.
    DiskFull,
    /// Writes succeed but every fsync fails with `EIO` (the data may or may not be on
    /// disk).
    SyncFails,
    /// A write takes half of its bytes, then fails with `EIO`; fsyncs and cutting the
    /// failed write off again fail too.
    Broken,
}

static ANY: AtomicBool = AtomicBool::new(false);
/// Injected faults: directory, fault, writes still to let through before it strikes.
static FAULTS: Mutex<Vec<(PathBuf, Fault, u32)>> = Mutex::new(Vec::new());

/// Makes every journal file under `dir` fail with `fault` until the returned guard is
/// dropped (or [`clear`] is called). A later injection for the same directory replaces it.
#[must_use = "the fault is removed when the guard is dropped"]
pub fn inject(dir: &Path, fault: Fault) -> Injected {
    inject_after(dir, fault, 0)
}

/// [`inject`], striking only after `writes` more writes (each with its fsyncs) went
/// through: to fail a particular write of a running service.
#[must_use = "the fault is removed when the guard is dropped"]
pub fn inject_after(dir: &Path, fault: Fault, writes: u32) -> Injected {
    let mut faults = FAULTS.lock().unwrap_or_else(|e| e.into_inner());
    faults.retain(|(d, _, _)| d != dir);
    faults.push((dir.to_path_buf(), fault, writes));
    ANY.store(true, Ordering::SeqCst);
    Injected {
        dir: dir.to_path_buf(),
    }
}

/// Removes the fault injected for `dir`: the disk has space again.
pub fn clear(dir: &Path) {
    let mut faults = FAULTS.lock().unwrap_or_else(|e| e.into_inner());
    faults.retain(|(d, _, _)| d != dir);
    ANY.store(!faults.is_empty(), Ordering::SeqCst);
}

/// Removes its fault when dropped.
pub struct Injected {
    dir: PathBuf,
}

impl Injected {
    /// Removes the fault now.
    pub fn clear(self) {}
}

impl Drop for Injected {
    fn drop(&mut self) {
        clear(&self.dir);
    }
}

/// The fault striking an operation on `path` now; `write`: the operation is a write
/// (it counts down an [`inject_after`]).
fn fault_for(path: &Path, write: bool) -> Option<Fault> {
    if !ANY.load(Ordering::SeqCst) {
        return None;
    }
    let mut faults = FAULTS.lock().unwrap_or_else(|e| e.into_inner());
    let (_, fault, spared) = faults.iter_mut().find(|(d, _, _)| path.starts_with(d))?;
    if *spared == 0 {
        Some(*fault)
    } else {
        if write {
            *spared -= 1;
        }
        None
    }
}

fn os_error(errno: i32) -> std::io::Error {
    std::io::Error::from_raw_os_error(errno)
}

const ENOSPC: i32 = 28;
const EIO: i32 = 5;

pub(crate) fn write_all(path: &Path, file: &mut File, bytes: &[u8]) -> std::io::Result<()> {
    match fault_for(path, true) {
        Some(Fault::DiskFull) => {
            file.write_all(&bytes[..bytes.len() / 2])?;
            Err(os_error(ENOSPC))
        }
        Some(Fault::Broken) => {
            file.write_all(&bytes[..bytes.len() / 2])?;
            Err(os_error(EIO))
        }
        Some(Fault::SyncFails) | None => file.write_all(bytes),
    }
}

/// `fsync` (`all`: with metadata) or `fdatasync`.
pub(crate) fn sync(path: &Path, file: &File, all: bool) -> std::io::Result<()> {
    match fault_for(path, false) {
        Some(Fault::SyncFails | Fault::Broken) => Err(os_error(EIO)),
        Some(Fault::DiskFull) | None if all => file.sync_all(),
        Some(Fault::DiskFull) | None => file.sync_data(),
    }
}

pub(crate) fn truncate(path: &Path, file: &File, len: u64) -> std::io::Result<()> {
    match fault_for(path, false) {
        Some(Fault::Broken) => Err(os_error(EIO)),
        _ => file.set_len(len),
    }
}
