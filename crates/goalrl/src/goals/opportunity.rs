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
//! [`geometric_map`] does the same from the geometry instead of by hand: for every cell of a
//! [`Grid`] it places the simulated robot at 3 × 3 positions in the cell at orientations within the goal's
//! orientation bucket and asks the simulator whether the goal's sensor pattern is what the robot
//! would read. The fraction of matching orientations is the cell's opportunity. Beside it the
//! reproduction draws the *measured* map: where reward was actually received
//! (`goalrl_repro::runner::RowRun::reward_map`).
//!
//! Which vector: the geometric map asks about binary sensors, which read the same on the state
//! vector and on the learning state; its orientation bucket is the learning state's bin of the
//! goal's θ. The measured map counts the steps rewarded in the run, on whichever vector the
//! experiment computes rewards (`RewardParams::on`).

use goalrl_sim::{Simulator, Vec2};
use serde::{Deserialize, Serialize};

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

/// The most cells a grid has along a side. The geometric map places the robot 72 times a cell,
/// so its cost grows with the number of cells: [`CELL`]-sized cells cover arenas up to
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

/// The geometric opportunity of a state goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeometricMap {
    /// The grid of the map.
    pub grid: Grid,
    /// Per cell, the fraction of sampled poses (3 × 3 positions in the cell, orientations in the
    /// goal's orientation bucket) at which
    /// the robot would read the goal's sensor pattern; 0 where the robot does not fit.
    pub value: Vec<f64>,
    /// Mean of `value` over all cells: the chance that a uniformly placed robot, at an
    /// orientation in the goal's bucket, reads the goal's sensors.
    pub coverage: f64,
    /// `coverage` times the chance of the goal's orientation bucket and one speed bucket — the
    /// paper's convention of 9 × 9 buckets (Section 4.1).
    pub state_probability: f64,
}

