//! State spaces: named attributes, the state vector, and its discretisation to one dense index.
//!
//! Two things are kept apart. The **state vector** holds what the agent perceives —
//! continuous wheel speeds and orientation, binary sensors. The **learning state** is its discretisation: each attribute is cut into bins
//! (the paper: speeds and orientation in 9 equal bins over `[-π, π]`, binary attributes in 2) and
//! the bin numbers are combined in mixed radix into one integer, the Q-table's index. Rewards,
//! events and distances can be computed on either (`RewardParams::on`); on the learning state
//! each attribute is replaced by its bin's representative value ([`Binning::representative`]).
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

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use goalrl_sim::{LEFT, RIGHT};

use crate::error::{Error, Result};
use crate::names::{Kind, Named};

/// The built-in state spaces, by name: Section 4's `[ωR, ωL, θ, six IR]`, the same with the
/// wheels swapped (a sensitivity reading, docs/REPRODUCTION.md), and Section 5's binary space.
pub const SPACES: [Named<StateSpace>; 3] = [
    ("section4", StateSpace::section4),
    ("section4-lr", StateSpace::section4_lr),
    ("section5", StateSpace::section5),
];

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

    /// The names understood by [`Observable::from_name`].
    pub const NAMES: &'static str =
        "wR, wL, wR_dir, wL_dir, theta, sL, sR, sFL, sFR, sRL, sRR, ps0..ps7, gL, gC, gR, x, y";
}

/// How an attribute is discretised.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Binning {
    /// `bins` equal bins over `[min, max]`; values outside fall in the end bins.
    Uniform {
        /// Lower end of the first bin.
        min: f64,
        /// Upper end of the last bin.
        max: f64,
        /// Number of bins.
        bins: u32,
    },
    /// Two bins: `value >= 0.5` is 1.
    Binary,
}

impl Binning {
    /// Number of bins.
    pub fn bins(&self) -> u32 {
        match *self {
            Binning::Uniform { bins, .. } => bins,
            Binning::Binary => 2,
        }
    }

    /// The bin of a value.
    #[inline]
    pub fn bin(&self, v: f64) -> u32 {
        match *self {
            Binning::Uniform { min, max, bins } => {
                let f = (v - min) / (max - min) * bins as f64;
                // NaN maps to bin 0 (`as` saturates); values at max fall in the last bin.
                (f.max(0.0) as u32).min(bins - 1)
            }
            Binning::Binary => (v >= 0.5) as u32,
        }
    }

    /// The value that stands for bin `k` in the learning state: the bin's centre for uniform
    /// bins (`min + (k + ½)·width`; the centre is the one choice that is symmetric in the bin and
    /// needs no data, where a mean of the experienced values would make the representative depend
    /// on the run), and `k` itself (0 or 1) for binary attributes.
    #[inline]
    pub fn representative(&self, k: u32) -> f64 {
        match *self {
            Binning::Uniform { min, max, bins } => min + (k as f64 + 0.5) * (max - min) / bins as f64,
            Binning::Binary => k as f64,
        }
    }

    /// A value as the learning state sees it: its bin's [`representative`](Self::representative).
    #[inline]
    pub fn quantise(&self, v: f64) -> f64 {
        self.representative(self.bin(v))
    }

    /// Width of one bin (1 for binary attributes).
    pub fn granularity(&self) -> f64 {
        match *self {
            Binning::Uniform { min, max, bins } => (max - min) / bins as f64,
            Binning::Binary => 1.0,
        }
    }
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

fn uniform(name: &str, angle: bool) -> Attribute {
    Attribute {
        name: name.into(),
        binning: Binning::Uniform {
            min: -PI,
            max: PI,
            bins: 9,
        },
        angle,
    }
}

fn binary(name: &str) -> Attribute {
    Attribute {
        name: name.into(),
        binning: Binning::Binary,
        angle: false,
    }
}

impl StateSpace {
    /// Section 4's space: `[ωR, ωL, θ, sL, sR, sFL, sFR, sRL, sRR]`, speeds and θ in 9 bins over
    /// `[-π, π]`, six binary proximity sensors: 9·9·9·2⁶ = 46,656 states.
    pub fn section4() -> Self {
        let mut a = vec![uniform("wR", false), uniform("wL", false), uniform("theta", true)];
        a.extend(["sL", "sR", "sFL", "sFR", "sRL", "sRR"].map(binary));
        StateSpace {
            name: "section4".into(),
            attributes: a,
        }
    }

    /// Section 4's space with the wheels in the other order, `[ωL, ωR, θ, …]`: the reading under
    /// which the paper's event goals are physically consistent (docs/REPRODUCTION.md, "Wheel
    /// order"), for sensitivity runs.
    pub fn section4_lr() -> Self {
        let mut s = Self::section4();
        s.attributes.swap(0, 1);
        s.name = "section4-lr".into();
        s
    }

    /// Section 5's space: `[ωR-dir, ωL-dir, sL, sR, sFL, sFR, sRL, sRR, gL, gC, gR]`, all binary
    /// (wheel direction 1 = forward; ground 1 = dark): 2¹¹ = 2,048 states.
    pub fn section5() -> Self {
        let a = [
            "wR_dir", "wL_dir", "sL", "sR", "sFL", "sFR", "sRL", "sRR", "gL", "gC", "gR",
        ]
        .map(binary)
        .to_vec();
        StateSpace {
            name: "section5".into(),
            attributes: a,
        }
    }

