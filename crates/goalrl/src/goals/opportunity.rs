//! Opportunity: how likely the robot is to be somewhere a goal can be met (Section 4.1).
//!
//! The paper explains why some goals are not learned by counting: divide the 5 m arena into
//! squares of the sensor range (0.06 m), 83 × 83 of them; the squares not touching a wall,
//! 81 × 81, are where "no obstacle" goals can be met; with 9 orientation and 9 speed buckets the
//! chance of a particular state is `81² / (83² · 9 · 9)` (G1), and for a goal beside one wall at
//! one orientation `81 / (83² · 9 · 9)` (G5, G8). The paper prints these as 0.13% and 0.002%;
//! the expressions evaluate to 1.18% and 0.0145%, which is what this module reports. [`PaperCount`] computes that
//! argument for any square arena.
//!
//! [`geometric_map`] asks the same question of the geometry and of the reward itself: for
//! every cell of a [`Grid`] it places the simulated robot at 3 × 3 positions in the cell, at
//! orientations spread over the whole circle, and asks whether the state it would have there is
//! within ρ of the goal under the experiment's own distance (Equation 4's condition, computed by
//! `Primitive::distance_to`, so on the learning state or the state vector as the rewards are).
//! **The opportunity of a cell** is the share of those sampled poses at which the robot, with
//! some wheel-speed combination its actions can reach ([`WheelReach`]), would be within ρ: θ
//! (and a position, for spaces that have one) comes from the pose, the sensors from what the
//! simulator reads there, the wheels are the reachable values nearest the goal.
//!
//! Why not the goal's own θ bin and sensor pattern only, as the map first did: the reward is
//! not that. On the learning state a state is rewarded when its bin representatives are within
//! ρ = 0.9, and a neighbouring θ bin can be (docs/REPRODUCTION.md, "Distances behind the
//! discussions", tabulates them for Table 1's goals): G5 was rewarded at the left wall where the
//! old map read nothing. The wheels take part in the same distance: a goal whose wheels lie
//! between two bin centres leaves less of ρ for θ. A sensor off by 1 alone puts a state 1 away,
//! beyond the paper's ρ; this is not assumed but computed, so a larger ρ admits near patterns.
//!
//! The map of where reward was *received* (`goalrl_repro::runner::RowRun::reward_map`) is drawn
//! beside it; `goalrl_repro::figures::MapComparison` says how much of one the other covers.
//!
//! [`pattern_map`] keeps the narrower question goal screening asks (`crate::goals::generate`):
//! where the goal's exact sensor pattern is read at all, at any orientation.

use goalrl_sim::{Heading, Simulator, Vec2};
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

use crate::learn::env::ActionSet;
use crate::learn::reward::{Primitive, RewardOn};
use crate::learn::space::{Attribute, Binning, Observable, StateSpace};

/// The cell size of the paper's counting argument: the e-puck's binary sensor range, 0.06 m.
pub const CELL: f64 = 0.06;

/// A square grid over an arena's bounding box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Lower-left corner of the first cell `(x, y)`, metres.
    pub origin: (f64, f64),
    /// Side of a cell, metres.
    pub cell: f64,
    /// Cells along x.
    pub nx: u32,
    /// Cells along y.
    pub ny: u32,
}

/// The most cells a grid has along a side. The geometric map places the robot up to
/// 9 × `samples` times a cell (3 × 3 positions, the headings that can match), so its cost grows
/// with the number of cells: [`CELL`]-sized cells cover arenas up to
/// `MAX_CELLS_PER_SIDE × CELL` ≈ 15 m (the paper's arenas are at most 5 m, 83 cells); larger
/// arenas get larger cells, so a map costs at most 256² cells whatever the arena.
pub const MAX_CELLS_PER_SIDE: u32 = 256;

