//! State spaces: named attributes, the state vector, and its discretisation to one dense index.
//!
//! Two things are kept apart. The **state vector** holds what the agent perceives —
//! continuous wheel speeds and orientation, binary sensors. The **learning state** is its discretisation: each attribute is cut into bins
//! (the paper: speeds and orientation in 9 equal bins over `[-π, π]`, binary attributes in 2) and
//! the bin numbers are combined in mixed radix into one integer, the Q-table's index. Rewards,
//! events and distances can be computed on either (`RewardParams::on`); on the learning state
//! each attribute is replaced by its bin's representative value ([`Binning::representative`]).
//!
//! **Spaces are data.** A space is a list of attributes, each an [`Observable`] and a
//! [`Binning`] (`binning.rs`: uniform, centred, edges, binary); the built-ins are space files
//! compiled in (`crates/goalrl/spaces/`), and an experiment, a catalog or Python names a space
//! by a built-in name, a file or a table written in place ([`SpaceRef`]). [`StateSpace::validate`]
//! checks the structure; [`StateSpace::check_observed`] that the robot observes every attribute
//! (what learning in the simulator needs; a space for rewards over vectors of one's own may
//! name anything). docs/DEFINITIONS.md, "State spaces", gives the format.
//!
//! **What an attribute is** is decided here and nowhere else: whether it is an angle
//! ([`Attribute::is_angle`], the `angle` flag of the file), binary ([`Attribute::is_binary`], its
//! binning), and what it reads from the robot ([`Attribute::observable`], from its name:
//! [`Attribute::is_heading`], [`Attribute::is_wheel_speed`], [`Attribute::is_sensor`]). The
//! environment, goal generation, screening and the opportunity maps ask these methods instead
//! of matching names themselves.
//!
//! **Events.** The event of a step, `E_t = S_t − S_{t−1}` (the paper's Section 3.4, Equation
//! 7), is computed attribute by attribute by [`change`], the one definition in the crate. Its
//! one choice is whether an angle's change is wrapped to `[-π, π]`, and the callers make it
//! differently on purpose, as the results always have:
//!
//! - rewards (`Distance::event`, Equation 7) wrap only with the angle-aware distance; with the
//!   paper's Euclidean distance the event is the plain difference as printed, so a turn across
//!   ±π is a change of about ±2π (wrapping it there would change the published results);
//! - goal generation (experience gathering, [`StateSpace::event`]) and screening's one-step
//!   bounds always wrap, so that a small turn across ±π clusters with the other small turns
//!   and is bounded by what one step can turn.

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;
use std::path::Path;

use goalrl_sim::{LEFT, RIGHT};

use crate::error::{Error, Result};
use crate::names::Kind;

mod binning;

pub use binning::{parse_pi, Binning, MAX_BINS};

/// The built-in state spaces, by name, as the space files a user writes (`crates/goalrl/spaces/`,
/// compiled in): Section 4's `[ωR, ωL, θ, six IR]`, the same with the wheels swapped (a
/// sensitivity reading, docs/REPRODUCTION.md), and Section 5's binary space.
pub const SPACES: [(&str, &str); 3] = [
    ("section4", include_str!("../../../spaces/section4.toml")),
    ("section4-lr", include_str!("../../../spaces/section4-lr.toml")),
    ("section5", include_str!("../../../spaces/section5.toml")),
];

/// The most discrete states a space may have: 2⁵³, so that every state's index is exact in an
/// `f64` (Python, JSON) and the mixed-radix index cannot overflow.
pub const MAX_STATES: u64 = 1 << 53;

/// One attribute's part of the event `E_t = S_t − S_{t−1}` (Section 3.4): `cur − prev`, wrapped
/// to `[-π, π]` when `wrap` is true (for an angle, when the caller wraps angles; see the module
/// documentation for who does).
#[inline(always)]
pub fn change(prev: f64, cur: f64, wrap: bool) -> f64 {
    if wrap {
        goalrl_sim::wrap_angle(cur - prev)
    } else {
        cur - prev
    }
}

