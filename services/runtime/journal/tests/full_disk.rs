//! A journal on a full or failing disk: a write that fails is refused and leaves no
//! trace (nothing half-written that a replay would read or that the next entry would land
//! behind), what was acknowledged before stays, and appends work again once the disk
//! does. Faults are injected ([`skillmesh_journal::faults`]) and, once, real: a child
//! process under `RLIMIT_FSIZE` (`ulimit -f`) gets `EFBIG` from the kernel mid-write.

use skillmesh_journal::faults::{self, Fault};
use skillmesh_journal::Journal;
use std::path::{Path, PathBuf};

#[derive(serde::Serialize, serde::Deserialize, Debug)]
struct Entry {
    revision: u64,
    text: String,
}

fn entry(rev: u64) -> Entry {
    Entry {
        revision: rev,
        text: format!("change {rev} {}", "x".repeat(200)),
    }
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "skillmesh-journal-disk-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn open(dir: &Path) -> Journal {
    Journal::open::<Entry>(dir, "j").unwrap().0
}

/// The revisions a fresh open reads back, asserting the file is clean (nothing torn,
/// nothing corrupt).
fn revisions(dir: &Path) -> Vec<u64> {
    let (_j, rec) = Journal::open::<Entry>(dir, "j").unwrap();
    assert_eq!(rec.truncated_bytes, 0, "no torn tail left behind");
    assert!(rec.quarantined.is_none(), "no corrupt line left behind");
    rec.entries.iter().map(|e| e.revision).collect()
}

fn file_len(dir: &Path) -> u64 {
    std::fs::metadata(dir.join("j.jsonl")).unwrap().len()
}

#[test]
fn a_full_disk_refuses_the_entry_and_keeps_what_was_acknowledged() {
    let dir = tmp("full");
    let mut j = open(&dir);
    j.append(&entry(1)).unwrap();
    j.append(&entry(2)).unwrap();
    let before = file_len(&dir);
    let full = faults::inject(&dir, Fault::DiskFull);
    for _ in 0..3 {
        let e = j.append(&entry(3)).unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}");
        assert_eq!(
            file_len(&dir),
            before,
            "the torn half of the entry is cut off"
        );
    }
    full.clear();
    j.append(&entry(4)).unwrap();
    drop(j);
    assert_eq!(revisions(&dir), vec![1, 2, 4]);
}

#[test]
fn a_failed_fsync_takes_the_entry_back() {
    let dir = tmp("fsync");
    let mut j = open(&dir);
    j.append(&entry(1)).unwrap();
    let failing = faults::inject(&dir, Fault::SyncFails);
    assert!(j.append(&entry(2)).is_err());
    // The cut cannot be made durable either while fsync fails: appends keep failing.
    assert!(j.append(&entry(3)).is_err());
    drop(failing);
    j.append(&entry(4)).unwrap();
    drop(j);
    assert_eq!(revisions(&dir), vec![1, 4]);
}

#[test]
fn a_write_that_cannot_be_cut_off_blocks_appends_until_it_can() {
    let dir = tmp("broken");
    let mut j = open(&dir);
    j.append(&entry(1)).unwrap();
    let before = file_len(&dir);
    let broken = faults::inject(&dir, Fault::Broken);
    assert!(j.append(&entry(2)).is_err());
    assert!(
        file_len(&dir) > before,
        "half an entry stays while nothing works"
    );
    assert!(j.append(&entry(3)).is_err());
    drop(broken);
    // The next append cuts the half entry off first.
    j.append(&entry(4)).unwrap();
    drop(j);
    assert_eq!(revisions(&dir), vec![1, 4]);
}

#[test]
fn a_failed_compaction_leaves_the_old_journal_in_use() {
    let dir = tmp("compact");
    let mut j = open(&dir);
    for r in 1..=5 {
        j.append(&entry(r)).unwrap();
    }
    for fault in [Fault::DiskFull, Fault::SyncFails] {
        let f = faults::inject(&dir, fault);
        assert!(j.rewrite(&[entry(5)]).is_err(), "{fault:?}");
        drop(f);
        assert!(
            !dir.join("j.jsonl.compacting").exists(),
            "{fault:?}: no temporary file left behind"
        );
    }
    j.append(&entry(6)).unwrap();
    assert_eq!(revisions(&dir), vec![1, 2, 3, 4, 5, 6]);
    // And compaction works again, appends going to the new file.
    j.rewrite(&[entry(6)]).unwrap();
    j.append(&entry(7)).unwrap();
    drop(j);
    assert_eq!(revisions(&dir), vec![6, 7]);
}

#[test]
fn a_write_fault_that_strikes_later_lets_the_first_writes_through() {
    let dir = tmp("after");
    let mut j = open(&dir);
    let f = faults::inject_after(&dir, Fault::DiskFull, 2);
    j.append(&entry(1)).unwrap();
    j.append(&entry(2)).unwrap();
    assert!(j.append(&entry(3)).is_err());
    drop(f);
    j.append(&entry(4)).unwrap();
    drop(j);
    assert_eq!(revisions(&dir), vec![1, 2, 4]);
}

const CHILD_DIR: &str = "SKILLMESH_JOURNAL_FSIZE_CHILD_DIR";

/// The child's half of [`the_kernels_file_size_limit_is_a_full_disk`]: appends until the
/// kernel refuses, then says how many were acknowledged. Does nothing in a normal run.
#[test]
fn child_appends_until_the_file_size_limit() {
    let Some(dir) = std::env::var_os(CHILD_DIR) else {
        return;
    };
    let dir = PathBuf::from(dir);
    let mut j = open(&dir);
    let mut acked = 0;
    let mut refused = None;
    for r in 1..=10_000 {
        match j.append(&entry(r)) {
            Ok(()) => acked = r,
            Err(e) => {
                refused = Some(e);
                break;
            }
        }
    }
    let e = refused.expect("the file size limit stops the appends");
    // Once more: still refused, and still nothing left behind.
    assert!(j.append(&entry(acked + 1)).is_err());
    println!("ACKED {acked} ERROR {e}");
}

#[test]
fn the_kernels_file_size_limit_is_a_full_disk() {
    let dir = tmp("fsize");
    std::fs::create_dir_all(&dir).unwrap();
    let exe = std::env::current_exe().unwrap();
    // SIGXFSZ ignored (it survives exec), so the write fails with EFBIG instead of
    // killing the child; 16 blocks (8 or 16 KiB, by the shell's unit) of file size.
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 16 && exec \"$0\" \"$@\"")
        .arg(&exe)
        .args([
            "--exact",
            "child_appends_until_the_file_size_limit",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_DIR, &dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "child failed: {stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The report may share its line with the harness's `test … ` prefix.
    let line = stdout
        .lines()
        .find_map(|l| l.split_once("ACKED ").map(|(_, r)| r))
        .unwrap_or_else(|| panic!("no report from the child: {stdout}"));
    let acked: u64 = line.split_whitespace().next().unwrap().parse().unwrap();
    assert!(line.contains("File too large"), "{line}");
    assert!(acked > 5, "{line}");
    // Every acknowledged entry is there, nothing else, and the file is clean: the
    // kernel's partial write was cut off.
    assert_eq!(revisions(&dir), (1..=acked).collect::<Vec<_>>());
    let mut j = open(&dir);
    j.append(&entry(acked + 1)).unwrap();
    drop(j);
    assert_eq!(revisions(&dir), (1..=acked + 1).collect::<Vec<_>>());
    let _ = std::fs::remove_dir_all(&dir);
}