impl Grid {
    /// Cells of [`CELL`] over the arena's bounds, or larger cells for an arena wider than
    /// [`MAX_CELLS_PER_SIDE`] of them.
    pub fn of(arena: &goalrl_sim::Arena) -> Self {
        let (lo, hi) = arena.bounds;
        let side = (hi.x - lo.x).max(hi.y - lo.y);
        let cell = CELL.max(side / MAX_CELLS_PER_SIDE as f64);
        let count = |len: f64| ((len / cell).floor().min(MAX_CELLS_PER_SIDE as f64) as u32).max(1);
        let (nx, ny) = (count(hi.x - lo.x), count(hi.y - lo.y));
        // Centre the whole cells in the box.
        let ox = lo.x + 0.5 * ((hi.x - lo.x) - nx as f64 * cell);
        let oy = lo.y + 0.5 * ((hi.y - lo.y) - ny as f64 * cell);
        Grid {
            origin: (ox, oy),
            cell,
            nx,
            ny,
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        (self.nx * self.ny) as usize
    }

    /// Whether there are no cells (never: at least one each way).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell holding `(x, y)`, row-major from the lower left.
    #[inline]
    pub fn cell_of(&self, x: f64, y: f64) -> Option<u32> {
        let i = ((x - self.origin.0) / self.cell).floor();
        let j = ((y - self.origin.1) / self.cell).floor();
        if i < 0.0 || j < 0.0 || i >= self.nx as f64 || j >= self.ny as f64 {
            return None;
        }
        Some(j as u32 * self.nx + i as u32)
    }

    /// Centre of cell `c`.
    pub fn centre(&self, c: u32) -> (f64, f64) {
        let (i, j) = (c % self.nx, c / self.nx);
        (
            self.origin.0 + (i as f64 + 0.5) * self.cell,
            self.origin.1 + (j as f64 + 0.5) * self.cell,
        )
    }
}

/// The paper's counting argument for a square arena of side `side` and sensor range `range`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaperCount {
    /// Squares per side (83 for 5 m).
    pub per_side: u32,
    /// Squares per side not touching a wall (81).
    pub open_per_side: u32,
    /// Fraction of squares in the open zone, `81² / 83²` (95.23%).
    pub open_fraction: f64,
    /// Chance of an open-zone state at one orientation and speed bucket, `81² / (83² · 81)`.
    pub open_state: f64,
    /// Chance of a state beside one wall at one orientation and speed bucket, `81 / (83² · 81)`.
    pub wall_state: f64,
}

impl PaperCount {
    /// `buckets` is the paper's 9 × 9 (orientation × speed).
    pub fn square(side: f64, range: f64, buckets: f64) -> Self {
        let n = (side / range).floor().max(1.0) as u32;
        let open = n.saturating_sub(2);
        let (nf, of) = (n as f64, open as f64);
        PaperCount {
            per_side: n,
            open_per_side: open,
            open_fraction: of * of / (nf * nf),
            open_state: of * of / (nf * nf * buckets),
            wall_state: of / (nf * nf * buckets),
        }
    }
}

/// The wheel speeds the robot's wheels can take, measured (the same for both wheels): what the
/// geometric map may choose for the wheel attributes ([`geometric_map`]).
#[derive(Debug, Clone, PartialEq)]
pub enum WheelReach {
    /// Every speed in `[lo, hi]`: a lagging motor passes through every speed between its
    /// targets (the default first-order lag; docs/REPRODUCTION.md, "motor model").
    Between(f64, f64),
    /// Only these speeds: with the instantaneous motor and no speed noise the measured speed is
    /// a target.
    Only(Vec<f64>),
}

/// The most target speeds [`WheelReach::of`] lists one by one; an action set with more (a tiny
/// δ) is treated as reaching every speed between its extremes.
const MAX_TARGETS: usize = 4096;

impl WheelReach {
    /// The speeds `actions` can make a wheel reach under `motor`: the targets it can set from
    /// the stopped start (Section 4: multiples of δ within `[-limit, limit]`; Section 5: the
    /// forward and turning speeds), clamped to the motor's `max_speed`, and under a lag (or
    /// with speed noise, widened by 3 sd) every speed between them.
    pub fn of(actions: &ActionSet, motor: &goalrl_sim::MotorParams) -> Self {
        let clamp = |v: f64| v.clamp(-motor.max_speed, motor.max_speed);
        let targets: Vec<f64> = match *actions {
            ActionSet::WheelIncrements { delta, limit } => {
                let k = (limit / delta).ceil();
                if !(k.is_finite() && 2.0 * k + 1.0 <= MAX_TARGETS as f64) {
                    vec![clamp(-limit), clamp(limit)]
                } else {
                    let k = k as i64;
                    (-k..=k)
                        .map(|i| clamp((i as f64 * delta).clamp(-limit, limit)))
                        .collect()
                }
            }
            ActionSet::Steering { forward, turn } => [0.0, -turn, turn, forward].map(clamp).to_vec(),
        };
        let lo = targets.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = targets.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let sd = motor.speed_noise_sd;
        match motor.model {
            goalrl_sim::MotorModel::Instantaneous if sd == 0.0 && targets.len() < MAX_TARGETS => {
                let mut t = targets;
                t.sort_by(f64::total_cmp);
                t.dedup();
                WheelReach::Only(t)
            }
            _ => WheelReach::Between(lo - 3.0 * sd, hi + 3.0 * sd),
        }
    }