    /// A preset by name ([`SPACES`]: `section4`, `section4-lr`, `section5`).
    pub fn preset(name: &str) -> Result<Self> {
        crate::names::make(&SPACES, Kind::Space, "space", name, ", or define the attributes inline")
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

    /// Checks bins and ranges; `origin` names the file in errors.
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
            if let Binning::Uniform { min, max, bins } = a.binning {
                if !(min.is_finite() && max.is_finite() && max > min) {
                    return Err(Error::invalid(
                        origin,
                        format!("attributes[{i}] ({})", a.name),
                        format!("has range [{min}, {max}]"),
                        "give finite min < max",
                    ));
                }
                if bins == 0 {
                    return Err(Error::invalid(
                        origin,
                        format!("attributes[{i}] ({}).bins", a.name),
                        "is 0",
                        "use at least one bin",
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section4_has_the_papers_size_and_a_dense_index() {
        let s = StateSpace::section4();
        assert_eq!(s.num_states(), 46_656);
        let lo = [-PI, -PI, -PI, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let hi = [PI, PI, PI, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        assert_eq!(s.index(&lo), 0);
        assert_eq!(s.index(&hi), 46_655);
        assert_eq!(StateSpace::section5().num_states(), 2048);
    }

    #[test]
    fn nine_bins_have_the_papers_granularity() {
        // Section 4.4: "the range of 2π radians into 9 buckets gives the granularity of 0.7".
        let b = StateSpace::section4().attributes[0].binning;
        assert!((b.granularity() - 0.698).abs() < 1e-3);
        assert_eq!(b.bin(0.0), 4);
        assert_eq!(b.bin(0.34), 4);
        assert_eq!(b.bin(0.35), 5);
        assert_eq!(b.bin(-10.0), 0);
        assert_eq!(b.bin(f64::NAN), 0);
    }

    #[test]
    fn representatives_are_bin_centres_and_edges_fall_in_the_upper_bin() {
        let b = StateSpace::section4().attributes[0].binning;
        let w = 2.0 * PI / 9.0;
        // Bin 4 is [-w/2, w/2): its centre is 0; the measured full speed π is in bin 8.
        assert_eq!(b.quantise(0.0), 0.0);
        assert!((b.quantise(PI) - (PI - w / 2.0)).abs() < 1e-12);
        assert!((b.quantise(-PI) - (-PI + w / 2.0)).abs() < 1e-12);
        // At an edge the value belongs to the upper bin; just below it, to the lower one.
        let edge = -PI + 5.0 * w;
        assert!((b.quantise(edge) - (edge + w / 2.0)).abs() < 1e-12);
        assert!((b.quantise(edge - 1e-9) - (edge - w / 2.0)).abs() < 1e-12);
        // Out-of-range values fall in the end bins.
        assert_eq!(b.quantise(10.0), b.quantise(PI));
        assert_eq!(Binning::Binary.quantise(0.49), 0.0);
        assert_eq!(Binning::Binary.quantise(0.5), 1.0);
        let s = StateSpace::section4();
        let v = s.learning_state(&[2.5, -1.6, 0.1, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        assert!((v[0] - (PI - w / 2.0)).abs() < 1e-12);
        assert!((v[1] - (-2.0 * w)).abs() < 1e-12, "{}", v[1]);
        assert_eq!(&v[2..], &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn attributes_say_what_they_are() {
        let s = StateSpace::section4();
        let a = &s.attributes;
        assert!(a[0].is_wheel_speed() && a[1].is_wheel_speed() && !a[2].is_wheel_speed());
        assert!(a[2].is_heading() && a[2].is_angle() && !a[0].is_angle());
        assert!(a[3..].iter().all(|x| x.is_binary() && x.is_sensor()));
        assert!(!a[0].is_binary() && !a[2].is_sensor());
        assert_eq!(
            s.angles(),
            [false, false, true, false, false, false, false, false, false]
        );
        let s5 = StateSpace::section5();
        assert!(s5.attributes[..2]
            .iter()
            .all(|x| x.is_binary() && !x.is_sensor() && !x.is_wheel_speed()));
        assert!(s5.attributes[8..].iter().all(|x| x.is_sensor()), "ground sensors");
        let odd = Attribute {
            name: "voltage".into(),
            binning: Binning::Binary,
            angle: false,
        };
        assert_eq!(odd.observable(), None);
        assert!(!odd.is_sensor() && !odd.is_heading());
    }

    #[test]
    fn events_wrap_angles_where_the_caller_asks() {
        // A turn from 3.1 to −3.1 rad is a change of 2π − 6.2 ≈ 0.083 rad when wrapped.
        let w = 2.0 * PI - 6.2;
        assert!((change(3.1, -3.1, true) - w).abs() < 1e-12);
        assert_eq!(change(3.1, -3.1, false), -6.2);
        assert_eq!(change(0.5, 2.0, true), 1.5);
        let s = StateSpace::section4();
        let prev = [1.0, 2.0, 3.1, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let cur = [1.5, 1.0, -3.1, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let e: Vec<f64> = s.event(&prev, &cur).collect();
        assert_eq!((e[0], e[1], e[3], e[4]), (0.5, -1.0, 1.0, -1.0));
        assert!((e[2] - w).abs() < 1e-12, "θ is wrapped: {}", e[2]);
    }

    #[test]
    fn every_index_is_reached_exactly_once() {
        let s = StateSpace::section5();
        let mut seen = vec![false; 2048];
        for i in 0..2048u64 {
            let v: Vec<f64> = (0..11).rev().map(|k| ((i >> k) & 1) as f64).collect();
            let idx = s.index(&v) as usize;
            assert!(!seen[idx]);
            seen[idx] = true;
        }
    }
}
