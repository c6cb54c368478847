//! A durable append-only JSON-lines file: one entry per line, fsynced before the
//! caller acknowledges anything that depends on it. The KB service journals change
//! sets with it, the executor its jobs.
//!
//! After `kill -9` the file ends either with a complete line (acknowledged or not —
//! callers make re-applying such a line safe) or with a torn line, which was never
//! acknowledged and is cut off on open. A corrupt line in the middle stops the
//! replay; it and everything after it are moved aside (fsynced first), never silently
//! dropped.
//!
//! A write that fails (a full disk, an I/O error, a failed fsync) returns the error and
//! leaves the journal as it was: the bytes of the failed entry are cut off again, so a
//! refused entry never reappears on replay and the next entry does not land behind half
//! a line. If even that cut fails, the journal refuses every append until it succeeds
//! (each append tries again first). The same holds for the directory entry of a new or
//! compacted journal: appends wait until it is on disk. [`faults`] injects such errors
//! for tests.

pub mod faults;

use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom};
use std::path::{Path, PathBuf};

pub struct Journal {
    file: File,
    path: PathBuf,
    /// Bytes of the file that hold complete entries known to be on disk.
    synced_len: u64,
    /// A failed append could not be undone: bytes past `synced_len` may be in the file.
    /// The next append cuts them off before it writes.
    torn: bool,
    /// The journal's directory entry (a new file, a compaction's rename) is not known to
    /// be on disk; the next append syncs the directory before it writes.
    dir_unsynced: bool,
}

/// What was found on open.
pub struct Recovered<T> {
    pub entries: Vec<T>,
    /// Bytes cut off the end (a torn, never-acknowledged write).
    pub truncated_bytes: u64,
    /// Lines after a corrupt line, moved aside to this file.
    pub quarantined: Option<PathBuf>,
}

impl Journal {
    /// Opens (or creates) `dir/name.jsonl` and reads back every complete entry.
    pub fn open<T: DeserializeOwned>(
        dir: &Path,
        name: &str,
    ) -> std::io::Result<(Journal, Recovered<T>)> {
        std::fs::create_dir_all(dir)?;
        let path = dir.join(format!("{name}.jsonl"));
        let existed = path.exists();
        let mut file = OpenOptions::new()
            .create(true)
            .read(true)
            .append(true)
            .open(&path)?;
        let mut entries = Vec::new();
        let mut good_len: u64 = 0;
        let mut rest: Vec<String> = Vec::new();
        {
            let mut reader = BufReader::new(&file);
            reader.seek(SeekFrom::Start(0))?;
            let mut line = String::new();
            loop {
                line.clear();
                let n = reader.read_line(&mut line)?;
                if n == 0 {
                    break;
                }
                if !line.ends_with('\n') {
                    break; // torn tail
                }
                if !rest.is_empty() {
                    rest.push(line.clone());
                    continue;
                }
                match serde_json::from_str::<T>(line.trim_end()) {
                    Ok(e) => {
                        entries.push(e);
                        good_len += n as u64;
                    }
                    Err(e) => {
                        tracing::error!(file = %path.display(), line = entries.len() + 1, "corrupt journal line: {e}");
                        rest.push(line.clone());
                    }
                }
            }
        }
        let total = file.metadata()?.len();
        let mut quarantined = None;
        if !rest.is_empty() {
            // On disk before the journal is cut: a crash in between must not lose them.
            quarantined = Some(quarantine(dir, name, rest.concat().as_bytes())?);
        }
        let truncated_bytes = total - good_len - rest.iter().map(|l| l.len() as u64).sum::<u64>();
        if good_len != total {
            file.set_len(good_len)?;
            faults::sync(&path, &file, true)?;
            file.seek(SeekFrom::End(0))?;
        }
        let mut journal = Journal {
            file,
            path,
            synced_len: good_len,
            torn: false,
            dir_unsynced: !existed,
        };
        if let Err(e) = journal.repair() {
            tracing::warn!(file = %journal.path.display(), "the new journal's directory entry is not on disk yet (appends wait for it): {e}");
        }
        Ok((
            journal,
            Recovered {
                entries,
                truncated_bytes,
                quarantined,
            },
        ))
    }