    /// The values an attribute reading this wheel can take, as the reward reads them: on the
    /// learning state (`binning` given) one value per bin reached, on the state vector the
    /// speeds themselves (for an interval, the one nearest the goal's `g`). `dir`: the attribute
    /// is the wheel's direction (1 = forward, speed ≥ 0).
    #[doc(hidden)] // public for tests/integration/goals_opportunity.rs only, not part of the API
    pub fn values(&self, binning: Option<&Binning>, g: f64, dir: bool) -> Vec<f64> {
        let (lo, hi) = match self {
            WheelReach::Between(lo, hi) => (*lo, *hi),
            WheelReach::Only(v) => (v[0], v[v.len() - 1]),
        };
        if dir {
            return [(lo < 0.0, 0.0), (hi >= 0.0, 1.0)]
                .into_iter()
                .filter_map(|(reached, v)| reached.then_some(v))
                .collect();
        }
        match (self, binning) {
            (WheelReach::Only(v), _) => v.clone(),
            (WheelReach::Between(..), None) => vec![g.clamp(lo, hi)],
            (WheelReach::Between(..), Some(b)) => (b.bin(lo)..=b.bin(hi)).map(|k| b.representative(k)).collect(),
        }
    }
}

/// The geometric opportunity of a state goal: where in the arena the reward's own condition
/// `d(S, G) < ρ` (Equation 4) can hold ([`geometric_map`]), or, for [`pattern_map`], where the
/// goal's sensor pattern can be read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeometricMap {
    /// The grid of the map.
    pub grid: Grid,
    /// Per cell, the cell's opportunity: the share of the sampled poses (3 × 3 positions in the
    /// cell, `headings` orientations over the whole circle at each) that match (see
    /// [`geometric_map`]); 0 where the robot does not fit.
    pub value: Vec<f64>,
    /// Mean of `value` over all cells: the chance that a robot placed uniformly in the arena's
    /// bounding box, at a uniformly random orientation, matches.
    pub coverage: f64,
    /// `coverage` times the chance of one speed bucket, `1 / speed_buckets` (the paper's
    /// convention, Section 4.1); the orientation is in `coverage` already.
    pub state_probability: f64,
    /// The bins of a wheel speed (the paper's 9 speed buckets); 1 in a space without wheel
    /// speeds.
    pub speed_buckets: u32,
    /// Orientations sampled over the whole circle at each position.
    pub headings: u32,
    /// Of those, the orientations at which a match is possible at all (with the sensor reading
    /// nearest the goal): only these are placed.
    pub possible_headings: u32,
}

/// How the robot's observables enter a placement's state vector.
#[derive(Debug, Clone, Copy, PartialEq)]
#[doc(hidden)] // public for tests/integration/goals_opportunity.rs only, not part of the API
pub enum Source {
    /// From the placement: θ or a position.
    Pose(Observable),
    /// Read by the simulator at the placement: an IR or ground sensor.
    Sensor(Observable),
    /// Chosen: the value nearest the goal among those the attribute can take (wheels).
    Chosen,
}

