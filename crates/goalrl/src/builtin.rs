//! One registry of everything built in: arenas, state spaces, action sets, goal catalogs and
//! rule sets (the reproduction's experiments are `goalrl_repro::builtin`'s, which extends this
//! one).
//!
//! Each table lives beside the type it makes, where its loader reads it (`learn::space::SPACES`,
//! `learn::env::ACTION_SETS`, `learn::goal::CATALOGS`, `learn::reward::compound::RULES`,
//! `goalrl_sim::PRESETS`), and every loader resolves names through [`crate::names`] (the base
//! layer), so no loader imports this module: it sits above them, for the front ends' "did you
//! mean", help lists and fixes, which read the names from here. A new built-in is added in its
//! table and appears everywhere.
//!
//! The data files live inside this crate (`catalog/`, `rules/`; the arenas inside
//! `goalrl-sim`) and are compiled in, so that the library works (and `cargo package` packs it)
//! without the repository around it.

use crate::learn::env::ActionSet;
pub use crate::learn::goal::CATALOGS;
pub use crate::learn::reward::compound::RULES;
use crate::names::keys;
pub use crate::names::{one_of_names, Kind, Named};

/// The state spaces' files (`learn::space::SPACES`, where their loader reads them).
pub const SPACES: [(&str, &str); 3] = crate::learn::space::SPACES;

/// The action sets (`learn::env::ACTION_SETS`).
pub const ACTION_SETS: [Named<ActionSet>; 2] = crate::learn::env::ACTION_SETS;

/// The built-in names of a kind, in order.
pub fn names(kind: Kind) -> Vec<&'static str> {
    match kind {
        Kind::Arena => keys(&goalrl_sim::PRESETS),
        Kind::Space => keys(&SPACES),
        Kind::ActionSet => keys(&ACTION_SETS),
        Kind::Catalog => keys(&CATALOGS),
        Kind::Rules => keys(&RULES),
    }
}

/// Whether `name` is a built-in of `kind`.
pub fn is(kind: Kind, name: &str) -> bool {
    names(kind).contains(&name)
}

/// The TOML text of a built-in space, catalog or rule set, with the origin its errors name
/// (`built-in catalog paper-table1`).
pub fn text(kind: Kind, name: &str) -> Option<(&'static str, String)> {
    match kind {
        Kind::Space => crate::names::text(&SPACES, kind, name),
        Kind::Catalog => crate::names::text(&CATALOGS, kind, name),
        Kind::Rules => crate::names::text(&RULES, kind, name),
        _ => None,
    }
}

/// The names as a fix lists them: `` `a`, `b` or `c` ``.
pub fn one_of(kind: Kind) -> String {
    one_of_names(&names(kind))
}

/// The error for `name`, given where a built-in of `kind` or a file is expected, when it is no
/// file and misspells a built-in ([`crate::names::misspelt`]).
pub fn misspelt(kind: Kind, name: &str) -> Option<crate::Error> {
    crate::names::misspelt(kind.noun(), name, &names(kind))
}

// The tests of this module: tests/integration/builtin.rs.
