//! Tests of `goalrl_repro::figures` (`crates/goalrl-repro/src/figures.rs`).

use goalrl::goals::opportunity::{GeometricMap, Grid};
use goalrl_repro::figures::*;

#[test]
fn shares_invert_the_reward_sum_and_clamp() {
    // σ = 1, φ = −1: a window of 10 steps with 3 rewarded sums to 3 − 7 = −4.
    let s = shares(&[-4.0, 10.0, -10.0], 10, 30, 1.0, -1.0);
    assert_eq!(s, vec![0.3, 1.0, 0.0]);
    // The last window is shorter: 5 steps, all rewarded.
    let s = shares(&[10.0, 5.0], 10, 15, 1.0, -1.0);
    assert_eq!(s, vec![1.0, 1.0]);
}

/// A 2 × 2 grid's geometric map with the given values (coverage their mean, the state
/// probability a ninth of it).
fn tiny(value: Vec<f64>) -> GeometricMap {
    let coverage = value.iter().sum::<f64>() / value.len() as f64;
    GeometricMap {
        grid: Grid {
            origin: (0.0, 0.0),
            cell: 0.06,
            nx: 2,
            ny: 2,
        },
        value,
        coverage,
        state_probability: coverage / 9.0,
        speed_buckets: 9,
        headings: 72,
        possible_headings: 16,
    }
}

#[test]
fn the_maps_are_compared_cell_by_cell() {
    // Predicted: cells 0, 1, 2; rewarded: cells 1 (3 steps) and 3 (1 step).
    let c = compare_maps(&tiny(vec![0.5, 0.25, 0.125, 0.0]), &[0.0, 3.0, 0.0, 1.0]);
    assert_eq!(
        (c.cells, c.predicted_cells, c.rewarded_cells, c.both_cells),
        (4, 3, 2, 1)
    );
    assert_eq!(c.rewarded_predicted_pct, Some(50.0), "cell 1 of cells 1 and 3");
    assert_eq!(c.predicted_rewarded_pct, Some(100.0 / 3.0), "cell 1 of cells 0, 1, 2");
    assert_eq!(c.rewarded_steps_predicted_pct, Some(75.0), "3 of the 4 steps");
    assert_eq!(c.coverage_pct, 21.875);
    // Nothing rewarded: the shares over rewarded cells are absent, not 0 or 100.
    let none = compare_maps(&tiny(vec![1.0, 0.0, 0.0, 0.0]), &[0.0; 4]);
    assert_eq!(
        (none.rewarded_predicted_pct, none.rewarded_steps_predicted_pct),
        (None, None)
    );
    assert_eq!(none.predicted_rewarded_pct, Some(0.0));
    // Nothing predicted: every rewarded cell is unexplained.
    let blind = compare_maps(&tiny(vec![0.0; 4]), &[0.0, 2.0, 0.0, 0.0]);
    assert_eq!(
        (blind.rewarded_predicted_pct, blind.predicted_rewarded_pct),
        (Some(0.0), None)
    );
    let json = serde_json::to_value(blind).unwrap();
    assert!(json.get("predicted_rewarded_pct").is_none() && json["rewarded_cells"] == 1);
}

#[test]
fn mean_sd_uses_n_minus_one() {
    let (m, sd) = mean_sd(&[vec![0.0, 1.0], vec![1.0, 1.0]]);
    assert_eq!(m, vec![0.5, 1.0]);
    assert!((sd[0] - 0.5f64.sqrt()).abs() < 1e-12 && sd[1] == 0.0);
}
