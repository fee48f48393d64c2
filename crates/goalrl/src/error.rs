//! The library's typed errors. Messages name the file, the field and the fix.

use thiserror::Error;

/// Everything that can go wrong building or running an experiment.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// A file is not valid TOML or does not match its format.
    #[error("{origin}: {}", goalrl_sim::input::shorten(message))]
    Parse {
        /// Where the input came from: a file, a built-in (`built-in catalog paper-table1`)
        /// or another origin (`robot parameters`, a flag).
        origin: String,
        /// What is wrong, from the parser.
        message: String,
    },
    /// A field has a value that cannot be used.
    #[error("{origin}: field `{field}` {}; fix: {fix}", goalrl_sim::input::shorten(problem))]
    Invalid {
        /// Where the input came from: a file, a built-in (`built-in catalog paper-table1`)
        /// or another origin (`robot parameters`, a flag).
        origin: String,
        /// The field, as a dotted path.
        field: String,
        /// What is wrong with its value.
        problem: String,
        /// How to fix it.
        fix: String,
    },
    /// A name that is neither a built-in nor an existing file, but a few letters from a
    /// built-in: a misspelling ([`crate::builtin::misspelt`]).
    #[error("unknown {kind} `{}`: did you mean `{suggestion}`? (built-in: {known}); fix: use `{suggestion}`, another built-in, or the path of a TOML file", goalrl_sim::input::shorten(name))]
    Misspelt {
        /// What kind of built-in: `catalog`, `rule set`, `experiment`, ….
        kind: String,
        /// The name given.
        name: String,
        /// The built-in it is closest to.
        suggestion: String,
        /// Every built-in of the kind, comma-separated.
        known: String,
    },
    /// Two experiments of one run would write the same output file (see `goalrl_repro::outputs`).
    #[error("{second} would write `{file}`, as {first} does; fix: {fix}")]
    Clash {
        /// The output file, relative to the output directory.
        file: String,
        /// The experiment that names it first: its file and id.
        first: String,
        /// The other experiment.
        second: String,
        /// How to fix it.
        fix: String,
    },
    /// A file could not be read or written.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// A parameter of a call (a budget override, a clustering's vigilance, a thread count) has
    /// a value that cannot be used. The library names the parameter (`steps`, `vigilance`);
    /// each front end words it its own way ([`Error::worded`]: the command line's `--steps`,
    /// Python's `steps=`).
    #[error("{}: {problem}; fix: {fix}", parameter_head(name, value.as_deref()))]
    Parameter {
        /// The parameter's name, as the library's types spell it (`steps`, `event_vigilance`).
        name: String,
        /// The value given, as text, when the message shows it.
        value: Option<String>,
        /// What is wrong with its value.
        problem: String,
        /// What to give instead, in words that name no front end.
        fix: String,
    },
    /// An error from the simulator (arena files, robot parameters).
    #[error(transparent)]
    Sim(#[from] goalrl_sim::SimError),
}

/// `name` or `name = value`: how the library's own message names a parameter.
fn parameter_head(name: &str, value: Option<&str>) -> String {
    match value {
        Some(v) => format!("{name} = {v}"),
        None => name.to_string(),
    }
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(origin: &str, field: impl Into<String>, problem: impl Into<String>, fix: impl Into<String>) -> Self {
        Error::Invalid {
            origin: origin.to_string(),
            field: field.into(),
            problem: problem.into(),
            fix: fix.into(),
        }
    }

    /// `self`, an error loading the file that `origin`'s `field` names (`what`: "cannot load
    /// `x.toml`"), as an error of that field. When the file's own error carries a fix (a field
    /// of that file is wrong), the fix is that one, said once; otherwise `fix`.
    pub fn within(self, origin: &str, field: impl Into<String>, what: &str, fix: &str) -> Self {
        let inner = |o: &str, f: &str, p: &str| format!("{what}: {o}: field `{f}` {}", goalrl_sim::input::shorten(p));
        let (problem, fix) = match &self {
            Error::Invalid {
                origin: o,
                field: f,
                problem: p,
                fix: x,
            }
            | Error::Sim(goalrl_sim::SimError::Invalid {
                origin: o,
                field: f,
                problem: p,
                fix: x,
            }) => (inner(o, f, p), x.clone()),
            // A parse error's message ends in its own fix (`goalrl_sim::input::toml_message`).
            Error::Parse { origin: o, message: m }
            | Error::Sim(goalrl_sim::SimError::Parse { origin: o, message: m })
                if m.contains("\nfix: ") =>
            {
                let (p, x) = m.rsplit_once("\nfix: ").expect("checked");
                (format!("{what}: {o}: {}", goalrl_sim::input::shorten(p)), x.to_string())
            }
            e => (format!("{what}: {e}"), fix.to_string()),
        };
        Error::invalid(origin, field, problem, fix)
    }

    /// Shorthand for [`Error::Parameter`] without a value.
    pub fn parameter(name: impl Into<String>, problem: impl Into<String>, fix: impl Into<String>) -> Self {
        Error::Parameter {
            name: name.into(),
            value: None,
            problem: problem.into(),
            fix: fix.into(),
        }
    }

    /// [`Error::parameter`] showing the value given.
    pub fn parameter_value(
        name: impl Into<String>,
        value: impl ToString,
        problem: impl Into<String>,
        fix: impl Into<String>,
    ) -> Self {
        Error::Parameter {
            name: name.into(),
            value: Some(value.to_string()),
            problem: problem.into(),
            fix: fix.into(),
        }
    }

    /// The message with a parameter's name worded by a front end: `spell(name, value)` gives the
    /// head (`--steps 10` for the command line, `steps=10` for Python); any other error reads as
    /// its `Display`.
    pub fn worded(&self, spell: impl Fn(&str, Option<&str>) -> String) -> String {
        match self {
            Error::Parameter {
                name,
                value,
                problem,
                fix,
            } => format!("{}: {problem}; fix: {fix}", spell(name, value.as_deref())),
            e => e.to_string(),
        }
    }

    /// Reads a configuration file with [`goalrl_sim::input::read_config`] (a regular file of
    /// at most 16 MiB).
    pub fn read_config(path: impl AsRef<std::path::Path>) -> Result<String> {
        let path = path.as_ref();
        goalrl_sim::input::read_config(path).map_err(|message| Error::Io {
            file: path.display().to_string(),
            message,
        })
    }

    /// Wraps an I/O error with the file it concerns (and the fix, for a full disk).
    pub fn io(file: impl AsRef<std::path::Path>, e: std::io::Error) -> Self {
        let message = match disk_full_fix(&e) {
            Some(fix) => format!("{e}; fix: {fix}"),
            None => e.to_string(),
        };
        Error::Io {
            file: file.as_ref().display().to_string(),
            message,
        }
    }
}

/// The fix for an I/O error that says the disk (or the user's quota) is full, if it says so.
pub fn disk_full_fix(e: &std::io::Error) -> Option<&'static str> {
    matches!(
        e.kind(),
        std::io::ErrorKind::StorageFull | std::io::ErrorKind::QuotaExceeded
    )
    .then_some(
        "free space on that disk (or give another output folder, on a disk with room) and run again: every finished \
         trial is in the journal, so the run resumes where it stopped",
    )
}

/// A result with the library's [`Error`](enum@Error).
pub type Result<T, E = Error> = std::result::Result<T, E>;

// The tests of this module: tests/integration/error.rs.
