//! The output folder of a run: created, locked for one run at a time, cleaned of what killed
//! runs left, and the only place output paths are built. The command line (`--out`) and the
//! Python package (`goalrl.run(..., out=...)`, and the lock of a sweep's journal) both use it.
//!
//! Errors name the parameter `out` (a [`goalrl::Error::Parameter`]); each front end words it its
//! own way (`--out DIR`, `out=DIR`), and a fix that names another parameter writes it in
//! backticks (`` `force` ``).
//!
//! Design decisions:
//!
//! - **One run per folder.** Two runs on one `--out` would both run every trial and interleave
//!   their journal lines. The first takes an exclusive advisory lock on `OUT/.lock` (`flock` on
//!   Unix, `LockFileEx` on Windows, through the `fs4` crate) and holds it until it exits; the
//!   operating system releases it when the process dies, so a killed run never leaves a stale
//!   lock. A second run is refused at once, quoting who holds the lock (written into the lock
//!   file: pid, command, start time) and what to do.
//! - **Cleanup only of the dead.** An atomic write leaves `.NAME.tmpPID` when killed. Holding the
//!   lock proves no other run is live in the folder, but another command (`goalrl sim --out
//!   OUT/x.csv`) may be writing there: a temporary is removed only when its process is gone
//!   (checked in `/proc` on Linux; elsewhere it is kept).
//! - **Paths stay under `--out`.** Ids that name files are checked at load
//!   (`goalrl_repro::validate`); [`OutDir::path`] checks again where a path is built, refusing any
//!   component that is not a plain name (`..`, a root, a drive).

use goalrl::{Error, Result};

use crate::files::{file_kind, regular_or_absent};
use std::io::{Read, Seek, Write};
use std::path::{Component, Path, PathBuf};

/// The longest file name (bytes of one component) and path (`NAME_MAX`, `PATH_MAX` on Linux).
const MAX_NAME_BYTES: usize = 255;
const MAX_PATH_BYTES: usize = 4095;

/// The lock file's name inside the output folder.
pub const LOCK: &str = ".lock";

/// A locked output folder; the lock is released when this is dropped (or the process ends).
pub struct OutDir {
    root: PathBuf,
    _lock: std::fs::File,
    /// Whether this run created the folder.
    created: bool,
}

/// An error of the output folder `root`: the parameter `out`, what is wrong and the fix.
pub fn out_problem(root: &Path, problem: impl Into<String>, fix: impl Into<String>) -> Error {
    Error::parameter_value("out", root.display(), problem, fix)
}

/// The error for an OS failure on the output folder: the folder, the OS's words and a fix.
pub fn out_error(path: &Path, what: &str, e: &std::io::Error) -> Error {
    let fix = match e.kind() {
        std::io::ErrorKind::PermissionDenied => "choose a folder you may write to, or fix its permissions",
        std::io::ErrorKind::AlreadyExists | std::io::ErrorKind::NotADirectory => {
            "it names a file: give a folder (it is created)"
        }
        _ => "give `out` a folder on a writable disk with free space",
    };
    out_problem(path, format!("cannot {what}: {e}"), fix)
}

