//! The simulator's typed errors. Every message names the file (or preset), the field and the fix.

use thiserror::Error;

/// What can go wrong loading an arena or checking parameters.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// The file is not valid TOML or does not match the arena format.
    #[error("{origin}: {}", crate::input::shorten(message))]
    Parse {
        /// Where the input came from: a file, a built-in (`built-in catalog paper-table1`)
        /// or another origin (`robot parameters`, a flag).
        origin: String,
        /// What is wrong, from the parser.
        message: String,
    },
    /// A field has a value the simulator cannot use.
    #[error("{origin}: field `{field}` {}; fix: {fix}", crate::input::shorten(problem))]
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
    /// Neither a preset nor an existing file.
    #[error("unknown arena `{}`: {}not a preset ({known}) and no such file; fix: use a preset name or a path to an arena TOML file", crate::input::shorten(name), suggestion.as_ref().map(|s| format!("did you mean `{s}`? ")).unwrap_or_default())]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The preset it is a misspelling of, if any ([`crate::input::misspelt`]).
        suggestion: Option<String>,
        /// The presets, comma-separated.
        known: String,
    },
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
}
