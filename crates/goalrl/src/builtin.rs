//! One registry of everything built in: arenas, state spaces, action sets, goal catalogs and
//! rule sets (the reproduction's experiments are `goalrl_repro::builtin`'s, which extends this
//! one).
//!
//! Every loader resolves built-in names here before trying a path, and every error's "fix",
//! the CLI's "did you mean" and its help list the names from here, so that a new built-in is
//! added in one place and no list drifts from another.
//!
//! The data files live inside this crate (`catalog/`, `rules/`; the arenas inside
//! `goalrl-sim`) and are compiled in, so that the library works (and `cargo package` packs it)
//! without the repository around it.

use crate::env::ActionSet;
use crate::space::StateSpace;

/// A kind of built-in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Arena presets (`goalrl_sim::PRESETS`).
    Arena,
    /// State spaces ([`SPACES`]).
    Space,
    /// Action sets ([`ACTION_SETS`]).
    ActionSet,
    /// Goal catalogs ([`CATALOGS`]).
    Catalog,
    /// Compound rule sets ([`RULES`]).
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

/// The state spaces: Section 4's `[ωR, ωL, θ, six IR]`, the same with the wheels swapped (a
/// sensitivity reading, docs/REPRODUCTION.md), and Section 5's binary space.
pub const SPACES: [Named<StateSpace>; 3] = [
    ("section4", StateSpace::section4),
    ("section4-lr", StateSpace::section4_lr),
    ("section5", StateSpace::section5),
];

/// The action sets: Section 4's wheel increments and Section 5's steering.
pub const ACTION_SETS: [Named<ActionSet>; 2] = [("section4", ActionSet::section4), ("section5", ActionSet::section5)];

/// The goal catalogs, as TOML: the paper's Tables 1 and 4, and the goals and events the
/// Section 5 rule sets name.
pub const CATALOGS: [(&str, &str); 4] = [
    ("paper-table1", include_str!("../catalog/paper-table1.toml")),
    ("paper-table4", include_str!("../catalog/paper-table4.toml")),
    ("section5-goals", include_str!("../catalog/section5-goals.toml")),
    ("section5-events", include_str!("../catalog/section5-events.toml")),
];

/// The paper's three compound rule sets (Section 5, Functions 1–3), as TOML.
pub const RULES: [(&str, &str); 3] = [
    ("wall-following", include_str!("../rules/wall-following.toml")),
    ("obstacle-avoidance", include_str!("../rules/obstacle-avoidance.toml")),
    ("track-following", include_str!("../rules/track-following.toml")),
];

/// The built-in of `table` named `name`, made; otherwise the error a loader gives for `field`,
/// listing the names (and `alternative`, when there is one besides them).
pub(crate) fn make<T>(table: &[Named<T>], kind: Kind, field: &str, name: &str, alternative: &str) -> crate::Result<T> {
    match table.iter().find(|(n, _)| *n == name) {
        Some((_, make)) => Ok(make()),
        None => {
            let guess = goalrl_sim::input::closest(name, &names(kind))
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            Err(crate::Error::invalid(
                kind.noun(),
                field,
                format!("`{name}` is not a known {}{guess}", kind.noun()),
                format!("use {}{alternative}", one_of(kind)),
            ))
        }
    }
}

/// The built-in names of a kind, in order.
pub fn names(kind: Kind) -> Vec<&'static str> {
    match kind {
        Kind::Arena => goalrl_sim::PRESETS.iter().map(|(n, _)| *n).collect(),
        Kind::Space => SPACES.iter().map(|(n, _)| *n).collect(),
        Kind::ActionSet => ACTION_SETS.iter().map(|(n, _)| *n).collect(),
        Kind::Catalog => CATALOGS.iter().map(|(n, _)| *n).collect(),
        Kind::Rules => RULES.iter().map(|(n, _)| *n).collect(),
    }
}

/// The error for `name`, given where a built-in of `kind` or a file is expected, when it is no
/// file and misspells a built-in ([`goalrl_sim::input::misspelt`]); `None` otherwise, and the
/// loader goes on to read the file (whose error then names it).
pub fn misspelt(kind: Kind, name: &str) -> Option<crate::Error> {
    misspelt_among(kind.noun(), name, &names(kind))
}

/// [`misspelt`] over any list of built-in names (the reproduction's experiment ids).
pub fn misspelt_among(noun: &str, name: &str, builtins: &[&str]) -> Option<crate::Error> {
    goalrl_sim::input::misspelt(name, builtins).map(|s| crate::Error::Misspelt {
        kind: noun.to_string(),
        name: name.to_string(),
        suggestion: s.to_string(),
        known: builtins.join(", "),
    })
}

/// Whether `name` is a built-in of `kind`.
pub fn is(kind: Kind, name: &str) -> bool {
    names(kind).contains(&name)
}

/// The TOML text of a built-in catalog or rule set, with the origin its errors name
/// (`built-in catalog paper-table1`).
pub fn text(kind: Kind, name: &str) -> Option<(&'static str, String)> {
    let table: &[(&str, &str)] = match kind {
        Kind::Catalog => &CATALOGS,
        Kind::Rules => &RULES,
        _ => return None,
    };
    table
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| (*t, format!("built-in {} {n}", kind.noun())))
}

/// The names as a fix lists them: `` `a`, `b` or `c` ``.
pub fn one_of(kind: Kind) -> String {
    one_of_names(&names(kind))
}

/// `` `a`, `b` or `c` `` for any names.
pub fn one_of_names(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_loads() {
        for (name, make) in SPACES {
            assert_eq!(make().name, name);
            assert_eq!(StateSpace::preset(name).unwrap(), make());
        }
        for (name, make) in ACTION_SETS {
            assert_eq!(ActionSet::preset(name).unwrap(), make());
        }
        for name in names(Kind::Catalog) {
            crate::goal::Catalog::load(name).unwrap();
        }
        for name in names(Kind::Rules) {
            crate::compound::Compound::load(name, &Default::default()).unwrap();
        }
        for name in names(Kind::Arena) {
            goalrl_sim::Arena::preset(name).unwrap();
        }
    }

    #[test]
    fn a_misspelt_built_in_is_an_error_of_its_own() {
        let e = misspelt(Kind::Catalog, "paper-tabel1")
            .expect("close to paper-table1")
            .to_string();
        assert!(
            e.starts_with("unknown catalog `paper-tabel1`: did you mean `paper-table1`? (built-in: paper-table1,"),
            "{e}"
        );
        assert!(
            misspelt(Kind::Rules, "my-rules.toml").is_none(),
            "far from every built-in: a file"
        );
        let e = crate::space::StateSpace::preset("section44").unwrap_err().to_string();
        assert!(e.contains("(did you mean `section4`?)"), "{e}");
        let e = crate::goal::Catalog::load("paper-tabel4").unwrap_err().to_string();
        assert!(e.contains("did you mean `paper-table4`?"), "{e}");
    }

    #[test]
    fn fixes_list_every_name() {
        assert_eq!(one_of(Kind::Space), "`section4`, `section4-lr` or `section5`");
        assert_eq!(one_of(Kind::ActionSet), "`section4` or `section5`");
        assert_eq!(one_of_names(&["x"]), "`x`");
        assert!(text(Kind::Catalog, "paper-table1").is_some() && text(Kind::Space, "section4").is_none());
    }
}