impl OutDir {
    /// Creates `root` if needed and locks it for this run.
    pub fn lock(root: &Path) -> Result<Self> {
        if root.exists() && !root.is_dir() {
            return Err(out_problem(
                root,
                "is a file, not a folder",
                "give a folder (it is created)",
            ));
        }
        let created = std::fs::symlink_metadata(root).is_err();
        std::fs::create_dir_all(root).map_err(|e| out_error(root, "create the folder", &e))?;
        check_inside(root)?;
        let path = root.join(LOCK);
        let mut file = match try_lock_file(&path) {
            Ok(Some(file)) => file,
            Ok(None) => {
                let mut holder = String::new();
                if let Ok(f) = std::fs::File::open(&path) {
                    let _ = f.take(1024).read_to_string(&mut holder);
                }
                let holder = holder.trim();
                let who = if holder.is_empty() {
                    "another goalrl run".to_string()
                } else {
                    format!("another goalrl run ({holder})")
                };
                return Err(out_problem(
                    root,
                    format!("is in use by {who}"),
                    "wait for that run to finish (or stop it: it resumes from its journal when started again), or \
                     give this run another `out`",
                ));
            }
            Err(e) => return Err(out_error(root, "lock the folder", &e)),
        };
        let since = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0);
        let cmd: Vec<String> = std::env::args().collect();
        let info = format!(
            "pid {}, `{}`, started at unix time {since}\n",
            std::process::id(),
            goalrl_sim::input::excerpt(&cmd.join(" ")).replace('\n', " ")
        );
        file.set_len(0)
            .and_then(|_| file.rewind())
            .and_then(|_| file.write_all(info.as_bytes()))
            .map_err(|e| out_error(root, "write its lock file", &e))?;
        let dir = OutDir {
            root: root.to_path_buf(),
            _lock: file,
            created,
        };
        dir.remove_stale_temporaries();
        Ok(dir)
    }

    /// Takes the lock of the folder's journal, `journal.jsonl.lock` (the lock the Python
    /// package's sweeps take on a journal), held until the file is dropped; refused at once
    /// when another process holds it.
    pub fn lock_journal(&self) -> Result<std::fs::File> {
        let path = self.path("journal.jsonl.lock")?;
        match try_lock_file(&path) {
            Ok(Some(file)) => Ok(file),
            Ok(None) => Err(out_problem(
                &self.root,
                "its journal is in use by another process (a Python `goalrl.sweep` with this journal?)",
                "wait for it to finish, or give this run another `out`",
            )),
            Err(e) => Err(out_error(&self.root, "lock the journal", &e)),
        }
    }

    /// Gives the folder up after a failure that wrote nothing: the lock file goes, and the
    /// folder too if this run created it and it is empty (a run refused mid-work leaves no
    /// trace).
    pub fn abandon(self) {
        let OutDir { root, _lock, created } = self;
        drop(_lock);
        let _ = std::fs::remove_file(root.join(LOCK));
        if created {
            let _ = std::fs::remove_dir(&root);
        }
    }

    /// `root/rel`, refused unless every component of `rel` is a plain name.
    pub fn path(&self, rel: impl AsRef<Path>) -> Result<PathBuf> {
        under(&self.root, rel.as_ref())
    }

    /// Checks, before any work, that every file of `rels` (relative to the folder) can be
    /// written where it belongs: each folder on its way a folder (or absent), the file a
    /// regular file (or absent), no link anywhere ([`under`]), and no name longer than file
    /// systems take. Otherwise the run would fail after its trials, at the first write.
    pub fn check_planned<'a>(&self, rels: impl IntoIterator<Item = &'a str>) -> Result<()> {
        for rel in rels {
            let path = self.path(rel)?;
            let mut at = self.root.clone();
            let parts: Vec<_> = Path::new(rel).components().collect();
            for (i, c) in parts.iter().enumerate() {
                at.push(c);
                // The temporary beside it is `.NAME.tmpPID`: 16 bytes more than the name.
                if c.as_os_str().len() + 16 > MAX_NAME_BYTES {
                    return Err(out_problem(
                        &self.root,
                        format!(
                            "the output {rel} has a name of {} bytes, more than the {} a file system takes (with \
                             goalrl's temporary)",
                            c.as_os_str().len(),
                            MAX_NAME_BYTES - 16
                        ),
                        "use shorter ids",
                    ));
                }
                let Ok(m) = std::fs::symlink_metadata(&at) else { break };
                let last = i + 1 == parts.len();
                if !last && !m.is_dir() {
                    return Err(out_problem(
                        &self.root,
                        format!(
                            "{} is {}, where goalrl writes the folder of {rel}",
                            at.display(),
                            file_kind(m.file_type())
                        ),
                        "remove it (goalrl makes it again), or give another `out`",
                    ));
                }
            }
            regular_or_absent(&path)?;
            let full = std::path::absolute(&path).unwrap_or(path);
            if full.as_os_str().len() + 16 > MAX_PATH_BYTES {
                return Err(out_problem(
                    &self.root,
                    format!(
                        "the output {rel} would have a path of {} bytes, more than the {MAX_PATH_BYTES} a file system \
                         takes",
                        full.as_os_str().len()
                    ),
                    "give a shorter `out`",
                ));
            }
        }
        Ok(())
    }

    /// Removes the temporaries of atomic writes whose process is gone (`.NAME.tmpPID`).
    fn remove_stale_temporaries(&self) {
        // Figures live in one folder per experiment (goalrl_repro::outputs).
        let mut dirs = vec![self.root.clone(), self.root.join("tables"), self.root.join("figures")];
        if let Ok(entries) = std::fs::read_dir(self.root.join("figures")) {
            dirs.extend(entries.flatten().map(|e| e.path()).filter(|p| p.is_dir()));
        }
        for d in dirs {
            let Ok(entries) = std::fs::read_dir(&d) else { continue };
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                let Some(pid) = temporary_pid(&name) else { continue };
                if !alive(pid) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
}

/// An exclusive advisory lock on `path` (the file created when missing, never truncated): the
/// file, holding the lock until it is dropped, or `None` at once when another process holds it.
/// `flock` on Unix and `LockFileEx` on Windows (through `fs4`); the operating system releases
/// it when the process dies. The one lock of the project: the output folder's, the journal's
/// (which `goalrl sweep` and a Python sweep's driver both take), on every platform.
pub fn try_lock_file(path: &Path) -> std::io::Result<Option<std::fs::File>> {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)?;
    match fs4::FileExt::try_lock(&file) {
        Ok(()) => Ok(Some(file)),
        Err(fs4::TryLockError::WouldBlock) => Ok(None),
        Err(fs4::TryLockError::Error(e)) => Err(e),
    }
}