/// Computes the geometric opportunity of `goal` (a state in `space`) on `sim`'s arena, with
/// `samples` orientations per cell.
pub fn geometric_map(sim: &Simulator, space: &StateSpace, goal: &[f64], samples: u32) -> GeometricMap {
    let grid = Grid::of(sim.arena());
    let obs: Vec<Option<Observable>> = space.attributes.iter().map(Attribute::observable).collect();
    let theta = obs.iter().position(|o| *o == Some(Observable::Theta));
    let (lo, hi, theta_fraction) = match theta.map(|i| &space.attributes[i].binning) {
        Some(Binning::Uniform { min, max, bins }) => {
            let b = space.attributes[theta.unwrap()].binning.bin(goal[theta.unwrap()]);
            let w = (max - min) / *bins as f64;
            (min + b as f64 * w, min + (b + 1) as f64 * w, 1.0 / *bins as f64)
        }
        _ => (-std::f64::consts::PI, std::f64::consts::PI, 1.0),
    };
    let speed_fraction = space
        .attributes
        .iter()
        .zip(&obs)
        .find(|(_, o)| matches!(o, Some(Observable::WheelSpeed(_))))
        .map(|(a, _)| 1.0 / a.binning.bins() as f64)
        .unwrap_or(1.0);
    let checks: Vec<(Observable, f64)> = obs
        .iter()
        .zip(goal)
        .filter_map(|(o, &g)| match o {
            Some(o @ (Observable::Ir(_) | Observable::Ground(_))) => Some((*o, (g >= 0.5) as u8 as f64)),
            _ => None,
        })
        .collect();
    let mut state = sim.initial_state();
    let mut rng = crate::rng::rng(0);
    let n = samples.max(1);
    // Positions on a SUB × SUB lattice inside each cell, `samples` orientations at each: a
    // pattern such as "wall on the right only" holds in a band narrower than a cell.
    const SUB: u32 = 3;
    let value: Vec<f64> = (0..grid.len() as u32)
        .map(|c| {
            let (cx, cy) = grid.centre(c);
            let mut hits = 0u32;
            for (i, j) in (0..SUB).flat_map(|i| (0..SUB).map(move |j| (i, j))) {
                let x = cx + grid.cell * ((i as f64 + 0.5) / SUB as f64 - 0.5);
                let y = cy + grid.cell * ((j as f64 + 0.5) / SUB as f64 - 0.5);
                if sim.overlaps(Vec2::new(x, y)) {
                    continue;
                }
                for k in 0..n {
                    state.x = x;
                    state.y = y;
                    state.theta = lo + (hi - lo) * (k as f64 + 0.5) / n as f64;
                    sim.sense(&mut state, &mut rng);
                    hits += checks.iter().all(|(o, want)| o.read(&state) == *want) as u32;
                }
            }
            hits as f64 / (n * SUB * SUB) as f64
        })
        .collect();
    let coverage = value.iter().sum::<f64>() / value.len().max(1) as f64;
    GeometricMap {
        grid,
        value,
        coverage,
        state_probability: coverage * theta_fraction * speed_fraction,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use goalrl_sim::{Arena, EpuckParams};

    #[test]
    fn big_arenas_get_bigger_cells_not_more_of_them() {
        let g = Grid::of(&Arena::preset("open-5m").unwrap());
        assert_eq!((g.nx, g.ny, g.cell), (83, 83, CELL), "the paper's grid is unchanged");
        // A 50 m arena took 18 s and 0.9 GB for its map with 0.06 m cells (694,000 of them).
        let t = "name = 'big'\n[[rectangle]]\nmin = [0, 0]\nmax = [50, 50]\n[start]\nx = 25\ny = 25\n";
        let a = goalrl_sim::ArenaSpec::from_toml(t, "big.toml")
            .unwrap()
            .compile("big.toml", 0.037)
            .unwrap();
        let g = Grid::of(&a);
        assert!(g.nx <= MAX_CELLS_PER_SIDE && g.ny <= MAX_CELLS_PER_SIDE, "{g:?}");
        assert!(g.cell > CELL && (g.nx as f64 * g.cell - 50.0).abs() < 1.0, "{g:?}");
        let (x, y) = g.centre(g.len() as u32 - 1);
        assert_eq!(g.cell_of(x, y), Some(g.len() as u32 - 1));
    }

    #[test]
    fn the_papers_counting_argument_for_5_m() {
        let p = PaperCount::square(5.0, 0.06, 81.0);
        assert_eq!((p.per_side, p.open_per_side), (83, 81));
        assert!((p.open_fraction - 0.9523).abs() < 1e-4, "{}", p.open_fraction);
        // (81 × 81) / (83 × 83 × 9 × 9) is 1.18%; the paper prints 0.13% (an arithmetic slip).
        assert!((p.open_state * 100.0 - 1.1758).abs() < 1e-3, "{}", p.open_state * 100.0);
        // 81 / (83 × 83 × 9 × 9) is 0.0145%; the paper prints 0.002%.
        assert!(
            (p.wall_state * 100.0 - 0.01452).abs() < 1e-4,
            "{}",
            p.wall_state * 100.0
        );
    }

    #[test]
    fn the_grid_maps_points_to_cells_and_back() {
        let a = Arena::preset("open-5m").unwrap();
        let g = Grid::of(&a);
        assert_eq!((g.nx, g.ny), (83, 83));
        let (lo, _) = a.bounds;
        let (px, py) = (lo.x + 0.1, lo.y + 0.2);
        let c = g.cell_of(px, py).unwrap();
        let (x, y) = g.centre(c);
        assert!((x - px).abs() <= g.cell / 2.0 + 1e-9 && (y - py).abs() <= g.cell / 2.0 + 1e-9);
        assert_eq!(g.cell_of(100.0, 0.0), None);
    }

    #[test]
    fn open_goals_are_likely_and_wall_goals_rare_in_the_big_arena() {
        let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
        let space = StateSpace::section4();
        let g1 = [2.5, 2.5, 1.8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let open = geometric_map(&sim, &space, &g1, 4);
        assert!(open.coverage > 0.9, "{}", open.coverage);
        let g5 = [0.0, 0.0, -2.8, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let wall = geometric_map(&sim, &space, &g5, 4);
        assert!(wall.coverage > 0.0 && wall.coverage < 0.02, "{}", wall.coverage);
        // Only cells next to a wall can show a sensor reading.
        let (lo, hi) = sim.arena().bounds;
        for (c, v) in wall.value.iter().enumerate() {
            if *v > 0.0 {
                let (x, y) = wall.grid.centre(c as u32);
                let d = (x - lo.x).min(hi.x - x).min(y - lo.y).min(hi.y - y);
                assert!(d < 0.037 + 0.06 + 0.06, "cell at ({x}, {y}) is {d} m from the wall");
            }
        }
    }
}
