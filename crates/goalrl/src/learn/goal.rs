//! Goals and goal catalogs.
//!
//! A goal is a point in a named state space: a *state* goal (to maintain, approach or avoid) or an
//! *event* goal (a change `E_t = S_t − S_{t−1}` to achieve). Catalogs are TOML files; the paper's
//! Table 1 and Table 4 ship in `catalog/`, and generated catalogs use the same format:
//!
//! ```toml
//! name = "paper-table1"
//! kind = "state"            # or "event"
//! space = "section4"        # a preset, or an inline [space] table
//! source = "Dhakan et al., Table 1"
//!
//! [[goal]]
//! id = "G1"
//! values = [2.5, 2.5, 1.8, 0, 0, 0, 0, 0, 0]
//! meaning = "Move forward at high speed"
//! valid = true              # the paper's "Is Goal Valid?" column, when known
//! note = ""                 # transcription notes
//! cluster_size = 0          # provenance, for generated goals
//! free = ["sRL", "sRR"]     # attributes the goal leaves free (optional)
//! ```
//!
//! A goal constrains every attribute of its space unless it names some as `free`: their values
//! are then ignored by every distance (rewards, screening, matching), so "maintain moving
//! forward" in Section 5's space can mean the wheel directions alone, whatever the sensors read.
//! The paper's goals are cluster centres and constrain everything; the masks serve the goals
//! that its compound rules name (Section 5), where the rule's condition already fixes the
//! sensors.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

use crate::error::{Error, Result};
use crate::learn::space::StateSpace;
use crate::names::{self, keys, Kind};

/// The built-in goal catalogs, as TOML: the paper's Tables 1 and 4, and the goals and events the
/// Section 5 rule sets name.
pub const CATALOGS: [(&str, &str); 4] = [
    ("paper-table1", include_str!("../../catalog/paper-table1.toml")),
    ("paper-table4", include_str!("../../catalog/paper-table4.toml")),
    ("section5-goals", include_str!("../../catalog/section5-goals.toml")),
    ("section5-events", include_str!("../../catalog/section5-events.toml")),
];

/// State goals are maintained, approached or avoided; event goals are achieved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GoalKind {
    /// A state to maintain, approach or avoid (Tables 1–3).
    State,
    /// An event, a change of state, to achieve (Table 4).
    Event,
}

/// One goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// The goal's id (`G1`, `aG5`).
    pub id: String,
    /// Attribute values, in the catalog's state space order.
    pub values: Vec<f64>,
    /// A human description ("move forward at high speed").
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub meaning: String,
    /// Whether the goal is valid (the paper's column, or the screening's verdict).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub valid: Option<bool>,
    /// Why it is not valid, or a transcription note.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub note: String,
    /// Number of experiences in the goal's cluster, for generated goals.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cluster_size: Option<u64>,
    /// Attributes (by name) the goal leaves free: they do not count in any distance.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub free: Vec<String>,
}

impl Goal {
    /// `free[i]`: whether the goal leaves attribute `i` of `space` free. Names were checked
    /// against the catalog's space at load.
    pub fn free_mask(&self, space: &StateSpace) -> Vec<bool> {
        space.attributes.iter().map(|a| self.free.contains(&a.name)).collect()
    }

    /// Whether the goal constrains attribute `i` of `space`.
    pub fn constrains(&self, space: &StateSpace, i: usize) -> bool {
        !self.free.contains(&space.attributes[i].name)
    }
}

/// The space of a catalog: a built-in name, a space file (relative to the catalog), or inline
/// ([`crate::learn::space::SpaceRef`]).
pub use crate::learn::space::SpaceRef;

/// A set of goals in one state space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalog {
    /// The catalog's name.
    pub name: String,
    /// Whether its goals are states or events.
    pub kind: GoalKind,
    /// The space its values live in.
    pub space: SpaceRef,
    /// Where the goals come from (a paper table, a generation run).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub source: String,
    /// Settings of the run that generated the catalog (free-form, for provenance).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub generation: BTreeMap<String, toml::Value>,
    /// The goals (`[[goal]]`).
    #[serde(rename = "goal")]
    pub goals: Vec<Goal>,
}

