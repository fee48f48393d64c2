//! Tests of `goalrl_sim::broad` (`crates/goalrl-sim/src/broad.rs`).

use goalrl_sim::arena::Arena;
use goalrl_sim::broad::*;
use goalrl_sim::geometry::Vec2;
use rand::{RngExt, SeedableRng};
use std::sync::Arc;

#[test]
fn a_free_cell_is_free_everywhere_in_it() {
    // Random points: wherever the grid claims freedom, the exact clearance agrees.
    for (name, _) in goalrl_sim::arena::PRESETS {
        let arena = Arena::preset(name).unwrap();
        let (body, reach) = (0.037, 0.107);
        let g = FreeGrid::new(&arena, body, reach);
        let (lo, hi) = arena.bounds;
        let mut rng = goalrl_sim::SimRng::seed_from_u64(5);
        let mut claimed = 0;
        for _ in 0..200_000 {
            let p = Vec2::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            let d = arena.clearance(p).unwrap_or(f64::INFINITY);
            if g.body_free(p) {
                assert!(d >= body, "{name}: {p:?} claimed body-free at clearance {d}");
                claimed += 1;
            }
            if g.sense_free(p) {
                assert!(d >= reach, "{name}: {p:?} claimed sense-free at clearance {d}");
            }
        }
        assert!(claimed > 0, "{name}: the grid proves nothing");
    }
}

#[test]
fn a_cached_grid_is_the_grid_of_its_own_geometry() {
    let same = |a: &FreeGrid, b: &FreeGrid| {
        (a.origin, a.inv_cell.to_bits(), a.nx, a.ny, &a.cells[..])
            == (b.origin, b.inv_cell.to_bits(), b.nx, b.ny, &b.cells[..])
    };
    let arena = Arena::preset("obstacles").unwrap();
    let first = FreeGrid::new(&arena, 0.037, 0.107);
    let again = FreeGrid::new(&arena, 0.037, 0.107);
    assert!(
        Arc::ptr_eq(&first.cells, &again.cells),
        "the second grid was built again"
    );
    assert!(same(&again, &FreeGrid::build(&arena, 0.037, 0.107)));
    // A cylinder moved by a micrometre, another reach, another body: other keys, their own
    // grids.
    let mut moved = arena.clone();
    moved.cylinders[0].c.x += 1e-6;
    assert_ne!(key(&moved, 0.037, 0.107), key(&arena, 0.037, 0.107));
    assert!(same(
        &FreeGrid::new(&moved, 0.037, 0.107),
        &FreeGrid::build(&moved, 0.037, 0.107)
    ));
    for (body, reach) in [(0.037, 0.2), (0.05, 0.107)] {
        let g = FreeGrid::new(&arena, body, reach);
        assert!(!Arc::ptr_eq(&g.cells, &first.cells));
        assert!(same(&g, &FreeGrid::build(&arena, body, reach)));
    }
}

#[test]
fn most_of_the_open_arena_is_free_and_outside_is_not() {
    let arena = Arena::preset("open-5m").unwrap();
    let g = FreeGrid::new(&arena, 0.037, 0.107);
    let (body, sense) = g.shares();
    assert!(body > 0.9 && sense > 0.85, "{body} {sense}");
    for p in [Vec2::new(-1.0, 2.0), Vec2::new(2.0, 7.0), Vec2::new(f64::NAN, 1.0)] {
        assert!(!g.body_free(p) && !g.sense_free(p), "{p:?}");
    }
}

#[test]
fn a_huge_arena_gets_larger_cells_not_more() {
    let spec = "name = \"big\"\n[[rectangle]]\nmin = [0.0, 0.0]\nmax = [900.0, 900.0]\n[start]\nx = 1.0\ny = 1.0\n";
    let arena = goalrl_sim::ArenaSpec::from_toml(spec, "big")
        .unwrap()
        .compile("big", 0.037)
        .unwrap();
    let g = FreeGrid::new(&arena, 0.037, 0.107);
    assert!(g.cells.len() <= MAX_CELLS, "{}", g.cells.len());
    assert!(g.body_free(Vec2::new(450.0, 450.0)));
}
