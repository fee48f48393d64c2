//! The journal: finished trials, one JSON object per line, so an interrupted run resumes.
//!
//! Each finished trial is appended as one line with a single `write` call, then flushed. A run
//! that is killed leaves at most a partial last line; [`Journal::open`] drops it (truncating the
//! file to its last complete line) before appending again. Lookups match the experiment, the
//! row, the trial number *and* the row's fingerprint, a hash of everything that determines the
//! row's results, so entries from a run with other settings are never reused.

use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{Error, Result};
use crate::experiment::{TrialRecord, TrialStore};

type Key = (String, String, u32);

/// A journal file.
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
    entries: HashMap<Key, TrialRecord>,
}

impl Journal {
    /// Opens (or creates) the journal at `path`, reading what it holds.
    pub fn open(path: &Path) -> Result<Self> {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        let mut text = Vec::new();
        file.read_to_end(&mut text).map_err(|e| Error::io(path, e))?;
        let complete = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        if complete < text.len() {
            file.set_len(complete as u64).map_err(|e| Error::io(path, e))?;
        }
        file.seek(SeekFrom::Start(complete as u64))
            .map_err(|e| Error::io(path, e))?;
        let mut entries = HashMap::new();
        for line in text[..complete].split(|&b| b == b'\n') {
            if line.is_empty() {
                continue;
            }
            // A line that does not parse (another version's format) is ignored, not fatal.
            if let Ok(r) = serde_json::from_slice::<TrialRecord>(line) {
                entries.insert((r.experiment.clone(), r.row.clone(), r.trial), r);
            }
        }
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            entries,
        })
    }

    /// Number of trials read at opening.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

impl TrialStore for Journal {
    fn get(&self, experiment: &str, row: &str, trial: u32, fingerprint: u64) -> Option<TrialRecord> {
        self.entries
            .get(&(experiment.to_string(), row.to_string(), trial))
            .filter(|r| r.fingerprint == fingerprint)
            .cloned()
    }

    fn put(&self, record: &TrialRecord) -> Result<()> {
        let mut line = serde_json::to_vec(record).expect("records serialise");
        line.push(b'\n');
        let mut f = self.file.lock().expect("journal lock");
        f.write_all(&line)
            .and_then(|_| f.flush())
            .map_err(|e| Error::io(&self.path, e))
    }
}
