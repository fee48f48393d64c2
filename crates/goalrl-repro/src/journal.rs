//! The journal: finished trials, one JSON object per line, so an interrupted run resumes.
//!
//! Each finished trial is appended as one line with a single `write` call, then flushed. A run
//! that is killed leaves at most a partial last line; [`Journal::open`] drops it (truncating the
//! file to its last complete line) before appending again. Lookups match the experiment, the
//! row, the trial number, the policy (learner or random baseline) *and* the row's fingerprint, a hash of everything that determines the
//! row's results (not the words or the paper's numbers in the file), so entries from a run with
//! other settings are never reused, and editing an explanation does not redo any work.
//!
//! **Integrity.** Every line carries a CRC-32 of its record (the `crc32fast` crate):
//! `{"crc32":"89abcdef","trial":{…}}`, the checksum over the exact bytes of the `trial` value.
//! A line whose checksum fails (edited by hand, damaged on disk, two writers interleaved) is
//! dropped and counted ([`Journal::corrupt`]); the runner warns and its trial runs again. The
//! checksum guards against accidents, not against someone who recomputes it. Lines without one
//! (an older version's) are [`Journal::unreadable`] and rerun the same way.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::experiment::TrialRecord;
use crate::files;
use crate::runner::{MemoryStore, TrialKey, TrialStore};
use goalrl::error::{Error, Result};

/// A journal file.
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
    /// What the file holds: read at opening, and every trial put since.
    entries: MemoryStore,
    opened: usize,
    unreadable: usize,
    corrupt: usize,
}

/// What a line starts with, before the record's bytes.
const PREFIX: &[u8] = b"{\"crc32\":\"";
const TRIAL: &[u8] = b"\",\"trial\":";

/// One journal line: the record with its checksum, newline included. Also how finished trials
/// travel from a distributed worker back to the run that journals them
/// ([`crate::sweep::remote`]), so that they arrive checked.
pub fn encode(record: &TrialRecord) -> Vec<u8> {
    let body = serde_json::to_vec(record).expect("records serialise");
    let mut line = Vec::with_capacity(body.len() + 40);
    line.extend_from_slice(PREFIX);
    line.extend_from_slice(format!("{:08x}", crc32fast::hash(&body)).as_bytes());
    line.extend_from_slice(TRIAL);
    line.extend_from_slice(&body);
    line.extend_from_slice(b"}\n");
    line
}

/// How a line read back.
pub enum Line {
    /// The record, its checksum verified.
    Record(Box<TrialRecord>),
    /// No checksum, or not this version's format.
    Unreadable,
    /// The checksum does not match the record.
    Corrupt,
}

/// Reads one line (without its newline) back: the record, if its checksum holds.
pub fn decode(line: &[u8]) -> Line {
    let Some(rest) = line.strip_prefix(PREFIX) else {
        return Line::Unreadable;
    };
    let (Some(hex), Some(rest)) = (rest.get(..8), rest.get(8..)) else {
        return Line::Unreadable;
    };
    let Some(body) = rest.strip_prefix(TRIAL).and_then(|r| r.strip_suffix(b"}")) else {
        return Line::Unreadable;
    };
    let want = std::str::from_utf8(hex)
        .ok()
        .and_then(|h| u32::from_str_radix(h, 16).ok());
    if want != Some(crc32fast::hash(body)) {
        return Line::Corrupt;
    }
    match serde_json::from_slice::<TrialRecord>(body) {
        Ok(r) => Line::Record(Box::new(r)),
        Err(_) => Line::Unreadable,
    }
}

/// The records of `file`'s complete lines (bounded: [`files::journal_lines`]), the bytes they
/// take, and the counts of unreadable and corrupt lines. A line that does not read back is
/// dropped, not fatal: its trial runs again.
fn parse(file: &File, path: &Path) -> Result<Parsed> {
    let mut p = Parsed::default();
    p.complete = files::journal_lines(file, path, |line| {
        if line.is_empty() {
            return;
        }
        match decode(line) {
            Line::Record(r) => p.records.push(*r),
            Line::Unreadable => p.unreadable += 1,
            Line::Corrupt => p.corrupt += 1,
        }
    })?;
    Ok(p)
}

/// What [`parse`] read.
#[derive(Default)]
struct Parsed {
    records: Vec<TrialRecord>,
    complete: u64,
    unreadable: usize,
    corrupt: usize,
}