    /// Appends one entry and returns only once it is on disk. On `Err` nothing of the
    /// entry is in the journal (or, if that could not be made so, every later append
    /// fails until it is): the caller must not acknowledge what depends on it.
    pub fn append<T: Serialize>(&mut self, entry: &T) -> std::io::Result<()> {
        let mut line = serde_json::to_vec(entry).map_err(|e| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("the journal entry does not serialize: {e}"),
            )
        })?;
        line.push(b'\n');
        self.repair()?;
        let written = faults::write_all(&self.path, &mut self.file, &line)
            .and_then(|()| faults::sync(&self.path, &self.file, false));
        match written {
            Ok(()) => {
                self.synced_len += line.len() as u64;
                Ok(())
            }
            Err(e) => {
                self.torn = true;
                if let Err(cut) = self.repair() {
                    tracing::error!(file = %self.path.display(), "a failed journal write could not be cut off again (the journal refuses appends until it can): {cut}");
                }
                Err(e)
            }
        }
    }

    /// Undoes what a failed operation may have left: cuts bytes of a failed append off
    /// and syncs a directory entry not known to be on disk.
    fn repair(&mut self) -> std::io::Result<()> {
        if self.torn {
            faults::truncate(&self.path, &self.file, self.synced_len)?;
            faults::sync(&self.path, &self.file, true)?;
            self.torn = false;
        }
        if self.dir_unsynced {
            sync_dir(&self.path)?;
            self.dir_unsynced = false;
        }
        Ok(())
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Bytes in the file now.
    pub fn len_bytes(&self) -> std::io::Result<u64> {
        Ok(self.file.metadata()?.len())
    }

    /// Replaces the whole journal with `entries` (compaction: the caller passes what
    /// supersedes everything written so far). Atomic: the entries go to a temporary file
    /// that is fsynced and renamed over the journal, and the directory is fsynced; a crash
    /// at any point leaves either the old journal or the new one, never a mix. On `Err`
    /// before the rename the old journal stays in use, unchanged; after it (the directory
    /// could not be synced) the new one is in use and appends wait until the directory
    /// sync succeeds.
    pub fn rewrite<T: Serialize>(&mut self, entries: &[T]) -> std::io::Result<()> {
        let mut bytes = Vec::new();
        for e in entries {
            serde_json::to_writer(&mut bytes, e).map_err(|e| {
                std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("a journal entry does not serialize: {e}"),
                )
            })?;
            bytes.push(b'\n');
        }
        self.repair()?;
        let tmp = self.path.with_extension("jsonl.compacting");
        let written = (|| {
            if let Err(e) = std::fs::remove_file(&tmp) {
                if e.kind() != std::io::ErrorKind::NotFound {
                    return Err(e);
                }
            }
            // Opened for appending: after the rename this handle is the journal.
            let mut file = OpenOptions::new()
                .read(true)
                .append(true)
                .create_new(true)
                .open(&tmp)?;
            faults::write_all(&tmp, &mut file, &bytes)?;
            faults::sync(&tmp, &file, true)?;
            std::fs::rename(&tmp, &self.path)?;
            Ok(file)
        })();
        let file = match written {
            Ok(f) => f,
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                return Err(e);
            }
        };
        self.file = file;
        self.synced_len = bytes.len() as u64;
        self.torn = false;
        self.dir_unsynced = true;
        self.repair()
    }
}

