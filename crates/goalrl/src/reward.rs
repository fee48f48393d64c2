//! The four goal-type reward functions (the paper's Equations 4–7) and their distance.
//!
//! A reward is a function of the *transition* `(S_{t−1}, S_t)`, not of a state: approach and
//! avoidance compare the distances at both ends of the step, and achievement measures the event
//! `E_t = S_t − S_{t−1}`. With `d` the distance, `ρ` the threshold, `σ` the reward on success and
//! `φ` otherwise:
//!
//! | type | success at step t | paper |
//! |---|---|---|
//! | maintenance | `d(S_t, G) < ρ` | Eq. 4 |
//! | approach | `d(S_t, G) < d(S_{t−1}, G)` and `d(S_t, G) > ρ` | Eq. 5 |
//! | avoidance | `d(S_t, G) > d(S_{t−1}, G)` and `d(S_{t−1}, G) > ρ` | Eq. 6 |
//! | achievement | `d(E_t, G) < ρ` | Eq. 7 |
//!
//! Avoidance's two halves are selectable on their own ([`AvoidanceMode`]): *moving away*
//! (`d(S_t, G) > d(S_{t−1}, G)`) and *staying away* (`d(S_t, G) > ρ`; the paper's text says its
//! second condition means "the current state is not G", so the half on its own is written on
//! `S_t`). All comparisons are strict, as in the paper: `d = ρ` is neither maintained nor
//! approached, and equal successive distances neither approach nor avoid.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::space::StateSpace;

/// How far a state (or event) is from a goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Distance {
    /// `√Σ (x_i − g_i)²` — the paper's.
    #[default]
    Euclidean,
    /// `Σ |x_i − g_i|`.
    Manhattan,
    /// `√Σ w_i (x_i − g_i)²`, one non-negative weight per attribute.
    Weighted { weights: Vec<f64> },
    /// Euclidean, with differences of angle attributes wrapped to `[-π, π]` (θ = 3.1 and
    /// θ = −3.1 are 0.08 apart rather than 6.2).
    AngleAware,
}

#[inline]
fn wrap(d: f64) -> f64 {
    goalrl_sim::wrap_angle(d)
}

impl Distance {
    /// Distance of the vector whose `i`-th component is `x(i)` from `g`. `angles[i]` says
    /// whether attribute `i` is an angle.
    #[inline]
    pub fn eval_with(&self, n: usize, x: impl Fn(usize) -> f64, g: &[f64], angles: &[bool]) -> f64 {
        match self {
            Distance::Euclidean => (0..n).map(|i| (x(i) - g[i]).powi(2)).sum::<f64>().sqrt(),
            Distance::Manhattan => (0..n).map(|i| (x(i) - g[i]).abs()).sum(),
            Distance::Weighted { weights } => (0..n).map(|i| weights[i] * (x(i) - g[i]).powi(2)).sum::<f64>().sqrt(),
            Distance::AngleAware => (0..n)
                .map(|i| {
                    let d = x(i) - g[i];
                    if angles[i] { wrap(d) } else { d }.powi(2)
                })
                .sum::<f64>()
                .sqrt(),
        }
    }

    /// `d(s, g)`.
    #[inline]
    pub fn state(&self, s: &[f64], g: &[f64], angles: &[bool]) -> f64 {
        self.eval_with(g.len(), |i| s[i], g, angles)
    }

    /// `d(E, g)` with `E = cur − prev`; with [`Distance::AngleAware`] the event of an angle is
    /// itself wrapped (a step from 3.1 to −3.1 is a change of +0.08).
    #[inline]
    pub fn event(&self, prev: &[f64], cur: &[f64], g: &[f64], angles: &[bool]) -> f64 {
        if matches!(self, Distance::AngleAware) {
            self.eval_with(
                g.len(),
                |i| {
                    if angles[i] {
                        wrap(cur[i] - prev[i])
                    } else {
                        cur[i] - prev[i]
                    }
                },
                g,
                angles,
            )
        } else {
            self.eval_with(g.len(), |i| cur[i] - prev[i], g, angles)
        }
    }