/// What one state attribute reads from the robot, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observable {
    /// Measured right (`wR`) or left (`wL`) wheel speed, rad/s.
    WheelSpeed(usize),
    /// Wheel direction, 1 = forward (measured speed ≥ 0): `wR_dir`, `wL_dir`.
    WheelDir(usize),
    /// Orientation θ in `[-π, π]`: `theta`.
    Theta,
    /// Binary IR sensor ps`i`: `sL` (ps5), `sR` (ps2), `sFL` (ps7), `sFR` (ps0), `sRL` (ps4),
    /// `sRR` (ps3), or `ps0`..`ps7`.
    Ir(usize),
    /// Ground sensor: `gL` (gs0), `gC` (gs1), `gR` (gs2); 1 = dark.
    Ground(usize),
    /// Position x or y, metres (`x`, `y`), for spaces of one's own.
    Position(usize),
}

impl Observable {
    /// The observable an attribute name stands for.
    pub fn from_name(name: &str) -> Option<Self> {
        use Observable::*;
        Some(match name {
            "wR" => WheelSpeed(RIGHT),
            "wL" => WheelSpeed(LEFT),
            "wR_dir" => WheelDir(RIGHT),
            "wL_dir" => WheelDir(LEFT),
            "theta" => Theta,
            "sL" => Ir(5),
            "sR" => Ir(2),
            "sFL" => Ir(7),
            "sFR" => Ir(0),
            "sRL" => Ir(4),
            "sRR" => Ir(3),
            "gL" => Ground(0),
            "gC" => Ground(1),
            "gR" => Ground(2),
            "x" => Position(0),
            "y" => Position(1),
            _ => {
                let n = name.strip_prefix("ps")?.parse::<usize>().ok()?;
                if n < 8 {
                    Ir(n)
                } else {
                    return None;
                }
            }
        })
    }

    /// Every name understood by [`Observable::from_name`], one by one (for "did you mean").
    pub const LIST: [&'static str; 24] = [
        "wR", "wL", "wR_dir", "wL_dir", "theta", "sL", "sR", "sFL", "sFR", "sRL", "sRR", "ps0", "ps1", "ps2", "ps3",
        "ps4", "ps5", "ps6", "ps7", "gL", "gC", "gR", "x", "y",
    ];

    /// The names understood by [`Observable::from_name`].
    pub const NAMES: &'static str =
        "wR, wL, wR_dir, wL_dir, theta, sL, sR, sFL, sFR, sRL, sRR, ps0..ps7, gL, gC, gR, x, y";
}

/// One named attribute of a state space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Attribute {
    /// The name, which also says what is observed ([`Attribute::observable`]).
    pub name: String,
    /// How it is discretised.
    pub binning: Binning,
    /// Whether the value is an angle in `[-π, π]` (for angle-aware distances).
    #[serde(default)]
    pub angle: bool,
}

impl Attribute {
    /// Whether the value is an angle in `[-π, π]` (the `angle` flag).
    #[inline]
    pub fn is_angle(&self) -> bool {
        self.angle
    }

    /// Whether the attribute is binary (0 or 1, [`Binning::Binary`]).
    #[inline]
    pub fn is_binary(&self) -> bool {
        matches!(self.binning, Binning::Binary)
    }

    /// What the attribute reads from the robot, by its name; `None` for a name the e-puck does
    /// not observe.
    pub fn observable(&self) -> Option<Observable> {
        Observable::from_name(&self.name)
    }

    /// Whether the attribute is the robot's orientation θ.
    pub fn is_heading(&self) -> bool {
        self.observable() == Some(Observable::Theta)
    }

    /// Whether the attribute is a measured wheel speed (`wR`, `wL`).
    pub fn is_wheel_speed(&self) -> bool {
        matches!(self.observable(), Some(Observable::WheelSpeed(_)))
    }

