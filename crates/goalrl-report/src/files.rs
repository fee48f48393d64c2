//! Files written atomically: a temporary beside the destination, then a rename, so that an
//! interrupted run never leaves a half-written result, and no write goes through a link or into
//! a special file.
//!
//! Design decisions:
//!
//! - **Rename into place.** The temporary is `.NAME.tmpPID` in the destination's folder (the same
//!   file system, so the rename is atomic); [`crate::outdir::OutDir`] removes those of dead
//!   processes when it locks a folder.
//! - **Regular files only.** A destination that exists and is not a regular file (a folder, a
//!   symbolic link, a device, a FIFO) is refused before anything is written: the rename would
//!   replace the node itself (run as root, an output named `/dev/null` replaced the system's
//!   `/dev/null`) or the link instead of writing where it points.
//! - **Never through a planted temporary.** A stale temporary, or a link planted where it goes,
//!   is removed (the link itself) and the temporary is created exclusively (`O_CREAT | O_EXCL`,
//!   which follows no link).

use std::io::Write;
use std::path::Path;

use goalrl::{Error, Result};

/// Writes `bytes` to `path` atomically (see the module docs).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] with the bytes written by `fill`, streamed through a buffer.
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return Err(Error::Io {
            file: path.display().to_string(),
            message: "not a file path".into(),
        });
    };
    regular_or_absent(path)?;
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let f = create_new(&tmp)?;
    let mut w = std::io::BufWriter::new(f);
    let written = fill(&mut w).and_then(|_| w.flush());
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::io(path, e));
    }
    let f = w.into_inner().map_err(|e| Error::io(&tmp, e.into_error()))?;
    f.sync_all().ok();
    drop(f);
    std::fs::rename(&tmp, path).map_err(|e| Error::Io {
        file: path.display().to_string(),
        message: format!("renaming {} into place: {e}", tmp.display()),
    })
}

/// Refuses a destination that exists and is not a regular file (see the module docs). Read
/// without following links (`symlink_metadata`).
pub fn regular_or_absent(path: &Path) -> Result<()> {
    let Ok(m) = std::fs::symlink_metadata(path) else {
        return Ok(());
    };
    if m.file_type().is_file() {
        return Ok(());
    }
    Err(Error::Io {
        file: path.display().to_string(),
        message: format!(
            "is {}, not a regular file: goalrl writes a new file and renames it into place, which would replace \
             it; fix: give the path of a regular file, or of one that does not exist yet",
            file_kind(m.file_type())
        ),
    })
}

/// What a file type is, in words (read without following links): "a symbolic link", "a folder",
/// "a file", or "a device, FIFO or socket".
pub fn file_kind(t: std::fs::FileType) -> &'static str {
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a file"
    } else {
        "a device, FIFO or socket"
    }
}

/// Creates `tmp` for writing, never through what is already there (see the module docs).
fn create_new(tmp: &Path) -> Result<std::fs::File> {
    if std::fs::symlink_metadata(tmp).is_ok_and(|m| !m.is_dir()) {
        std::fs::remove_file(tmp).map_err(|e| Error::io(tmp, e))?;
    }
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(tmp)
        .map_err(|e| Error::io(tmp, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn atomic_writes_refuse_links_and_special_files_and_never_write_through_a_planted_temporary() {
        let d = std::env::temp_dir().join(format!("goalrl-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let elsewhere = d.join("elsewhere.txt");
        std::fs::write(&elsewhere, "keep").unwrap();
        // A link as the destination: refused, the link and its target as they were.
        let link = d.join("link.csv");
        std::os::unix::fs::symlink(&elsewhere, &link).unwrap();
        let e = write_atomic(&link, b"new").unwrap_err().to_string();
        assert!(e.contains("symbolic link") && e.contains("fix"), "{e}");
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        // A FIFO as the destination: refused at once (not opened, so no hang), still a FIFO.
        let fifo = d.join("fifo.csv");
        assert!(std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success());
        let e = write_atomic(&fifo, b"new").unwrap_err().to_string();
        assert!(e.contains("FIFO"), "{e}");
        assert!(!std::fs::symlink_metadata(&fifo).unwrap().file_type().is_file());
        // A link planted where this process's temporary goes: removed, not written through.
        let out = d.join("results.json");
        let tmp = d.join(format!(".results.json.tmp{}", std::process::id()));
        std::os::unix::fs::symlink(&elsewhere, &tmp).unwrap();
        write_atomic(&out, b"results").unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "results");
        assert_eq!(std::fs::read_to_string(&elsewhere).unwrap(), "keep");
        assert!(std::fs::symlink_metadata(&tmp).is_err());
        // A regular file is replaced, as always.
        write_atomic(&out, b"again").unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "again");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