/// Computes the geometric opportunity of `reward`'s goal (a state in `space`) on `sim`'s
/// arena, with `samples` orientations over the whole circle at each of 3 × 3 positions per cell.
///
/// A pose *matches* when the state the robot would have there is within ρ of the goal under
/// the reward's own distance (`Primitive::distance_to`: its distance, its free attributes, on
/// the learning state or the state vector as the experiment says, Equation 4's strict `< ρ`),
/// where the state takes θ and positions from the pose, the sensors from what the simulator
/// reads there, and the wheel attributes from the speeds the wheels can reach (`reach`): the
/// reachable value (bin, on the learning state) nearest the goal, attribute by attribute.
/// Attributes the e-puck does not observe take any of their bins (the goal's value on the state
/// vector). A cell's opportunity is the share of its poses that match: the share of sampled
/// placements at which the robot, with some reachable wheel-speed combination, would be within ρ.
///
/// Why the nearest wheels attribute by attribute: the distance is a monotone function of a sum of
/// one term per attribute (`Distance::eval_with`), so the combination of bins nearest the goal is
/// each attribute's nearest bin, and some combination is within ρ exactly when that one is. The
/// same argument bounds a heading from below before anything is sensed (the sensors at the
/// reading nearest the goal's values, positions at the goal's): orientations that cannot match
/// are never placed, so only the headings that can cost ray casts (`possible_headings`).
pub fn geometric_map(
    sim: &Simulator,
    space: &StateSpace,
    reward: &Primitive,
    reach: &WheelReach,
    samples: u32,
) -> GeometricMap {
    debug_assert_eq!(reward.goal.len(), space.len());
    let goal = &reward.goal;
    let binned = reward.view().on() == RewardOn::LearningState;
    let sources: Vec<Source> = space.attributes.iter().map(source).collect();
    // The state with every chosen attribute at its value nearest the goal, the others at the
    // goal's values for now.
    let mut base = goal.clone();
    for (i, (a, src)) in space.attributes.iter().zip(&sources).enumerate() {
        let options: Vec<f64> = match (src, a.observable()) {
            (Source::Chosen, Some(Observable::WheelSpeed(_))) => {
                reach.values(binned.then_some(&a.binning), goal[i], false)
            }
            (Source::Chosen, Some(Observable::WheelDir(_))) => reach.values(None, goal[i], true),
            (Source::Chosen, _) if binned => (0..a.binning.bins()).map(|k| a.binning.representative(k)).collect(),
            _ => continue,
        };
        base[i] = nearest(reward, &base, i, &options).unwrap_or(f64::NAN);
    }
    // A lower bound for each heading: the sensors at the readable value nearest the goal's.
    let mut best = base.clone();
    for (i, src) in sources.iter().enumerate() {
        if matches!(src, Source::Sensor(_)) {
            best[i] = nearest(reward, &best, i, &[0.0, 1.0]).unwrap_or(f64::NAN);
        }
    }
    let rho = reward.params.rho;
    let theta = sources.iter().position(|s| *s == Source::Pose(Observable::Theta));
    let n = samples.max(1);
    let possible: Vec<bool> = (0..n)
        .map(|k| {
            if let Some(t) = theta {
                best[t] = heading(k, n);
            }
            reward.distance_to(&best) < rho
        })
        .collect();
    let sensing = sources
        .iter()
        .enumerate()
        .any(|(i, s)| matches!(s, Source::Sensor(_)) && reward.active().contains(&i));
    let mut memo = Memo::new(&sources, n);
    let mut s = base;
    let value = sample_poses(sim, n, &possible, sensing, |state, k| {
        memo.get(state, k, || {
            for (i, src) in sources.iter().enumerate() {
                if let Source::Pose(o) | Source::Sensor(o) = src {
                    s[i] = o.read(state);
                }
            }
            reward.distance_to(&s) < rho
        })
    });
    finish(sim, space, value, n, &possible)
}

/// Whether a pose matches, remembered by its heading and its sensors' reading: without
/// position attributes that is all a match depends on (the wheels are fixed), so the distance is
/// computed once per reading and heading seen instead of once per pose (it cost more than the
/// ray casts: 60% of a map's time, measured with perf).
#[doc(hidden)] // public for tests/integration/goals_opportunity.rs only, not part of the API
pub struct Memo {
    /// The sensors read, in attribute order.
    sensors: Vec<Observable>,
    /// Per heading and reading (bit `j`: sensor `j` on): 0 unknown, 1 no match, 2 match; empty
    /// when not remembering (positions in the space, or more than [`Memo::MAX_SENSORS`]).
    pub slots: Vec<u8>,
}

impl Memo {
    /// The most sensors a reading is remembered for (2¹² readings per heading).
    const MAX_SENSORS: usize = 12;

