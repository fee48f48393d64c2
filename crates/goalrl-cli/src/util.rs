//! What the subcommands share: numbers and tables as text, names checked against the built-ins
//! with a "did you mean", and files written atomically.

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::Path;

use goalrl::learn::goal::Catalog;
use goalrl_repro::builtin::{names, Kind};
use goalrl_sim::{Arena, EpuckParams};

use goalrl_draw as draw;
pub use goalrl_draw::thousands;

pub use goalrl_sim::input::closest;

/// The parameters the libraries name that are this command line's flags (`steps` is
/// `--steps`); other names in their errors (a worker's `jobs`, a merge's `shards`) are not flags
/// and read as the library wrote them.
const FLAGS: [&str; 8] = [
    "steps",
    "trials",
    "threads",
    "vigilance",
    "event_vigilance",
    "region_vigilance",
    "target",
    "shard",
];

/// An error as the command line prints it: the chain of contexts (`{e:#}`), with a library
/// error about a parameter (`goalrl::Error::Parameter`) worded as the flag that set it
/// (`--steps 10: …` where the library says `steps = 10: …`).
pub fn worded(e: &anyhow::Error) -> String {
    let text = format!("{e:#}");
    let Some(lib) = e.chain().find_map(|c| c.downcast_ref::<goalrl::Error>()) else {
        return text;
    };
    let flag = |name: &str, value: Option<&str>| {
        let head = if FLAGS.contains(&name) {
            format!("--{}", name.replace('_', "-"))
        } else {
            name.to_string()
        };
        match value {
            Some(v) if FLAGS.contains(&name) => format!("{head} {v}"),
            Some(v) => format!("{head} = {v}"),
            None => head,
        }
    };
    text.replace(&lib.to_string(), &lib.worded(flag))
}

/// Refuses a name of `kind` that is neither a built-in ([`goalrl_repro::builtin`]) nor (when
/// `files`) an existing file, suggesting the closest built-in. Anything else is left to the
/// loader, whose message names the file and the fix.
pub fn known(kind: Kind, name: &str, files: bool) -> Result<()> {
    known_among(kind.noun(), name, &names(kind), files)
}

/// [`known`] over a list of names.
fn known_among(kind: &str, name: &str, candidates: &[&str], files: bool) -> Result<()> {
    if candidates.contains(&name) || (files && Path::new(name).exists()) {
        return Ok(());
    }
    if let Some(c) = closest(name, candidates) {
        bail!(
            "unknown {kind} `{name}`: did you mean `{c}`? (built-in: {})",
            candidates.join(", ")
        );
    }
    Ok(())
}

/// An arena preset or file (a misspelt preset gets the library's "did you mean").
pub fn load_arena(name: &str) -> Result<Arena> {
    Ok(Arena::load(name, EpuckParams::default().body_radius)?)
}

/// A built-in catalog or a catalog file (a misspelt name gets the library's "did you mean").
pub fn load_catalog(name: &str) -> Result<Catalog> {
    Ok(Catalog::load(name)?)
}

/// Writes a figure: PNG when `path` ends in `.png`, the SVG text otherwise.
pub fn write_figure(path: &Path, svg: &str) -> Result<()> {
    let png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if png {
        let bytes = draw::png(svg).with_context(|| format!("rasterising {}", path.display()))?;
        write_atomic(path, &bytes)
    } else {
        write_atomic(path, svg.as_bytes())
    }
}

/// Left-aligned text columns, two spaces apart, the last column unpadded.
pub fn text_table(head: &[&str], rows: &[Vec<String>]) -> String {
    use std::fmt::Write as _;
    let n = head.len();
    let w: Vec<usize> = (0..n)
        .map(|i| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .max()
                .unwrap_or(0)
                .max(head[i].chars().count())
        })
        .collect();
    let mut s = String::new();
    let head: Vec<String> = head.iter().map(|h| h.to_string()).collect();
    for r in std::iter::once(&head).chain(rows) {
        let mut line = String::new();
        for (i, cell) in r.iter().enumerate() {
            if i + 1 == n {
                line.push_str(cell);
            } else {
                let _ = write!(line, "{cell:<width$}  ", width = w[i]);
            }
        }
        let _ = writeln!(s, "{}", line.trim_end());
    }
    s
}

/// Refuses a step count above `max`, naming the flag and why.
pub fn steps_flag(flag: &str, steps: u64, max: u64, why: &str) -> Result<()> {
    if steps > max {
        bail!("{flag} {steps}: more than the {max} steps allowed ({why}); fix: give at most {flag} {max}");
    }
    Ok(())
}

/// An output error, prefixed with the flag that named the path and a fix.
pub fn flagged(flag: &str, e: anyhow::Error) -> anyhow::Error {
    let fix = match e.downcast_ref::<std::io::Error>().map(|e| e.kind()) {
        Some(std::io::ErrorKind::PermissionDenied) => "choose a place you may write to, or fix its permissions",
        _ => "give a path in a folder you can write to (a folder where a file is expected, or a file where a folder is, does not do)",
    };
    anyhow::anyhow!("{flag}: {e:#}; fix: {fix}")
}

/// Writes a file atomically: a temporary file beside it, then a rename, so that an interrupted
/// run never leaves a half-written result.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] with the bytes written by `fill`, streamed through a buffer.
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let Some(name) = name else {
        bail!("{}: not a file path", path.display())
    };
    regular_or_absent(path)?;
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let f = create_new(&tmp)?;
    let mut w = std::io::BufWriter::new(f);
    let written = fill(&mut w).and_then(|_| w.flush());
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        if let Some(fix) = goalrl::error::disk_full_fix(&e) {
            bail!("writing {}: {e}; fix: {fix}", path.display());
        }
        return Err(anyhow::Error::new(e).context(format!("writing {}", tmp.display())));
    }
    let f = w.into_inner().map_err(|e| e.into_error())?;
    f.sync_all().ok();
    drop(f);
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))?;
    Ok(())
}

/// Refuses a destination that exists and is not a regular file: a folder, a symbolic link, a
/// device, a FIFO or a socket. An atomic write renames its temporary over the destination, so
/// it would replace the node itself (run as root, `--out /dev/null` replaced the system's
/// `/dev/null` with a CSV) or the link instead of writing where it points. Read without
/// following links (`symlink_metadata`).
pub fn regular_or_absent(path: &Path) -> Result<()> {
    let Ok(m) = std::fs::symlink_metadata(path) else {
        return Ok(());
    };
    if m.file_type().is_file() {
        return Ok(());
    }
    let what = file_kind(m.file_type());
    bail!(
        "{}: is {what}, not a regular file: goalrl writes a new file and renames it into place, which would replace \
         it; fix: give the path of a regular file, or of one that does not exist yet",
        path.display()
    )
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

/// Creates `tmp` for writing, never through what is already there: a stale temporary (or a
/// link planted in its place) is removed first — the link itself, not what it points to — and
/// the file is created exclusively (`O_CREAT | O_EXCL`, which follows no link).
fn create_new(tmp: &Path) -> Result<std::fs::File> {
    if std::fs::symlink_metadata(tmp).is_ok_and(|m| !m.is_dir()) {
        std::fs::remove_file(tmp).with_context(|| format!("removing the stale {}", tmp.display()))?;
    }
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(tmp)
        .with_context(|| format!("creating {}", tmp.display()))
}

/// Checks a similarity threshold given as a flag.
pub fn unit_interval(flag: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
        bail!("{flag} {v}: a vigilance is a similarity threshold in [0, 1]; fix: give e.g. {flag} 0.85 (higher: more clusters)");
    }
    Ok(())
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