impl Catalog {
    /// Parses and validates catalog text; `origin` names the file in errors. A space file it
    /// names is read (relative to `origin`'s folder) and kept in the catalog, inline.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        let mut c: Catalog = toml::from_str(text).map_err(|e| Error::Parse {
            origin: origin.to_string(),
            message: goalrl_sim::input::toml_message(origin, text, &e),
        })?;
        if let SpaceRef::Preset(name) = &c.space {
            if !crate::names::keys(&crate::learn::space::SPACES).contains(&name.as_str()) {
                let base = Path::new(origin).parent();
                let space = c.space.resolve(base).map_err(|e| {
                    e.within(
                        origin,
                        "space",
                        &format!("cannot load `{name}`"),
                        "name a built-in space or a space file",
                    )
                })?;
                c.space = SpaceRef::Inline(space);
            }
        }
        c.validate(origin)?;
        Ok(c)
    }

    /// Reads a catalog file, or a built-in catalog by name ([`CATALOGS`]:
    /// `paper-table1`, `paper-table4`, `section5-goals`, `section5-events`).
    pub fn load(name_or_path: &str) -> Result<Self> {
        if let Some((text, origin)) = names::text(&CATALOGS, Kind::Catalog, name_or_path) {
            return Self::from_toml(text, &origin);
        }
        if let Some(e) = names::misspelt(Kind::Catalog.noun(), name_or_path, &keys(&CATALOGS)) {
            return Err(e);
        }
        let text = Error::read_config(Path::new(name_or_path))?;
        Self::from_toml(&text, name_or_path)
    }

    /// Checks ids, lengths and values against the space.
    pub fn validate(&self, origin: &str) -> Result<()> {
        let space = self.space.resolve(None).map_err(|_| {
            Error::invalid(
                origin,
                "space",
                format!("{} is not a known state space", self.space.describe()),
                format!(
                    "use {}, a space file or an inline [space] table",
                    names::one_of_names(&keys(&crate::learn::space::SPACES))
                ),
            )
        })?;
        check_catalog_file(self, origin)?;
        let mut ids = std::collections::BTreeSet::new();
        for (i, g) in self.goals.iter().enumerate() {
            if g.id.trim().is_empty() {
                return Err(Error::invalid(
                    origin,
                    format!("goal[{i}].id"),
                    "is empty",
                    "give every goal an id",
                ));
            }
            if !ids.insert(g.id.as_str()) {
                return Err(Error::invalid(
                    origin,
                    format!("goal[{i}].id"),
                    format!("`{}` appears twice", g.id),
                    "give every goal a unique id",
                ));
            }
            check_goal(origin, i, g, &space)?;
        }
        Ok(())
    }

    /// The resolved state space.
    pub fn state_space(&self) -> StateSpace {
        self.space.resolve(None).expect("validated at load")
    }

    /// The goal with id `id`.
    pub fn get(&self, id: &str) -> Option<&Goal> {
        self.goals.iter().find(|g| g.id == id)
    }

    /// TOML text of the catalog.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("catalogs serialise")
    }
}

/// The most goals a catalog may hold: as many as one `goals generate` clustering can find
/// (its `MAX_CLUSTERS`, checked at compile time there), so that every generated catalog loads.
pub const MAX_GOALS: usize = 2_000;

/// Goal `i` of a catalog, `g`, against the catalog's `space`: one value per attribute, its free
/// attributes ([`check_free`]), finite values.
fn check_goal(origin: &str, i: usize, g: &Goal, space: &StateSpace) -> Result<()> {
    if g.values.len() != space.len() {
        return Err(Error::invalid(
            origin,
            format!("goal[{i}] ({}).values", g.id),
            format!(
                "has {} values but the space `{}` has {} attributes ({})",
                g.values.len(),
                space.name,
                space.len(),
                space.names().join(", ")
            ),
            format!("write exactly {} values, one per attribute", space.len()),
        ));
    }
    check_free(origin, i, g, space)?;
    if let Some(k) = g.values.iter().position(|v| !v.is_finite()) {
        return Err(Error::invalid(
            origin,
            format!("goal[{i}] ({}).values[{k}]", g.id),
            "is not a finite number",
            "write a finite number (no nan or inf)",
        ));
    }
    Ok(())
}

/// Goal `i`'s free attributes (`g.free`): attributes of `space`, each named once, not all of
/// them.
fn check_free(origin: &str, i: usize, g: &Goal, space: &StateSpace) -> Result<()> {
    for (k, name) in g.free.iter().enumerate() {
        if space.position(name).is_none() {
            return Err(Error::invalid(
                origin,
                format!("goal[{i}] ({}).free[{k}]", g.id),
                format!("`{name}` is not an attribute of `{}`", space.name),
                format!("name attributes of the space: {}", space.names().join(", ")),
            ));
        }
        if g.free[..k].contains(name) {
            return Err(Error::invalid(
                origin,
                format!("goal[{i}] ({}).free[{k}]", g.id),
                format!("`{name}` is listed twice"),
                "name each free attribute once",
            ));
        }
    }
    if g.free.len() == space.len() {
        return Err(Error::invalid(
            origin,
            format!("goal[{i}] ({}).free", g.id),
            "leaves every attribute free, so every state would be at distance 0",
            "constrain at least one attribute",
        ));
    }
    Ok(())
}

/// What a catalog's loader does not see field by field: at least one goal, goal ids that can
/// name rows (and so files), text that can be drawn.
fn check_catalog_file(c: &Catalog, origin: &str) -> Result<()> {
    crate::input::text(origin, "name", &c.name)?;
    crate::input::text(origin, "source", &c.source)?;
    if c.goals.is_empty() {
        return Err(Error::invalid(
            origin,
            "goal",
            "is empty: the catalog has no goals",
            "add at least one [[goal]] table with an id and values",
        ));
    }
    if c.goals.len() > MAX_GOALS {
        return Err(Error::invalid(
            origin,
            "goal",
            format!(
                "holds {} goals, more than the {MAX_GOALS} a catalog may hold (each goal becomes a row of \
                 trials, a table line and a panel)",
                c.goals.len()
            ),
            format!(
                "split the catalog, or keep the goals you want to learn (`only = [...]` in an experiment \
                 picks some; `goals generate` writes at most {MAX_GOALS})"
            ),
        ));
    }
    for (i, g) in c.goals.iter().enumerate() {
        crate::input::name(origin, format!("goal[{i}].id"), &g.id)?;
        crate::input::text(origin, format!("goal[{i}] ({}).meaning", g.id), &g.meaning)?;
        crate::input::text(origin, format!("goal[{i}] ({}).note", g.id), &g.note)?;
    }
    Ok(())
}

// The tests of this module: tests/integration/learn_goal.rs.
