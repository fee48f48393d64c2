//! Reading what a run finds in its output folder — the journal, `results.json`, a shard's
//! `shard.json` — or in a journal the user named: never blocking, never unbounded.
//!
//! Design decisions (docs/LIMITS.md, "What may be inside --out"):
//!
//! - **No links.** The file itself may not be a symbolic link (`O_NOFOLLOW`): inside an output
//!   folder a link would read or append elsewhere. (A journal the user names from Python may
//!   be one: the package passes the path it points to.)
//! - **Opened without blocking, then checked by the handle.** A FIFO opened for reading blocks
//!   until a writer comes, so checking its kind first and opening after would still hang if the
//!   file were swapped in between. Files are opened with `O_NONBLOCK` (Unix; it does nothing to
//!   a regular file) and the kind is read from the open handle (`fstat`): anything but a regular
//!   file — a folder, a device such as `/dev/zero`, a FIFO, a socket — is refused, naming the
//!   fix, before a byte is read.
//! - **Bounded by size, and by line for the journal.** Each kind of file has a limit far above
//!   what goalrl writes: the journal holds about 3 KB a trial (a 25,000-step figure run's line
//!   holds 90 KB), so [`MAX_JOURNAL_BYTES`] is some 300,000 trials; `results.json` of the whole
//!   paper is 0.4 MB. The size is checked from the handle, and the read is cut at the limit
//!   anyway (a file that grows while read). The journal is read line by line, each line at most
//!   [`MAX_JOURNAL_LINE`], so a gigabyte without a newline (a sparse file, zeros) costs no more
//!   memory than one line before it is refused.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, Read};
use std::path::Path;

use goalrl::error::{Error, Result};

/// The largest journal read (1 GiB: some 300,000 trials).
pub const MAX_JOURNAL_BYTES: u64 = 1 << 30;

/// The longest journal line read (64 MiB; the longest goalrl writes is a few MB: a trial's
/// learning curve of at most 100,000 points and its reward cells).
pub const MAX_JOURNAL_LINE: usize = 64 << 20;

/// The largest `results.json` read (256 MiB; the whole paper's is 0.4 MB).
pub const MAX_RESULTS_BYTES: u64 = 256 << 20;

/// The largest shard manifest read (1 MiB; goalrl writes a few hundred bytes).
pub const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// Opens `path` with `options` without blocking (`O_NONBLOCK` on Unix), refusing anything but
/// a regular file, checked on the open handle. `what` names the file in the fix ("the
/// journal").
pub fn open_regular(path: &Path, options: &mut OpenOptions, what: &str) -> Result<File> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOFOLLOW);
    }
    let file = options.open(path).map_err(|e| {
        #[cfg(unix)]
        if e.raw_os_error() == Some(libc::ELOOP) {
            return Error::Io {
                file: path.display().to_string(),
                message: format!(
                    "is a symbolic link, where {what} should be a file of its own (links are not followed); fix: put \
                     the file itself there"
                ),
            };
        }
        Error::io(path, e)
    })?;
    let meta = file.metadata().map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a device, FIFO or socket)"
        };
        return Err(Error::Io {
            file: path.display().to_string(),
            message: format!("is {kind}, where {what} should be a file; fix: remove it (goalrl writes it again)"),
        });
    }
    Ok(file)
}

/// The error for a file over its limit.
fn too_large(path: &Path, what: &str, limit: u64, fix: &str) -> Error {
    Error::Io {
        file: path.display().to_string(),
        message: format!("{what} is larger than the limit of {} MiB; fix: {fix}", limit >> 20),
    }
}

/// The bytes of the regular file at `path`, refused above `limit` bytes (`fix` says what to do
/// then).
pub fn read_bounded(path: &Path, what: &str, limit: u64, fix: &str) -> Result<Vec<u8>> {
    let file = open_regular(path, OpenOptions::new().read(true), what)?;
    read_from(file, path, what, limit, fix)
}

/// The rest of `file` (at `path`), refused above `limit` bytes.
pub fn read_from(file: File, path: &Path, what: &str, limit: u64, fix: &str) -> Result<Vec<u8>> {
    let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
    if len > limit {
        return Err(too_large(path, what, limit, fix));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large(path, what, limit, fix));
    }
    Ok(bytes)
}

/// What to do with a journal over a limit.
const JOURNAL_FIX: &str = "give another output folder (or journal) for this run; a sweep this large runs in \
                           shards (a shard K/N of the sweep per run), each with a journal of its own";

/// Reads a journal's complete lines from `file` (at `path`), calling `line` on each without its
/// newline; returns the number of bytes they take (where a partial last line, as a killed run
/// leaves, begins). Refuses a journal over [`MAX_JOURNAL_BYTES`] or with a line over
/// [`MAX_JOURNAL_LINE`] (not a journal goalrl wrote: zeros, a sparse file).
pub fn journal_lines(file: &File, path: &Path, mut line: impl FnMut(&[u8])) -> Result<u64> {
    let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
    if len > MAX_JOURNAL_BYTES {
        return Err(too_large(path, "the journal", MAX_JOURNAL_BYTES, JOURNAL_FIX));
    }
    let mut reader = std::io::BufReader::with_capacity(1 << 16, file.take(MAX_JOURNAL_BYTES + 1));
    let (mut complete, mut buf, mut number) = (0u64, Vec::new(), 0u64);
    loop {
        buf.clear();
        let n = (&mut reader)
            .take(MAX_JOURNAL_LINE as u64 + 1)
            .read_until(b'\n', &mut buf)
            .map_err(|e| Error::io(path, e))?;
        number += 1;
        if n == 0 {
            return Ok(complete);
        }
        if buf.last() != Some(&b'\n') {
            if n > MAX_JOURNAL_LINE {
                return Err(Error::Io {
                    file: path.display().to_string(),
                    message: format!(
                        "line {number} is longer than {} MiB: this is not a journal goalrl wrote (a line holds one \
                         trial, a few kB); fix: remove the file (its trials run again), or give another output folder",
                        MAX_JOURNAL_LINE >> 20
                    ),
                });
            }
            // A partial last line: a killed run's.
            return Ok(complete);
        }
        complete += n as u64;
        if complete > MAX_JOURNAL_BYTES {
            return Err(too_large(path, "the journal", MAX_JOURNAL_BYTES, JOURNAL_FIX));
        }
        line(&buf[..n - 1]);
    }
}

// The tests of this module: tests/integration/files.rs.