    pub fn validate(&self, origin: &str, n: usize) -> Result<()> {
        if let Distance::Weighted { weights } = self {
            if weights.len() != n {
                return Err(Error::invalid(
                    origin,
                    "reward.distance.weights",
                    format!("has {} weights for {n} attributes", weights.len()),
                    format!("give exactly {n} weights"),
                ));
            }
            if weights.iter().any(|w| !w.is_finite() || *w < 0.0) {
                return Err(Error::invalid(
                    origin,
                    "reward.distance.weights",
                    "has a negative or non-finite weight",
                    "use finite weights >= 0",
                ));
            }
        }
        Ok(())
    }
}

/// `ρ`, `σ`, `φ` and the distance of Equations 4–7.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardParams {
    /// Distance threshold ρ (default 0.9: Section 4.1).
    pub rho: f64,
    /// Reward on success σ (default 1: Section 4.1).
    pub sigma: f64,
    /// Reward otherwise φ, `φ < σ` (default −1: Section 4.1).
    pub phi: f64,
    /// Distance function (default Euclidean: Section 4.1).
    pub distance: Distance,
}

impl Default for RewardParams {
    fn default() -> Self {
        Self {
            rho: 0.9,
            sigma: 1.0,
            phi: -1.0,
            distance: Distance::Euclidean,
        }
    }
}

impl RewardParams {
    /// Checks `ρ > 0`, `φ < σ`, all finite.
    pub fn validate(&self, origin: &str, n: usize) -> Result<()> {
        for (name, v) in [
            ("reward.rho", self.rho),
            ("reward.sigma", self.sigma),
            ("reward.phi", self.phi),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(origin, name, format!("is {v}"), "write a finite number"));
            }
        }
        if self.rho <= 0.0 {
            return Err(Error::invalid(
                origin,
                "reward.rho",
                format!("is {} but the distance threshold must be > 0", self.rho),
                "use a positive threshold, e.g. the paper's 0.9",
            ));
        }
        if self.phi >= self.sigma {
            return Err(Error::invalid(
                origin,
                "reward.phi",
                format!("({}) must be less than reward.sigma ({})", self.phi, self.sigma),
                "make phi < sigma, e.g. the paper's sigma = 1, phi = -1",
            ));
        }
        self.distance.validate(origin, n)
    }
}

/// Which halves of Equation 6 count as avoiding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AvoidanceMode {
    /// Both (the paper's Equation 6).
    #[default]
    Combined,
    /// `d(S_t, G) > d(S_{t−1}, G)` only.
    MovingAway,
    /// `d(S_t, G) > ρ` only.
    StayingAway,
}

/// The goal types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GoalType {
    Maintenance,
    Approach,
    Avoidance,
    Achievement,
}

impl GoalType {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "maintenance" | "maintain" => Some(Self::Maintenance),
            "approach" => Some(Self::Approach),
            "avoidance" | "avoid" => Some(Self::Avoidance),
            "achievement" | "achieve" => Some(Self::Achievement),
            _ => None,
        }
    }
    /// The kind of goal this type takes: events for achievement, states for the others.
    pub fn goal_kind(&self) -> crate::goal::GoalKind {
        match self {
            Self::Achievement => crate::goal::GoalKind::Event,
            _ => crate::goal::GoalKind::State,
        }
    }

    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Maintenance => "maintenance",
            Self::Approach => "approach",
            Self::Avoidance => "avoidance",
            Self::Achievement => "achievement",
        }
    }
}

/// What one step's reward says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// σ on success, φ otherwise.
    pub reward: f64,
    pub success: bool,
    /// `d(S_t, G) < ρ` (counted by M7; for achievement, `d(E_t, G) < ρ`).
    pub within: bool,
}

/// A reward computed from a transition. Implementations must be pure.
pub trait RewardFunction: Sync {
    /// The reward for moving from `prev` to `cur`.
    fn evaluate(&self, prev: &[f64], cur: &[f64]) -> Outcome;
}

/// One goal-type reward for one goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    pub ty: GoalType,
    pub avoidance: AvoidanceMode,
    pub goal: Vec<f64>,
    pub params: RewardParams,
    angles: Vec<bool>,
}