/// `root/rel` when every component of `rel` is a plain name.
pub fn under(root: &Path, rel: &Path) -> Result<PathBuf> {
    let plain = rel.components().all(|c| matches!(c, Component::Normal(_)));
    if !plain || rel.as_os_str().is_empty() {
        return Err(out_problem(
            root,
            format!("{} is an output path that would leave the folder", rel.display()),
            "use ids of letters, digits, `-`, `_` and `.`",
        ));
    }
    // Nothing inside the folder may be a link: a `tables` or `figures/<id>` folder linked elsewhere
    // would put the outputs there (--out itself may be one: the user chose it).
    let mut at = root.to_path_buf();
    for c in rel.components() {
        at.push(c);
        if std::fs::symlink_metadata(&at).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(out_problem(
                root,
                format!(
                    "{} is a symbolic link inside it; goalrl writes only inside its output folder",
                    at.display()
                ),
                "remove the link (or give another `out`)",
            ));
        }
    }
    Ok(root.join(rel))
}

/// What goalrl keeps directly inside an output folder: files, then folders. Each that exists must
/// be what it should be — not a link, a device or a FIFO — before the folder is locked or read:
/// otherwise the lock, the journal or the results would be written (or read) elsewhere, or a
/// FIFO would hang the run (docs/LIMITS.md, "What may be inside --out").
const INSIDE_FILES: [&str; 10] = [
    LOCK,
    "journal.jsonl",
    "journal.jsonl.lock",
    "results.json",
    "timing.json",
    "report.md",
    "report.html",
    "shard.json",
    "sweep.csv",
    "summary.csv",
];
const INSIDE_FOLDERS: [&str; 2] = ["tables", "figures"];

/// Checks [`INSIDE_FILES`] and [`INSIDE_FOLDERS`] in `root` (and the per-experiment folders of
/// `figures/`) without following links.
fn check_inside(root: &Path) -> Result<()> {
    let bad = |p: &Path, what: &str, want: &str| {
        out_problem(
            root,
            format!("{} is {what}, where goalrl keeps {want}", p.display()),
            "remove it (goalrl makes it again), or give another `out`",
        )
    };
    for name in INSIDE_FILES {
        let p = root.join(name);
        if let Ok(m) = std::fs::symlink_metadata(&p) {
            if !m.file_type().is_file() {
                return Err(bad(&p, file_kind(m.file_type()), "a regular file"));
            }
        }
    }
    for name in INSIDE_FOLDERS {
        let p = root.join(name);
        if let Ok(m) = std::fs::symlink_metadata(&p) {
            if !m.file_type().is_dir() {
                return Err(bad(&p, file_kind(m.file_type()), "a folder"));
            }
        }
    }
    if let Ok(entries) = std::fs::read_dir(root.join("figures")) {
        for e in entries.flatten() {
            if e.file_type().is_ok_and(|t| t.is_symlink()) {
                return Err(bad(&e.path(), "a symbolic link", "an experiment's figures"));
            }
        }
    }
    Ok(())
}

/// The pid of a temporary `.NAME.tmpPID`, if `name` is one.
pub fn temporary_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let (_, pid) = rest.rsplit_once(".tmp")?;
    pid.parse().ok()
}

/// Whether process `pid` is running (Linux: `/proc/PID` exists; elsewhere assumed alive, so
/// nothing is removed that might be in use).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_paths_stay_under_out() {
        let root = Path::new("out");
        assert_eq!(
            under(root, Path::new("figures/fig2a.svg")).unwrap(),
            root.join("figures/fig2a.svg")
        );
        for bad in ["../x", "/abs/x", "figures/../../x", ""] {
            assert!(under(root, Path::new(bad)).is_err(), "{bad}");
        }
    }

    #[test]
    fn os_errors_name_the_parameter_and_a_fix() {
        // Root is never denied, so the permission case is checked on the message itself.
        let denied = std::io::Error::from(std::io::ErrorKind::PermissionDenied);
        let m = out_error(Path::new("/srv/out"), "create the folder", &denied).to_string();
        assert!(
            m.starts_with("out = /srv/out: cannot create the folder") && m.contains("fix: choose a folder"),
            "{m}"
        );
        let file = std::env::temp_dir().join(format!("goalrl-outdir-{}", std::process::id()));
        std::fs::write(&file, "").unwrap();
        let m = OutDir::lock(&file).err().unwrap().to_string();
        assert!(
            m.starts_with("out = ") && m.contains("is a file") && m.contains("fix"),
            "{m}"
        );
        let m = OutDir::lock(&file.join("sub")).err().unwrap().to_string();
        assert!(m.starts_with("out = ") && m.contains("fix"), "{m}");
        let _ = std::fs::remove_file(&file);
    }

    #[test]
    fn temporaries_are_recognised_by_their_pid() {
        assert_eq!(temporary_pid(".results.json.tmp1234"), Some(1234));
        assert_eq!(temporary_pid(".lock"), None);
        assert_eq!(temporary_pid("results.json"), None);
        assert!(alive(std::process::id()));
    }
}