impl Journal {
    /// Opens (or creates) the journal at `path`, reading what it holds. Refused unless a
    /// regular file (a FIFO does not block, `/dev/zero` is not read) within the limits of
    /// [`files`]. Lines are appended (`O_APPEND`): two writers that got past the locks would
    /// interleave whole lines, which the checksums sort out, instead of writing over each other.
    pub fn open(path: &Path) -> Result<Self> {
        let file = files::open_regular(
            path,
            OpenOptions::new().read(true).append(true).create(true),
            "the journal",
        )?;
        // Appended in place, the journal must be no other file's name too: a hard link to a
        // file elsewhere would get the trials (an atomic write, renamed into place, never does).
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let links = file.metadata().map_err(|e| Error::io(path, e))?.nlink();
            if links > 1 {
                return Err(Error::Io {
                    file: path.display().to_string(),
                    message: format!(
                        "has {links} hard links: the trials appended to it would reach the other names too; fix: \
                         make it a file of its own (`cp {p} {p}.copy && mv {p}.copy {p}`), or give another output folder",
                        p = path.display()
                    ),
                });
            }
        }
        let parsed = parse(&file, path)?;
        let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
        if parsed.complete < len {
            file.set_len(parsed.complete).map_err(|e| Error::io(path, e))?;
        }
        // A trial journaled twice (by an earlier version) counts once, the later line winning.
        let entries = MemoryStore::of(parsed.records);
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            opened: entries.len(),
            entries,
            unreadable: parsed.unreadable,
            corrupt: parsed.corrupt,
        })
    }

    /// The trials of the journal at `path`, read only (nothing is created, truncated or
    /// locked): a partial last line, as a killed run leaves, is ignored, and lines that fail
    /// their checksum or do not read back are skipped. For merging journals written elsewhere,
    /// perhaps copied read-only. Bounded as [`Journal::open`] is.
    pub fn read(path: &Path) -> Result<Vec<TrialRecord>> {
        let file = files::open_regular(path, OpenOptions::new().read(true), "the journal")?;
        Ok(parse(&file, path)?.records)
    }

    /// Lines whose checksum failed (edited or damaged); their trials are run again.
    pub fn corrupt(&self) -> usize {
        self.corrupt
    }

    /// Lines that could not be read (another version's format); their trials are run again.
    pub fn unreadable(&self) -> usize {
        self.unreadable
    }

    /// Number of trials read at opening.
    pub fn len(&self) -> usize {
        self.opened
    }

    /// Whether no trial was read at opening (trials put since are not counted, as in
    /// [`Journal::len`]).
    pub fn is_empty(&self) -> bool {
        self.opened == 0
    }

    /// Every trial the journal holds now, in no particular order.
    pub fn records(&self) -> Vec<TrialRecord> {
        self.entries.records()
    }

    /// Puts `record` unless the journal already holds that trial with that fingerprint;
    /// returns whether it was written. A trial that comes back twice (a retried task, a resumed
    /// chain run again whole) is kept once. One that comes back *different* from the journal's
    /// copy is refused: the same trial with the same settings must give the same bytes
    /// everywhere, and a difference means two builds of goalrl disagree.
    pub fn put_new(&self, record: &TrialRecord) -> Result<bool> {
        // A copy of another budget (other steps) is another trial: the runner does not reuse it.
        let old = self.entries.finished(&record.key(), record.fingerprint, record.steps);
        if let Some(old) = old {
            if &old != record {
                return Err(Error::invalid(
                    &self.path.display().to_string(),
                    format!(
                        "trial {:?} of row {} of {}",
                        record.trial, record.row, record.experiment
                    ),
                    "came back different from the journal's copy with the same settings and steps: two builds \
                     of goalrl disagree",
                    "run the driver and every worker on the same goalrl build",
                ));
            }
            return Ok(false);
        }
        self.put(record)?;
        Ok(true)
    }
}

impl TrialStore for Journal {
    fn get(&self, key: &TrialKey, fingerprint: u64) -> Option<TrialRecord> {
        self.entries.get(key, fingerprint)
    }

    fn put(&self, record: &TrialRecord) -> Result<()> {
        let line = encode(record);
        let mut f = self.file.lock().expect("journal lock");
        f.write_all(&line)
            .and_then(|_| f.flush())
            .map_err(|e| Error::io(&self.path, e))?;
        drop(f);
        self.entries.put(record)
    }
}

// The tests of this module: tests/integration/journal.rs.