impl Primitive {
    /// A primitive reward; the goal must have one value per attribute of `space`.
    pub fn new(ty: GoalType, goal: Vec<f64>, params: RewardParams, space: &StateSpace) -> Result<Self> {
        params.validate("reward", space.len())?;
        if goal.len() != space.len() {
            return Err(Error::invalid(
                "reward",
                "goal",
                format!(
                    "has {} values for the {} attributes of `{}`",
                    goal.len(),
                    space.len(),
                    space.name
                ),
                "use a goal from a catalog of the same state space",
            ));
        }
        Ok(Self {
            ty,
            avoidance: AvoidanceMode::Combined,
            goal,
            params,
            angles: (0..space.len()).map(|i| space.is_angle(i)).collect(),
        })
    }

    pub fn with_avoidance(mut self, mode: AvoidanceMode) -> Self {
        self.avoidance = mode;
        self
    }

    /// Success of the transition, and whether `S_t` (or `E_t`) is within ρ of the goal.
    #[inline]
    pub fn judge(&self, prev: &[f64], cur: &[f64]) -> (bool, bool) {
        let p = &self.params;
        let (g, a) = (&self.goal[..], &self.angles[..]);
        let rho = p.rho;
        match self.ty {
            GoalType::Maintenance => {
                let d = p.distance.state(cur, g, a); // Eq. 4
                (d < rho, d < rho)
            }
            GoalType::Approach => {
                let d = p.distance.state(cur, g, a);
                let d0 = p.distance.state(prev, g, a);
                (d < d0 && d > rho, d < rho) // Eq. 5
            }
            GoalType::Avoidance => {
                let d = p.distance.state(cur, g, a);
                let d0 = p.distance.state(prev, g, a);
                let ok = match self.avoidance {
                    AvoidanceMode::Combined => d > d0 && d0 > rho, // Eq. 6
                    AvoidanceMode::MovingAway => d > d0,
                    AvoidanceMode::StayingAway => d > rho,
                };
                (ok, d < rho)
            }
            GoalType::Achievement => {
                let d = p.distance.event(prev, cur, g, a); // Eq. 7
                (d < rho, d < rho)
            }
        }
    }
}