    pub fn new(sources: &[Source], n: u32) -> Self {
        let sensors: Vec<Observable> = sources
            .iter()
            .filter_map(|s| match s {
                Source::Sensor(o) => Some(*o),
                _ => None,
            })
            .collect();
        let positions = sources
            .iter()
            .any(|s| matches!(s, Source::Pose(Observable::Position(_))));
        let remember = !positions && sensors.len() <= Self::MAX_SENSORS;
        let slots = if remember {
            vec![0; (n as usize) << sensors.len()]
        } else {
            vec![]
        };
        Memo { sensors, slots }
    }

    /// Whether the pose `state` at heading `k` matches, `compute`d when not known.
    #[inline]
    fn get(&mut self, state: &goalrl_sim::RobotState, k: u32, compute: impl FnOnce() -> bool) -> bool {
        if self.slots.is_empty() {
            return compute();
        }
        let reading = self
            .sensors
            .iter()
            .enumerate()
            .fold(0usize, |b, (j, o)| b | (((o.read(state) != 0.0) as usize) << j));
        let slot = &mut self.slots[((k as usize) << self.sensors.len()) | reading];
        if *slot == 0 {
            *slot = 1 + compute() as u8;
        }
        *slot == 2
    }
}

/// The older question, for screening goals ([`crate::goals::generate`](mod@crate::goals::generate)): where the goal's
/// sensor pattern (each sensor on when its value is ≥ 0.5) is read exactly, at `samples`
/// orientations over the whole circle; θ, wheels and every other attribute are not asked about.
pub fn pattern_map(sim: &Simulator, space: &StateSpace, goal: &[f64], samples: u32) -> GeometricMap {
    let checks = pattern(space, goal);
    let n = samples.max(1);
    let possible = vec![true; n as usize];
    let value = sample_poses(sim, n, &possible, true, |state, _| reads(&checks, state));
    finish(sim, space, value, n, &possible)
}

/// Whether the goal's sensor pattern is read anywhere: exactly `pattern_map(..).coverage > 0`,
/// but it stops at the first pose that reads it, the poses visited in the map's order (so with
/// noise on, each reads what it reads in the map). Screening asks only this; a readable pattern
/// is usually found in the first cells (a whole map of the 5 m arena places the robot
/// 6,889 × 9 × `samples` times).
pub fn pattern_found(sim: &Simulator, space: &StateSpace, goal: &[f64], samples: u32) -> bool {
    let checks = pattern(space, goal);
    let n = samples.max(1);
    let possible = vec![true; n as usize];
    let mut found = false;
    visit_poses(sim, n, &possible, true, |_, state, _| {
        found = reads(&checks, state);
        if found {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    found
}

/// The sensors a goal's pattern asks about and the reading it wants of each (on when the goal's
/// value is ≥ 0.5).
fn pattern(space: &StateSpace, goal: &[f64]) -> Vec<(Observable, f64)> {
    space
        .attributes
        .iter()
        .zip(goal)
        .filter_map(|(a, &g)| match source(a) {
            Source::Sensor(o) => Some((o, (g >= 0.5) as u8 as f64)),
            _ => None,
        })
        .collect()
}

/// Whether `state`'s sensors read `checks` exactly.
fn reads(checks: &[(Observable, f64)], state: &goalrl_sim::RobotState) -> bool {
    checks.iter().all(|(o, want)| o.read(state) == *want)
}

/// Where attribute `a`'s value comes from in a placement's state.
#[doc(hidden)] // public for tests/integration/goals_opportunity.rs only, not part of the API
pub fn source(a: &Attribute) -> Source {
    match a.observable() {
        Some(o @ (Observable::Theta | Observable::Position(_))) => Source::Pose(o),
        Some(o @ (Observable::Ir(_) | Observable::Ground(_))) => Source::Sensor(o),
        _ => Source::Chosen,
    }
}

/// Of `options` for attribute `i`, the one that puts `s` nearest the reward's goal (the first of
/// equals), the other attributes as in `s`.
fn nearest(reward: &Primitive, s: &[f64], i: usize, options: &[f64]) -> Option<f64> {
    let mut s = s.to_vec();
    let mut best: Option<(f64, f64)> = None;
    for &v in options {
        s[i] = v;
        let d = reward.distance_to(&s);
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, v));
        }
    }
    best.map(|(_, v)| v)
}

