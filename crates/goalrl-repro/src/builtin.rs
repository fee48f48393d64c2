//! The registry of built-ins: the core's ([`goalrl::builtin`]: arenas, state spaces, action
//! sets, catalogs, rule sets) and the paper's experiments. Loaders, fixes and the CLI's help
//! read every list from here.
//!
//! The experiment files live in this crate's `experiments/` folder and are compiled in.

pub use goalrl::builtin::{is, names, one_of, one_of_names, text, Kind, Named, ACTION_SETS, CATALOGS, RULES, SPACES};

/// The paper's experiments, as TOML: Tables 1–5 and Section 4.1's small arena.
pub const EXPERIMENTS: [(&str, &str); 6] = [
    (
        "table1-maintenance",
        include_str!("../experiments/table1-maintenance.toml"),
    ),
    ("table2-approach", include_str!("../experiments/table2-approach.toml")),
    ("table3-avoidance", include_str!("../experiments/table3-avoidance.toml")),
    (
        "table4-achievement",
        include_str!("../experiments/table4-achievement.toml"),
    ),
    ("small-arena", include_str!("../experiments/small-arena.toml")),
    ("table5-compound", include_str!("../experiments/table5-compound.toml")),
];

/// The built-in experiments' ids, in order.
pub fn experiment_ids() -> Vec<&'static str> {
    EXPERIMENTS.iter().map(|(id, _)| *id).collect()
}

/// A built-in experiment's TOML text and the origin its errors name.
pub fn experiment(id: &str) -> Option<(&'static str, String)> {
    EXPERIMENTS
        .iter()
        .find(|(n, _)| *n == id)
        .map(|(n, t)| (*t, format!("built-in experiment {n}")))
}

// The tests of this module: tests/integration/builtin.rs.
