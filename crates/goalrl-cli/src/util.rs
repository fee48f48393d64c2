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
const FLAGS: [&str; 15] = [
    "out",
    "force",
    "row",
    "trial",
    "last",
    "every",
    "frames",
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
    let mut text = text.replace(&lib.to_string(), &lib.worded(flag));
    // A fix of the output library that names one of its parameters writes it in backticks
    // (`out`, `force`): the flag here. (Other backticked names are fields of files.)
    for name in ["out", "force"] {
        text = text.replace(&format!("`{name}`"), &format!("--{name}"));
    }
    text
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

/// Writes a file atomically, as the output library writes every output (a temporary, then a
/// rename; never through a link or into a special file: [`goalrl_report::files`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(goalrl_report::files::write_atomic(path, bytes)?)
}

/// [`write_atomic`] with the bytes written by `fill`, streamed through a buffer.
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    Ok(goalrl_report::files::write_atomic_with(path, fill)?)
}

/// Checks a similarity threshold given as a flag.
pub fn unit_interval(flag: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
        bail!("{flag} {v}: a vigilance is a similarity threshold in [0, 1]; fix: give e.g. {flag} 0.85 (higher: more clusters)");
    }
    Ok(())
}
