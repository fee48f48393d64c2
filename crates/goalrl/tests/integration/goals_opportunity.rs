//! Tests of `goalrl::goals::opportunity` (`crates/goalrl/src/goals/opportunity.rs`).

use goalrl::goals::opportunity::*;
use goalrl::learn::env::ActionSet;
use goalrl::learn::reward::{Primitive, RewardOn};
use goalrl::learn::space::{Attribute, Binning, StateSpace};
use goalrl_sim::Simulator;
use goalrl_sim::{Arena, EpuckParams};
use std::f64::consts::PI;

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

/// A 1 m box: 16 × 16 cells, the middle ones beyond the sensors' reach of every wall.
fn box_1m() -> Simulator {
    let t = "name = 'box'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[start]\nx = 0.5\ny = 0.5\n";
    let a = goalrl_sim::ArenaSpec::from_toml(t, "box.toml")
        .unwrap()
        .compile("box.toml", 0.037)
        .unwrap();
    Simulator::new(a, EpuckParams::default()).unwrap()
}

/// A maintenance reward for `goal` on `space`, rewards on `on`, the paper's ρ = 0.9.
fn maintain(goal: &[f64], on: RewardOn, space: &StateSpace) -> Primitive {
    let params = goalrl::learn::reward::RewardParams {
        on,
        ..Default::default()
    };
    Primitive::new(
        goalrl::learn::reward::GoalType::Maintenance,
        goal.to_vec(),
        params,
        space,
    )
    .unwrap()
}

/// The map of `goal` on Section 4's space with Section 4's actions, 72 headings.
fn section4_map(sim: &Simulator, goal: &[f64], on: RewardOn) -> GeometricMap {
    let space = StateSpace::section4();
    let reach = WheelReach::of(&ActionSet::section4(), &sim.params().motor);
    geometric_map(sim, &space, &maintain(goal, on, &space), &reach, 72)
}