    /// Whether the attribute is a sensor of the surroundings: an IR proximity or a ground sensor.
    pub fn is_sensor(&self) -> bool {
        matches!(self.observable(), Some(Observable::Ir(_) | Observable::Ground(_)))
    }
}

/// An ordered list of named attributes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateSpace {
    /// The space's name.
    pub name: String,
    /// The attributes, in order.
    pub attributes: Vec<Attribute>,
}

impl StateSpace {
    /// Section 4's space: `[ωR, ωL, θ, sL, sR, sFL, sFR, sRL, sRR]`, speeds and θ in 9 bins over
    /// `[-π, π]`, six binary proximity sensors: 9·9·9·2⁶ = 46,656 states.
    pub fn section4() -> Self {
        Self::builtin("section4")
    }

    /// Section 4's space with the wheels in the other order, `[ωL, ωR, θ, …]`: the reading under
    /// which the paper's event goals are physically consistent (docs/REPRODUCTION.md, "Wheel
    /// order"), for sensitivity runs.
    pub fn section4_lr() -> Self {
        Self::builtin("section4-lr")
    }

    /// Section 5's space: `[ωR-dir, ωL-dir, sL, sR, sFL, sFR, sRL, sRR, gL, gC, gR]`, all binary
    /// (wheel direction 1 = forward; ground 1 = dark): 2¹¹ = 2,048 states.
    pub fn section5() -> Self {
        Self::builtin("section5")
    }

    /// A built-in space's file, parsed (tested for every entry of [`SPACES`]).
    fn builtin(name: &str) -> Self {
        let (text, origin) = crate::names::text(&SPACES, Kind::Space, name).expect("a built-in space");
        Self::from_toml(text, &origin).expect("built-in spaces parse")
    }

    /// A preset by name ([`SPACES`]: `section4`, `section4-lr`, `section5`).
    pub fn preset(name: &str) -> Result<Self> {
        match crate::names::text(&SPACES, Kind::Space, name) {
            Some((text, origin)) => Self::from_toml(text, &origin),
            None => Err(crate::names::unknown(
                &SPACES,
                Kind::Space,
                "space",
                name,
                ", or a space file",
            )),
        }
    }