/// The `k`-th of `n` orientations spread evenly over `[-π, π)`: `-π + 2π(k + ½)/n`. With
/// `n` a multiple of the bins of a θ over `[-π, π]`, every bin holds `n / bins` of them at the
/// same places in the bin.
fn heading(k: u32, n: u32) -> f64 {
    -std::f64::consts::PI + std::f64::consts::TAU * (k as f64 + 0.5) / n as f64
}

/// Per cell of the arena's grid, the share of its poses (3 × 3 positions, `n` headings) at
/// which `matches(state, k)` holds (`k`: the heading's number), the robot placed (and, with
/// `sensing`, its sensors read) there; the headings with `possible[k]` false count as not
/// matching without being placed.
fn sample_poses(
    sim: &Simulator,
    n: u32,
    possible: &[bool],
    sensing: bool,
    mut matches: impl FnMut(&goalrl_sim::RobotState, u32) -> bool,
) -> Vec<f64> {
    let grid = Grid::of(sim.arena());
    let mut hits = vec![0u32; grid.len()];
    visit_poses(sim, n, possible, sensing, |c, state, k| {
        hits[c as usize] += matches(state, k) as u32;
        ControlFlow::Continue(())
    });
    hits.iter().map(|&h| h as f64 / (n * SUB * SUB) as f64).collect()
}

/// Positions on a `SUB × SUB` lattice inside each cell, `n` orientations at each: a pattern such
/// as "wall on the right only" holds in a band narrower than a cell.
const SUB: u32 = 3;

/// Places the robot at every pose of every cell of the arena's grid in turn (cell by cell; in a
/// cell, the `SUB × SUB` positions where the body fits, at each the headings `k` with
/// `possible[k]`), reads its sensors there when `sensing` (noise drawn from one generator seeded
/// 0, in this order), and calls `visit(cell, state, k)` until it breaks.
///
/// The `n` headings' vectors are computed once ([`Heading::at`], placed with
/// [`goalrl_sim::RobotState::place`]) instead of once per pose: the same readings, bit for bit,
/// without a `sin_cos` per placement (a tenth of a map's time).
fn visit_poses(
    sim: &Simulator,
    n: u32,
    possible: &[bool],
    sensing: bool,
    mut visit: impl FnMut(u32, &goalrl_sim::RobotState, u32) -> ControlFlow<()>,
) {
    let grid = Grid::of(sim.arena());
    let mut state = sim.initial_state();
    let mut rng = crate::rng::rng(0);
    let headings: Vec<(u32, Heading)> = (0..n)
        .filter(|&k| possible[k as usize])
        .map(|k| (k, Heading::at(heading(k, n))))
        .collect();
    for c in 0..grid.len() as u32 {
        let (cx, cy) = grid.centre(c);
        for (i, j) in (0..SUB).flat_map(|i| (0..SUB).map(move |j| (i, j))) {
            let x = cx + grid.cell * ((i as f64 + 0.5) / SUB as f64 - 0.5);
            let y = cy + grid.cell * ((j as f64 + 0.5) / SUB as f64 - 0.5);
            if sim.overlaps(Vec2::new(x, y)) {
                continue;
            }
            for &(k, h) in &headings {
                state.place(x, y, h);
                if sensing {
                    sim.sense(&mut state, &mut rng);
                }
                if visit(c, &state, k).is_break() {
                    return;
                }
            }
        }
    }
}

/// The map of per-cell `value`s, with its coverage and the paper's state probability.
fn finish(sim: &Simulator, space: &StateSpace, value: Vec<f64>, n: u32, possible: &[bool]) -> GeometricMap {
    let speed_buckets = space
        .attributes
        .iter()
        .find(|a| a.is_wheel_speed())
        .map_or(1, |a| a.binning.bins());
    let coverage = value.iter().sum::<f64>() / value.len().max(1) as f64;
    GeometricMap {
        grid: Grid::of(sim.arena()),
        value,
        coverage,
        state_probability: coverage / speed_buckets as f64,
        speed_buckets,
        headings: n,
        possible_headings: possible.iter().filter(|p| **p).count() as u32,
    }
}

// The tests of this module: tests/integration/goals_opportunity.rs.