/// The opportunity of the cell at the middle of the arena (open space).
fn middle(sim: &Simulator, map: &GeometricMap) -> f64 {
    let (lo, hi) = sim.arena().bounds;
    map.value[map.grid.cell_of((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0).unwrap() as usize]
}

const W: f64 = std::f64::consts::TAU / 9.0;

#[test]
fn a_neighbouring_theta_bin_within_rho_is_counted() {
    // θ just above the lower edge of bin 6 (bins of 2π/9 over [-π, π]): its own centre is
    // 0.30 away, bin 5's centre 0.40 (within ρ = 0.9), bin 7's 1.00 (beyond).
    let sim = box_1m();
    let theta = -PI + 6.0 * W + 0.05;
    let g = [0.0, 0.0, theta, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let map = section4_map(&sim, &g, RewardOn::LearningState);
    assert_eq!(
        (map.headings, map.possible_headings),
        (72, 16),
        "bins 5 and 6, 8 headings each"
    );
    assert_eq!(
        middle(&sim, &map),
        16.0 / 72.0,
        "every pose in open space at those headings"
    );
    // The goal's bin alone, as the map used to count, would be half of it.
    let own = [0.0, 0.0, -PI + 6.5 * W, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(section4_map(&sim, &own, RewardOn::LearningState).possible_headings, 24);
}

#[test]
fn a_theta_bin_beyond_rho_with_the_wheels_is_excluded() {
    // θ 0.1 above bin 4's centre (0): bin 3's centre is 0.80 away, within ρ on θ alone.
    let sim = box_1m();
    let stopped = [0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let map = section4_map(&sim, &stopped, RewardOn::LearningState);
    assert_eq!(map.possible_headings, 24, "bins 3, 4 and 5");
    // Wheels at 0.35 rad/s lie between the bin centres 0 and 0.70: each is 0.35 from the
    // nearest, so the wheels add 2 × 0.35² = 0.24 and bin 3 is √(0.80² + 0.24) = 0.94 away.
    let slow = [0.35, 0.35, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let map = section4_map(&sim, &slow, RewardOn::LearningState);
    assert_eq!(map.possible_headings, 16, "bins 4 and 5 only");
    assert_eq!(middle(&sim, &map), 16.0 / 72.0);
}

#[test]
fn on_the_state_vector_the_heading_itself_is_measured() {
    // θ = 0 and wheels that can stop: the headings within 0.9 rad of 0, 20 of the 72 (they
    // are 2π/72 = 0.087 apart), against three whole bins (24) on the learning state.
    let sim = box_1m();
    let g = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let map = section4_map(&sim, &g, RewardOn::StateVector);
    assert_eq!(map.possible_headings, 20);
    assert_eq!(middle(&sim, &map), 20.0 / 72.0);
    assert_eq!(section4_map(&sim, &g, RewardOn::LearningState).possible_headings, 24);
    // G1's 2.5 rad/s is reached exactly on the state vector, so the headings within 0.9 of
    // 1.8 (0.90 to 2.70) match, 21 of them; on the learning state full speed reads 2.79 and
    // θ bins 1.40 and 2.09 only are within ρ (docs/REPRODUCTION.md, "Distances behind the
    // discussions").
    let g1 = [2.5, 2.5, 1.8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(section4_map(&sim, &g1, RewardOn::LearningState).possible_headings, 16);
    assert_eq!(section4_map(&sim, &g1, RewardOn::StateVector).possible_headings, 21);
}

#[test]
fn a_sensor_off_by_one_is_beyond_rho_so_a_wall_goal_needs_its_wall() {
    // G5 (stopped, θ −2.8, only the right sensor on): with one sensor off the distance is
    // at least 1, beyond ρ, so only cells where the right sensor sees a wall can match.
    let sim = box_1m();
    let g5 = [0.0, 0.0, -2.8, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let map = section4_map(&sim, &g5, RewardOn::LearningState);
    assert_eq!(map.possible_headings, 16, "θ bins −2.79 (0.01) and −2.09 (0.71)");
    assert_eq!(middle(&sim, &map), 0.0);
    assert!(map.coverage > 0.0);
    for (c, v) in map.value.iter().enumerate() {
        let (x, y) = map.grid.centre(c as u32);
        let d = x.min(1.0 - x).min(y).min(1.0 - y);
        assert!(*v == 0.0 || d < 0.037 + 0.06 + 0.06, "cell at ({x}, {y}): {v}");
    }
}

#[test]
fn wheels_take_only_the_speeds_the_actions_reach() {
    let motor = goalrl_sim::MotorParams::default();
    assert_eq!(
        WheelReach::of(&ActionSet::section4(), &motor),
        WheelReach::Between(-PI, PI)
    );
    assert_eq!(
        WheelReach::of(&ActionSet::section5(), &motor),
        WheelReach::Between(-PI / 2.0, PI)
    );
    let instant = goalrl_sim::MotorParams {
        model: goalrl_sim::MotorModel::Instantaneous,
        ..motor
    };
    let only = WheelReach::of(&ActionSet::section4(), &instant);
    assert_eq!(only, WheelReach::Only(vec![-PI, -PI / 2.0, 0.0, PI / 2.0, PI]));
    // Instantaneous wheels read ±π/2 (bin centre ±1.40) or 0, never 0.70: G2's slow
    // 0.4 rad/s is nearest 0, so G2 is 0.57 away on the wheels alone (as with a lag).
    let space = StateSpace::section4();
    let b = space.attributes[0].binning.clone();
    assert_eq!(only.values(Some(&b), 0.4, false).len(), 5);
    let between = WheelReach::Between(-PI, PI).values(Some(&b), 0.4, false);
    assert_eq!(between.len(), 9, "every bin of [-π, π]");
    assert_eq!(
        WheelReach::Between(0.0, PI).values(None, 0.0, true),
        vec![1.0],
        "forward only"
    );
}

#[test]
fn section5s_wheel_directions_and_ground_sensors() {
    // Section 5's binary space: forward (both directions 1) with a wall on the left.
    let sim = box_1m();
    let space = StateSpace::section5();
    let mut g = [0.0; 11];
    g[..3].copy_from_slice(&[1.0, 1.0, 1.0]);
    let p = maintain(&g, RewardOn::LearningState, &space);
    let reach = WheelReach::of(&ActionSet::section5(), &sim.params().motor);
    let map = geometric_map(&sim, &space, &p, &reach, 72);
    assert_eq!(map.possible_headings, 72, "no θ in the space: every heading can match");
    assert!(map.coverage > 0.0 && middle(&sim, &map) == 0.0, "a wall on the left");
    // Both wheels backward cannot be met by wheels that only go forward.
    let mut back = g;
    back[..2].copy_from_slice(&[0.0, 0.0]);
    let p = maintain(&back, RewardOn::LearningState, &space);
    let map = geometric_map(&sim, &space, &p, &WheelReach::Between(0.0, PI), 72);
    assert_eq!((map.possible_headings, map.coverage), (0, 0.0));
}

#[test]
fn a_pattern_is_found_exactly_where_its_map_has_coverage() {
    // Every one of the 64 patterns of Section 4's six sensors in a 1 m box: screening's
    // early stop says "readable" exactly when the whole map covers something. Some patterns
    // (a wall on the left and on the right at once) are readable nowhere in the box.
    let sim = box_1m();
    let space = StateSpace::section4();
    let (mut found, mut missing) = (0, 0);
    for bits in 0..64u32 {
        let mut goal = vec![0.0; space.len()];
        for (j, g) in goal[3..].iter_mut().enumerate() {
            *g = (bits >> j & 1) as f64;
        }
        let map = pattern_map(&sim, &space, &goal, 8);
        let f = pattern_found(&sim, &space, &goal, 8);
        assert_eq!(f, map.coverage > 0.0, "pattern {bits:06b}: coverage {}", map.coverage);
        if f {
            found += 1;
        } else {
            missing += 1;
        }
    }
    assert!(found > 1 && missing > 1, "{found} found, {missing} missing");
}

#[test]
fn goals_without_sensors_or_theta_match_wherever_the_robot_fits() {
    // The wheels alone: every pose where the robot fits matches, as every pose reads the
    // empty sensor pattern.
    let sim = box_1m();
    let mut space = StateSpace::section4();
    space.attributes.truncate(2);
    let p = maintain(&[0.0, 0.0], RewardOn::LearningState, &space);
    let map = geometric_map(&sim, &space, &p, &WheelReach::Between(-PI, PI), 8);
    let fits = pattern_map(&sim, &space, &[0.0, 0.0], 8);
    assert_eq!(map.possible_headings, 8);
    assert!(map.coverage > 0.5 && map.value == fits.value, "{}", map.coverage);
}

#[test]
fn remembering_matches_by_reading_changes_no_value() {
    // A free position attribute turns the memo off (positions vary within a reading); the
    // values must be those of the same goal without it.
    let sim = box_1m();
    let g5 = [0.0, 0.0, -2.8, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let remembered = section4_map(&sim, &g5, RewardOn::LearningState);
    let mut space = StateSpace::section4();
    space.attributes.push(Attribute {
        name: "x".into(),
        binning: Binning::Uniform {
            min: 0.0,
            max: 1.0,
            bins: 4,
        },
        angle: false,
    });
    let mut free = [false; 10];
    free[9] = true;
    let mut g = g5.to_vec();
    g.push(0.5);
    let p = maintain(&g, RewardOn::LearningState, &space).with_free(&free);
    let reach = WheelReach::of(&ActionSet::section4(), &sim.params().motor);
    let computed = geometric_map(&sim, &space, &p, &reach, 72);
    assert!(Memo::new(&space.attributes.iter().map(source).collect::<Vec<_>>(), 72)
        .slots
        .is_empty());
    assert!(remembered.coverage > 0.0 && computed.value == remembered.value);
}

#[test]
fn open_goals_are_likely_and_wall_goals_rare_in_the_big_arena() {
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    // G1 in two θ bins of 9 (1.40 and 2.09), anywhere away from the walls.
    let g1 = [2.5, 2.5, 1.8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let open = section4_map(&sim, &g1, RewardOn::LearningState);
    assert!((open.coverage - 0.95 * 2.0 / 9.0).abs() < 0.01, "{}", open.coverage);
    let g5 = [0.0, 0.0, -2.8, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let wall = section4_map(&sim, &g5, RewardOn::LearningState);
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