/// Writes lines moved aside to a new file next to the journal and syncs it and its
/// directory.
fn quarantine(dir: &Path, name: &str, bytes: &[u8]) -> std::io::Result<PathBuf> {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_millis())
        .unwrap_or(0);
    for n in 0u32.. {
        let q = dir.join(format!(
            "{name}.corrupt-{stamp}-{}-{n}.jsonl",
            std::process::id()
        ));
        let mut f = match OpenOptions::new().write(true).create_new(true).open(&q) {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        };
        faults::write_all(&q, &mut f, bytes)?;
        faults::sync(&q, &f, true)?;
        sync_dir(&q)?;
        return Ok(q);
    }
    unreachable!("some quarantine name is free")
}

/// Syncs the directory holding `path` (makes a creation or rename durable).
fn sync_dir(path: &Path) -> std::io::Result<()> {
    match path.parent() {
        Some(dir) => faults::sync(path, &File::open(dir)?, true),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[derive(serde::Serialize, serde::Deserialize, Debug)]
    struct Entry {
        revision: u64,
        text: String,
    }

    fn entry(rev: u64) -> Entry {
        Entry {
            revision: rev,
            text: format!("change {rev}"),
        }
    }

    fn open(dir: &Path) -> (Journal, Recovered<Entry>) {
        Journal::open(dir, "kb-journal").unwrap()
    }

    fn tmp(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("skillmesh-journal-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_rewrite_replaces_everything_and_appends_go_on_after_it() {
        let dir = tmp("rewrite");
        let (mut j, _) = open(&dir);
        for r in 1..=5 {
            j.append(&entry(r)).unwrap();
        }
        let before = j.len_bytes().unwrap();
        j.rewrite(&[entry(5)]).unwrap();
        assert!(j.len_bytes().unwrap() < before);
        j.append(&entry(6)).unwrap();
        drop(j);
        let (_j, rec) = open(&dir);
        assert_eq!(
            rec.entries.iter().map(|e| e.revision).collect::<Vec<_>>(),
            vec![5, 6]
        );
        assert!(
            !dir.join("kb-journal.jsonl.compacting").exists(),
            "no temporary file left behind"
        );
    }

    #[test]
    fn entries_survive_reopen_and_a_torn_tail_is_cut() {
        let dir = tmp("torn");
        {
            let (mut j, rec) = open(&dir);
            assert!(rec.entries.is_empty());
            j.append(&entry(1)).unwrap();
            j.append(&entry(2)).unwrap();
        }
        // A write interrupted by kill -9: half a line, no newline.
        std::fs::OpenOptions::new()
            .append(true)
            .open(dir.join("kb-journal.jsonl"))
            .unwrap()
            .write_all(b"{\"revision\":3,\"cha")
            .unwrap();
        let (mut j, rec) = open(&dir);
        assert_eq!(
            rec.entries.iter().map(|e| e.revision).collect::<Vec<_>>(),
            vec![1, 2]
        );
        assert_eq!(rec.truncated_bytes, 18);
        j.append(&entry(3)).unwrap();
        drop(j);
        let (_j, rec) = open(&dir);
        assert_eq!(
            rec.entries.iter().map(|e| e.revision).collect::<Vec<_>>(),
            vec![1, 2, 3]
        );
    }

    #[test]
    fn a_corrupt_line_stops_replay_and_is_moved_aside() {
        let dir = tmp("corrupt");
        {
            let (mut j, _) = open(&dir);
            j.append(&entry(1)).unwrap();
        }
        let p = dir.join("kb-journal.jsonl");
        let mut f = std::fs::OpenOptions::new().append(true).open(&p).unwrap();
        f.write_all(b"garbage\n").unwrap();
        f.write_all(&(serde_json::to_string(&entry(2)).unwrap() + "\n").into_bytes())
            .unwrap();
        drop(f);
        let (_j, rec) = open(&dir);
        assert_eq!(rec.entries.len(), 1);
        let q = rec.quarantined.expect("quarantine file");
        assert!(std::fs::read_to_string(q).unwrap().starts_with("garbage\n"));
        assert_eq!(std::fs::read_to_string(&p).unwrap().lines().count(), 1);
    }
}