    /// Parses and validates a space file's text (docs/DEFINITIONS.md, "State spaces");
    /// `origin` names the file in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        let s: StateSpace = toml::from_str(text).map_err(|e| Error::Parse {
            origin: origin.to_string(),
            message: goalrl_sim::input::toml_message(origin, text, &e),
        })?;
        s.validate(origin)?;
        Ok(s)
    }

    /// A built-in space by name, or a space file (read with the input limits of every
    /// configuration file).
    pub fn load(name_or_path: &str) -> Result<Self> {
        if crate::names::text(&SPACES, Kind::Space, name_or_path).is_some() {
            return Self::preset(name_or_path);
        }
        if let Some(e) = crate::names::misspelt(Kind::Space.noun(), name_or_path, &crate::names::keys(&SPACES)) {
            return Err(e);
        }
        Self::from_file(name_or_path)
    }

    /// A space file, read with the input limits of every configuration file.
    fn from_file(path: &str) -> Result<Self> {
        let text = Error::read_config(Path::new(path))?;
        Self::from_toml(&text, path)
    }

    /// The space's file text: what [`StateSpace::from_toml`] reads back to an equal space.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("spaces serialise")
    }

    /// Number of attributes.
    pub fn len(&self) -> usize {
        self.attributes.len()
    }

    /// Whether there are no attributes.
    pub fn is_empty(&self) -> bool {
        self.attributes.is_empty()
    }

    /// Position of an attribute by name.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.attributes.iter().position(|a| a.name == name)
    }

    /// The attributes' names.
    pub fn names(&self) -> Vec<&str> {
        self.attributes.iter().map(|a| a.name.as_str()).collect()
    }

    /// Number of discrete states (the product of the bin counts), saturating at `u64::MAX`.
    pub fn num_states(&self) -> u64 {
        self.attributes
            .iter()
            .fold(1u64, |n, a| n.saturating_mul(a.binning.bins() as u64))
    }

    /// The dense index of a state vector: bins combined in mixed radix, first attribute most
    /// significant.
    #[inline]
    pub fn index(&self, v: &[f64]) -> u64 {
        debug_assert_eq!(v.len(), self.attributes.len());
        let mut idx = 0u64;
        for (a, &x) in self.attributes.iter().zip(v) {
            idx = idx * a.binning.bins() as u64 + a.binning.bin(x) as u64;
        }
        idx
    }

    /// The learning state of a state vector: every attribute replaced by its bin's
    /// representative ([`Binning::quantise`]).
    pub fn learning_state(&self, v: &[f64]) -> Vec<f64> {
        self.attributes
            .iter()
            .zip(v)
            .map(|(a, &x)| a.binning.quantise(x))
            .collect()
    }

    /// Whether attribute `i` is an angle ([`Attribute::is_angle`]).
    pub fn is_angle(&self, i: usize) -> bool {
        self.attributes[i].is_angle()
    }

    /// Per attribute, whether it is an angle ([`Attribute::is_angle`]).
    pub fn angles(&self) -> Vec<bool> {
        self.attributes.iter().map(Attribute::is_angle).collect()
    }

    /// The event `E_t` of the step from `prev` to `cur`, attribute by attribute, every angle's
    /// change wrapped to `[-π, π]` ([`change`]): the events goal generation gathers and screening
    /// bounds. (Rewards wrap only with the angle-aware distance; see the module documentation.)
    pub fn event<'a>(&'a self, prev: &'a [f64], cur: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
        debug_assert!(prev.len() == self.len() && cur.len() == self.len());
        self.attributes
            .iter()
            .zip(prev.iter().zip(cur))
            .map(|(a, (&p, &c))| change(p, c, a.is_angle()))
    }

    /// Checks that every attribute is something the e-puck observes ([`Observable`]): what a
    /// space needs to be learned in by the simulated robot (an experiment's space). A space for
    /// rewards over vectors of one's own (Python) may name anything; [`StateSpace::validate`]
    /// checks the rest.
    pub fn check_observed(&self, origin: &str) -> Result<()> {
        for (i, a) in self.attributes.iter().enumerate() {
            if a.observable().is_none() {
                let guess = goalrl_sim::input::closest(&a.name, &Observable::LIST)
                    .map(|c| format!(" (did you mean `{c}`?)"))
                    .unwrap_or_default();
                return Err(Error::invalid(
                    origin,
                    format!("attributes[{i}].name"),
                    format!("`{}` is not something the e-puck observes{guess}", a.name),
                    format!("use one of {}", Observable::NAMES),
                ));
            }
        }
        Ok(())
    }

    /// Checks the attributes (each named once) and their bins, and that the number of states
    /// stays within [`MAX_STATES`]; `origin` names the file in errors.
    pub fn validate(&self, origin: &str) -> Result<()> {
        if self.attributes.is_empty() {
            return Err(Error::invalid(
                origin,
                "attributes",
                "is empty",
                "list at least one attribute",
            ));
        }
        for (i, a) in self.attributes.iter().enumerate() {
            let field = format!("attributes[{i}]");
            if let Some(j) = self.attributes[..i].iter().position(|b| b.name == a.name) {
                return Err(Error::invalid(
                    origin,
                    format!("{field}.name"),
                    format!("`{}` is attributes[{j}] already", a.name),
                    "name each attribute once",
                ));
            }
            a.binning.validate(origin, &format!("{field} ({}).binning", a.name))?;
        }
        let states = self
            .attributes
            .iter()
            .try_fold(1u64, |n, a| n.checked_mul(a.binning.bins() as u64))
            .filter(|&n| n <= MAX_STATES);
        if states.is_none() {
            return Err(Error::invalid(
                origin,
                "attributes",
                format!("together give more than 2^53 states ({})", self.size_text()),
                "use fewer bins or fewer attributes",
            ));
        }
        Ok(())
    }

    /// The bin counts as a product, `9 × 9 × 9 × 2⁶`: how the report and errors state a
    /// space's size.
    pub fn size_text(&self) -> String {
        let mut parts: Vec<String> = Vec::new();
        let mut binary = 0;
        for a in &self.attributes {
            match a.binning.bins() {
                2 if a.is_binary() => binary += 1,
                n => parts.push(n.to_string()),
            }
        }
        match binary {
            0 => {}
            1 => parts.push("2".into()),
            k => parts.push(format!("2^{k}")),
        }
        parts.join(" × ")
    }
}

