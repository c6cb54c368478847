//! A durable append-only JSON-lines file: one entry per line, fsynced before the
//! caller acknowledges anything that depends on it. The KB service journals change
//! sets with it, the executor its jobs.
//!
//! After `kill -9` the file ends either with a complete line (acknowledged or not —
//! callers make re-applying such a line safe) or with a torn line, which was never
//! acknowledged and is cut off on open. A corrupt line in the middle stops the
//! replay; it and everything after it are moved aside, never silently dropped.

use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

pub struct Journal {
    file: File,
    path: PathBuf,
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
            let q = dir.join(format!("{name}.corrupt-{}.jsonl", std::process::id()));
            std::fs::write(&q, rest.concat())?;
            quarantined = Some(q);
        }
        let truncated_bytes = total - good_len - rest.iter().map(|l| l.len() as u64).sum::<u64>();
        if good_len != total {
            file.set_len(good_len)?;
            file.sync_all()?;
            file.seek(SeekFrom::End(0))?;
        }
        Ok((
            Journal { file, path },
            Recovered {
                entries,
                truncated_bytes,
                quarantined,
            },
        ))
    }

    /// Appends one entry and returns only once it is on disk.
    pub fn append<T: Serialize>(&mut self, entry: &T) -> std::io::Result<()> {
        let mut line = serde_json::to_vec(entry).expect("journal entries serialize");
        line.push(b'\n');
        self.file.write_all(&line)?;
        self.file.sync_data()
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
    /// at any point leaves either the old journal or the new one, never a mix.
    pub fn rewrite<T: Serialize>(&mut self, entries: &[T]) -> std::io::Result<()> {
        let tmp = self.path.with_extension("jsonl.compacting");
        {
            let mut out = std::io::BufWriter::new(File::create(&tmp)?);
            for e in entries {
                serde_json::to_writer(&mut out, e).expect("journal entries serialize");
                out.write_all(b"\n")?;
            }
            out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        }
        std::fs::rename(&tmp, &self.path)?;
        if let Some(dir) = self.path.parent() {
            File::open(dir)?.sync_all()?;
        }
        self.file = OpenOptions::new().append(true).open(&self.path)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