impl RewardFunction for Primitive {
    #[inline]
    fn evaluate(&self, prev: &[f64], cur: &[f64]) -> Outcome {
        let (success, within) = self.judge(prev, cur);
        Outcome {
            reward: if success { self.params.sigma } else { self.params.phi },
            success,
            within,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::{Attribute, Binning};

    /// A one-attribute space: distances are plain |x − g|.
    fn line() -> StateSpace {
        StateSpace {
            name: "line".into(),
            attributes: vec![Attribute {
                name: "x".into(),
                binning: Binning::Uniform {
                    min: -10.0,
                    max: 10.0,
                    bins: 20,
                },
                angle: false,
            }],
        }
    }

    fn p(ty: GoalType) -> Primitive {
        Primitive::new(ty, vec![0.0], RewardParams::default(), &line()).unwrap()
    }

    fn ok(r: &Primitive, prev: f64, cur: f64) -> bool {
        r.evaluate(&[prev], &[cur]).success
    }

    #[test]
    fn maintenance_truth_table() {
        let r = p(GoalType::Maintenance);
        assert!(ok(&r, 5.0, 0.5));
        assert!(ok(&r, 5.0, 0.899));
        assert!(!ok(&r, 0.0, 0.9), "d = ρ is not maintained");
        assert!(!ok(&r, 0.0, 1.5));
        let o = r.evaluate(&[0.0], &[0.0]);
        assert_eq!((o.reward, o.within), (1.0, true));
        assert_eq!(r.evaluate(&[0.0], &[2.0]).reward, -1.0);
    }

    #[test]
    fn approach_truth_table() {
        let r = p(GoalType::Approach);
        assert!(ok(&r, 3.0, 2.0), "closer and still outside ρ");
        assert!(!ok(&r, 2.0, 2.0), "equal distances do not approach");
        assert!(!ok(&r, 2.0, 3.0), "moving away");
        assert!(!ok(&r, 2.0, 0.9), "d = ρ: reached, not approaching");
        assert!(!ok(&r, 2.0, 0.5), "inside ρ is not an approach");
        assert!(ok(&r, 2.0, 0.91));
        assert!(ok(&r, -3.0, 1.0), "distance, not position, decreases");
    }

    #[test]
    fn avoidance_truth_table_and_its_halves() {
        let r = p(GoalType::Avoidance);
        assert!(ok(&r, 2.0, 3.0));
        assert!(!ok(&r, 3.0, 3.0), "equal distances do not avoid");
        assert!(!ok(&r, 3.0, 2.0));
        assert!(!ok(&r, 0.9, 2.0), "d(S_t−1) = ρ: was at the goal");
        assert!(!ok(&r, 0.5, 2.0));
        assert!(ok(&r, 0.91, 2.0));
        assert!(r.evaluate(&[2.0], &[0.5]).within, "M7 counts d(S_t) < ρ");
        let m = p(GoalType::Avoidance).with_avoidance(AvoidanceMode::MovingAway);
        assert!(ok(&m, 0.5, 0.6));
        assert!(!ok(&m, 0.6, 0.6));
        let s = p(GoalType::Avoidance).with_avoidance(AvoidanceMode::StayingAway);
        assert!(ok(&s, 3.0, 2.0));
        assert!(!ok(&s, 3.0, 0.9));
        assert!(ok(&s, 3.0, 0.91));
    }

    #[test]
    fn achievement_truth_table() {
        let r = Primitive::new(GoalType::Achievement, vec![1.0], RewardParams::default(), &line()).unwrap();
        assert!(ok(&r, 5.0, 6.0), "event +1 regardless of where it starts");
        assert!(ok(&r, -2.0, -1.5));
        assert!(ok(&r, 0.0, 1.89));
        // The boundary, with a ρ and values exact in binary: d(E, G) = ρ is not achieved.
        let rp = RewardParams {
            rho: 0.5,
            ..Default::default()
        };
        let r = Primitive::new(GoalType::Achievement, vec![1.0], rp, &line()).unwrap();
        assert!(!ok(&r, 0.0, 1.5), "d(E, G) = ρ");
        assert!(!ok(&r, 2.0, 2.5));
        assert!(ok(&r, 2.0, 3.25));
        assert!(!ok(&r, 0.0, 0.0));
    }

    #[test]
    fn angle_aware_distance_wraps_theta() {
        let s = StateSpace::section4();
        let angles: Vec<bool> = (0..9).map(|i| s.is_angle(i)).collect();
        let mut a = [0.0; 9];
        let mut b = [0.0; 9];
        a[2] = 3.1;
        b[2] = -3.1;
        assert!((Distance::Euclidean.state(&a, &b, &angles) - 6.2).abs() < 1e-12);
        assert!((Distance::AngleAware.state(&a, &b, &angles) - (2.0 * std::f64::consts::PI - 6.2)).abs() < 1e-12);
        let zero = [0.0; 9];
        assert!(Distance::AngleAware.event(&a, &b, &zero, &angles) < 0.1);
        assert!((Distance::Manhattan.state(&[1.0, -2.0], &[0.0, 0.0], &[false; 2]) - 3.0).abs() < 1e-12);
        let w = Distance::Weighted {
            weights: vec![4.0, 0.0],
        };
        assert!((w.state(&[1.0, 5.0], &[0.0, 0.0], &[false; 2]) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_refused_with_the_fix() {
        let bad = |rp: RewardParams| {
            Primitive::new(GoalType::Maintenance, vec![0.0], rp, &line())
                .unwrap_err()
                .to_string()
        };
        let e = bad(RewardParams {
            phi: 1.0,
            ..Default::default()
        });
        assert!(e.contains("reward.phi") && e.contains("phi < sigma"), "{e}");
        let e = bad(RewardParams {
            rho: -0.5,
            ..Default::default()
        });
        assert!(e.contains("reward.rho") && e.contains("> 0"), "{e}");
        let e = bad(RewardParams {
            sigma: f64::NAN,
            ..Default::default()
        });
        assert!(e.contains("reward.sigma") && e.contains("finite"), "{e}");
        let e = bad(RewardParams {
            distance: Distance::Weighted {
                weights: vec![1.0, 2.0],
            },
            ..Default::default()
        });
        assert!(e.contains("weights"), "{e}");
    }
}
