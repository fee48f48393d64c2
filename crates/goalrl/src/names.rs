//! Names of built-ins and paths, looked up the same way by every loader (the base layer: it
//! knows no learning type).
//!
//! Each loader (state spaces, action sets, catalogs, rule sets) keeps its own table of built-ins
//! beside its type and resolves names through these functions, so that a misspelt name gets the
//! same "did you mean" and every fix lists the names the same way. The registry of everything
//! built in, for front ends, is [`crate::builtin`], above the loaders.

use crate::error::{Error, Result};

/// A kind of built-in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Arena presets (`goalrl_sim::PRESETS`).
    Arena,
    /// State spaces (`learn::space::SPACES`).
    Space,
    /// Action sets (`learn::env::ACTION_SETS`).
    ActionSet,
    /// Goal catalogs (`learn::goal::CATALOGS`).
    Catalog,
    /// Compound rule sets (`learn::reward::compound::RULES`).
    Rules,
}

impl Kind {
    /// The kind in words, for messages: `arena`, `state space`, ….
    pub fn noun(self) -> &'static str {
        match self {
            Kind::Arena => "arena",
            Kind::Space => "state space",
            Kind::ActionSet => "action set",
            Kind::Catalog => "catalog",
            Kind::Rules => "rule set",
        }
    }
}

/// A named built-in made by a function: `(name, constructor)`.
pub type Named<T> = (&'static str, fn() -> T);

/// The names of a table of built-ins, in order.
pub fn keys<T>(table: &[(&'static str, T)]) -> Vec<&'static str> {
    table.iter().map(|(n, _)| *n).collect()
}

/// The built-in of `table` named `name`, made; otherwise the error a loader gives for `field`,
/// with the closest name and every name (and `alternative`, when there is one besides them).
pub fn make<T>(table: &[Named<T>], kind: Kind, field: &str, name: &str, alternative: &str) -> Result<T> {
    match table.iter().find(|(n, _)| *n == name) {
        Some((_, make)) => Ok(make()),
        None => Err(unknown(table, kind, field, name, alternative)),
    }
}

/// The error for `name`, which is none of `table`'s built-ins: the closest one and the list.
pub fn unknown<T>(table: &[(&'static str, T)], kind: Kind, field: &str, name: &str, alternative: &str) -> Error {
    let names = keys(table);
    let guess = goalrl_sim::input::closest(name, &names)
        .map(|c| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default();
    Error::invalid(
        kind.noun(),
        field,
        format!("`{name}` is not a known {}{guess}", kind.noun()),
        format!("use {}{alternative}", one_of_names(&names)),
    )
}

/// The TOML text of the built-in of `table` (catalogs, rule sets) named `name`, with the origin
/// its errors name (`built-in catalog paper-table1`).
pub fn text(table: &[(&'static str, &'static str)], kind: Kind, name: &str) -> Option<(&'static str, String)> {
    table
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| (*t, format!("built-in {} {n}", kind.noun())))
}

/// `` `a`, `b` or `c` ``: names as a fix lists them.
pub fn one_of_names(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// The error for `name`, given where a built-in (a `noun`: `catalog`, `experiment`) or a file is
/// expected, when it is no file and misspells one of `builtins`
/// ([`goalrl_sim::input::misspelt`]); `None` otherwise, and the loader goes on to read the file
/// (whose error then names it).
pub fn misspelt(noun: &str, name: &str, builtins: &[&str]) -> Option<Error> {
    goalrl_sim::input::misspelt(name, builtins).map(|s| Error::Misspelt {
        kind: noun.to_string(),
        name: name.to_string(),
        suggestion: s.to_string(),
        known: builtins.join(", "),
    })
}

/// A file named in a file at `base`: relative paths are relative to that file's folder;
/// built-in names and absolute paths are left as they are.
pub fn resolve_path(base: Option<&std::path::Path>, name: &str, builtin: bool) -> String {
    match base {
        Some(b) if !builtin && std::path::Path::new(name).is_relative() => b.join(name).display().to_string(),
        _ => name.to_string(),
    }
}

// The tests of this module: tests/integration/names.rs.
