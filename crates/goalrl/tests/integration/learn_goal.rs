//! Tests of `goalrl::learn::goal` (`crates/goalrl/src/learn/goal.rs`).

use goalrl::learn::goal::*;

#[test]
fn the_paper_catalogs_load() {
    let t1 = Catalog::load("paper-table1").unwrap();
    assert_eq!(t1.goals.len(), 12);
    assert_eq!(t1.kind, GoalKind::State);
    let t4 = Catalog::load("paper-table4").unwrap();
    assert_eq!(t4.goals.len(), 22);
    assert_eq!(t4.kind, GoalKind::Event);
    Catalog::load("section5-goals").unwrap();
}

#[test]
fn a_goal_of_the_wrong_length_is_refused_with_the_fix() {
    let t = "name='x'\nkind='state'\nspace='section4'\n[[goal]]\nid='G1'\nvalues=[1,2,3]\n";
    let e = Catalog::from_toml(t, "mine.toml").unwrap_err().to_string();
    assert!(
        e.contains("mine.toml") && e.contains("goal[0] (G1).values") && e.contains("exactly 9"),
        "{e}"
    );
    let t = "name='x'\nkind='state'\nspace='section4'\n[[goal]]\nid='G1'\nvalues=[nan,0,0,0,0,0,0,0,0]\n";
    let e = Catalog::from_toml(t, "mine.toml").unwrap_err().to_string();
    assert!(e.contains("values[0]") && e.contains("finite"), "{e}");
}

#[test]
fn the_papers_events_turn_as_if_the_wheels_were_left_then_right() {
    // For a differential drive with θ counter-clockwise, Δθ has the sign of
    // Δω_right − Δω_left. Count, over Table 4's events that change both, which reading of the
    // first two attributes that sign supports (docs/REPRODUCTION.md, "Wheel order").
    let t4 = Catalog::load("paper-table4").unwrap();
    let (mut right_left, mut left_right) = (0, 0);
    for g in &t4.goals {
        let (a, b, th) = (g.values[0], g.values[1], g.values[2]);
        if th.abs() < 0.1 || (a - b).abs() < 0.1 {
            continue;
        }
        if (a - b > 0.0) == (th > 0.0) {
            right_left += 1; // [ωR, ωL, …] as printed
        } else {
            left_right += 1; // [ωL, ωR, …] as listed in words
        }
    }
    assert_eq!((right_left, left_right), (4, 12));
}

#[test]
fn free_attributes_are_named_in_the_space() {
    let ok = "name='x'\nkind='state'\nspace='section5'\n[[goal]]\nid='f'\nvalues=[1,1,0,0,0,0,0,0,0,0,0]\nfree=['sL','gC']\n";
    let c = Catalog::from_toml(ok, "mine.toml").unwrap();
    let s = c.state_space();
    let m = c.goals[0].free_mask(&s);
    assert_eq!(m.iter().filter(|&&f| f).count(), 2);
    assert!(m[2] && m[9] && !m[0]);
    assert!(!c.goals[0].constrains(&s, 2) && c.goals[0].constrains(&s, 0));
    let bad = ok.replace("'gC'", "'gX'");
    let e = Catalog::from_toml(&bad, "mine.toml").unwrap_err().to_string();
    assert!(
        e.contains("goal[0] (f).free[1]") && e.contains("gX") && e.contains("wR_dir"),
        "{e}"
    );
    let twice = ok.replace("'gC'", "'sL'");
    let e = Catalog::from_toml(&twice, "mine.toml").unwrap_err().to_string();
    assert!(e.contains("twice"), "{e}");
}

#[test]
fn catalogs_round_trip_through_toml() {
    let t1 = Catalog::load("paper-table1").unwrap();
    let back = Catalog::from_toml(&t1.to_toml(), "rt").unwrap();
    assert_eq!(t1, back);
}