// Where a space comes from: a built-in name, a space file, or a table written in place.
//
// An experiment's `space`, a goal catalog's `space` and a Python `space=` argument all take
// the same three forms, and all three are read by [`SpaceRef`]:
//
// ```toml
// space = "section4"                          # a built-in (crates/goalrl/spaces/*.toml)
// space = "spaces/fine-17.toml"               # a space file, relative to the file naming it
// space = { name = "mine", attributes = [ { name = "wR", binning = { kind = "uniform", min = "-pi", max = "pi", bins = 17 } } ] }
// ```
//
// A space file holds exactly the table of the third form (`name`, `[[attributes]]`); the
// built-ins are written in it, so `crates/goalrl/spaces/section4.toml` is a template. The
// deserialiser is written by hand rather than derived as an untagged enum: an untagged enum
// reports any mistake inside a written space as "did not match any variant", where this one
// passes the space's own error through (an unknown field with its closest known one, a bad
// binning kind).

/// A state space as a file or argument names it: a built-in or a space file by name, or
/// written in place.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum SpaceRef {
    /// A built-in space (`section4`, `section4-lr`, `section5`) or the path of a space file.
    Preset(String),
    /// A space written in place: a table of `name` and `attributes`.
    Inline(StateSpace),
}

impl Default for SpaceRef {
    /// Section 4's space, the default of every experiment.
    fn default() -> Self {
        SpaceRef::Preset("section4".into())
    }
}

impl SpaceRef {
    /// The state space meant, validated; a file's relative path resolves against `base` (the
    /// folder of the file that names it).
    pub fn resolve(&self, base: Option<&Path>) -> Result<StateSpace> {
        match self {
            SpaceRef::Preset(name) => match self.file(base) {
                None => StateSpace::preset(name),
                Some(path) => {
                    // A name that is no file but close to a built-in is a misspelling of it.
                    if !Path::new(&path).exists() {
                        let names = crate::names::keys(&SPACES);
                        if let Some(e) = crate::names::misspelt(Kind::Space.noun(), name, &names) {
                            return Err(e);
                        }
                    }
                    StateSpace::from_file(&path)
                }
            },
            SpaceRef::Inline(s) => {
                s.validate(&format!("space `{}`", s.name))?;
                Ok(s.clone())
            }
        }
    }

    /// The space file this names, resolved against `base`; `None` for a built-in or a space
    /// written in place.
    pub fn file(&self, base: Option<&Path>) -> Option<String> {
        match self {
            SpaceRef::Preset(name) if crate::names::text(&SPACES, Kind::Space, name).is_none() => {
                Some(crate::resolve_path(base, name, false))
            }
            _ => None,
        }
    }

    /// How errors name it: the name or path, or the written space's name.
    pub fn describe(&self) -> String {
        match self {
            SpaceRef::Preset(name) => format!("`{name}`"),
            SpaceRef::Inline(s) => format!("the space `{}` written in place", s.name),
        }
    }
}

impl<'de> Deserialize<'de> for SpaceRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SpaceRef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a built-in space's name, a space file, or a table of `name` and `attributes`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<SpaceRef, E> {
                Ok(SpaceRef::Preset(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, m: A) -> std::result::Result<SpaceRef, A::Error> {
                StateSpace::deserialize(de::value::MapAccessDeserializer::new(m)).map(SpaceRef::Inline)
            }
        }
        d.deserialize_any(V)
    }
}

// The tests of this module: tests/integration/learn_space.rs.
