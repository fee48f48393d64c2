//! Tests of `goalrl_repro::sweep` (`crates/goalrl-repro/src/sweep/mod.rs`).

use goalrl_repro::experiment::{BudgetOverrides, Experiment, TrialRecord};
use goalrl_repro::sweep::*;

/// Trial 1 of row G2 of point 5 of [`GRID`] (see `seeds_are_pinned`).
const PINNED_SEED: u64 = 0xe31d_6dc8_1554_8103;

const GRID: &str = r#"
id = "sw"
base = "table2-approach"
[set]
trials = 2
steps = 300
only = ["G1", "G2"]
[grid]
learner.alpha = [0.1, 0.5]
seed = [1, 2, 3]
"#;

#[test]
fn a_grid_expands_in_path_order_last_axis_fastest() {
    let s = Sweep::from_toml(GRID, "sw.toml", None).unwrap();
    assert_eq!(s.points.len(), 6);
    assert_eq!(
        s.axes.iter().map(|a| a.field.as_str()).collect::<Vec<_>>(),
        ["learner.alpha", "seed"]
    );
    let d: Vec<String> = s.points.iter().map(Point::describe).collect();
    assert_eq!(d[0], "learner.alpha = 0.1, seed = 1");
    assert_eq!(d[1], "learner.alpha = 0.1, seed = 2");
    assert_eq!(d[3], "learner.alpha = 0.5, seed = 1");
    let e = &s.experiments[4];
    assert_eq!(e.spec.id, "sw-5");
    assert_eq!(
        (e.spec.learner.alpha, e.spec.seed, e.spec.trials, e.spec.steps),
        (0.5, 2, 2, 300)
    );
    assert_eq!(e.rows.len(), 2);
    assert!(e.spec.figures.is_empty(), "no figures by default");
    assert!(e.spec.sensitivity);
}

#[test]
fn seeds_follow_coordinates_not_positions() {
    let s = Sweep::from_toml(GRID, "sw.toml", None).unwrap();
    // The same point in a bigger grid keeps its seeds (and so its trials).
    let bigger = GRID.replace("[0.1, 0.5]", "[0.05, 0.1, 0.5]");
    let b = Sweep::from_toml(&bigger, "sw.toml", None).unwrap();
    let (e, f) = (&s.experiments[0], &b.experiments[3]);
    assert_eq!(s.points[0], b.points[3]);
    assert_ne!(e.spec.id, f.spec.id);
    assert_eq!(
        e.trial_seed(0, goalrl_repro::experiment::TrialId::Chain(1)),
        f.trial_seed(0, goalrl_repro::experiment::TrialId::Chain(1))
    );
    // Different coordinates, different seeds.
    assert_ne!(
        s.experiments[0].trial_seed(0, goalrl_repro::experiment::TrialId::Chain(0)),
        s.experiments[3].trial_seed(0, goalrl_repro::experiment::TrialId::Chain(0))
    );
    // "base": every point shares the base experiment's seeds.
    let common = Sweep::from_toml(&GRID.replace("[set]", "seeds = \"base\"\n[set]"), "sw.toml", None).unwrap();
    let base = Experiment::load("table2-approach").unwrap();
    let t = goalrl_repro::experiment::TrialId::Chain(0);
    assert_eq!(
        common.experiments[0].spec.seeds_from.as_deref(),
        Some("table2-approach")
    );
    assert_eq!(
        common.experiments[0].trial_seed(0, t),
        common.experiments[3].trial_seed(0, t)
    );
    let mut base_seed1 = base.spec.clone();
    base_seed1.seed = 1;
    assert_eq!(
        common.experiments[0].trial_seed(0, t),
        goalrl_repro::validate::compile(base_seed1, "x", None)
            .unwrap()
            .trial_seed(0, t)
    );
}

#[test]
fn with_the_base_seeds_a_point_that_changes_nothing_reproduces_the_base() {
    let text = "id = \"b\"\nbase = \"table2-approach\"\nseeds = \"base\"\n[set]\nonly = [\"G1\", \"G3\"]\n[grid]\nlearner.alpha = [0.1, 0.5]\n";
    let s = Sweep::from_toml(text, "b.toml", None).unwrap();
    let base = Experiment::load("table2-approach").unwrap();
    assert_eq!(base.spec.learner.alpha, 0.1, "the first point is the base's default");
    let budget = BudgetOverrides {
        trials: Some(2),
        steps: Some(700),
        long_steps: Some(700),
    };
    let store = goalrl_repro::runner::NoStore;
    let points = goalrl_repro::runner::run_all(&s.experiments, &budget, &store, |_, _, _| {}).unwrap();
    let base_runs = goalrl_repro::runner::run_all(std::slice::from_ref(&base), &budget, &store, |_, _, _| {}).unwrap();
    for (ri, r) in s.experiments[0].rows.iter().enumerate() {
        let bi = base.row_index(&r.name).unwrap();
        let key = |t: &TrialRecord| (t.metrics, t.end, t.curve.clone(), t.behaviour);
        let same = |a: &[TrialRecord], b: &[TrialRecord]| {
            a.iter().map(key).collect::<Vec<_>>() == b.iter().map(key).collect::<Vec<_>>()
        };
        assert!(same(&points[0][ri].trials, &base_runs[0][bi].trials), "row {}", r.name);
        assert!(
            same(&points[0][ri].baseline, &base_runs[0][bi].baseline),
            "row {}",
            r.name
        );
        // The other point changes alpha only: same baseline, other learner trials.
        assert!(same(&points[1][ri].baseline, &base_runs[0][bi].baseline));
        assert!(!same(&points[1][ri].trials, &base_runs[0][bi].trials));
    }
}

#[test]
fn seeds_are_pinned() {
    // A point's seeds come from the text of its coordinates (`Point::describe`), so that
    // text is part of the results: changing how it is written changes every sweep's trials.
    // These values pin it, as the generator's golden values pin the generator.
    let s = Sweep::from_toml(GRID, "sw.toml", None).unwrap();
    let e = &s.experiments[4];
    assert_eq!(e.spec.seeds_from.as_deref(), Some("sw/learner.alpha = 0.5, seed = 2"));
    let t = goalrl_repro::experiment::TrialId::Chain(1);
    assert_eq!(e.trial_seed(1, t), PINNED_SEED, "{:#x}", e.trial_seed(1, t));
}

#[test]
fn listed_points_combine_with_the_grid() {
    let text = r#"
id = "mix"
[set]
trials = 1
steps = 100
[[point]]
extends = "table1-maintenance"
only = ["G1"]
[[point]]
extends = "table3-avoidance"
only = ["G3"]
[grid]
reward_params.rho = [0.1, 0.2]
"#;
    let s = Sweep::from_toml(text, "mix.toml", None).unwrap();
    assert_eq!(s.points.len(), 4);
    assert_eq!(s.axes.len(), 3, "{:?}", s.axes);
    assert_eq!(
        s.experiments[2].spec.reward,
        Some(goalrl::learn::reward::GoalType::Avoidance)
    );
    assert_eq!(s.experiments[3].spec.reward_params.rho, 0.2);
}

#[test]
fn set_takes_dotted_keys_as_the_grid_does() {
    let text = "id = \"d\"\nbase = \"table2-approach\"\n[set]\n\"learner.alpha\" = 0.3\nlearner.gamma = 0.8\n[grid]\nseed = [1]\n";
    let s = Sweep::from_toml(text, "d.toml", None).unwrap();
    let l = &s.experiments[0].spec.learner;
    assert_eq!((l.alpha, l.gamma), (0.3, 0.8));
}

#[test]
fn the_text_seeds_derive_from_is_our_own() {
    let p = |coords: Vec<(&str, toml::Value)>| Point {
        coords: coords.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
    };
    let t: toml::Table = toml::from_str("e = { kind = \"constant\", value = 1e-5 }").unwrap();
    let point = p(vec![
        ("a", toml::Value::Float(1e-5)),
        ("b", toml::Value::Float(1.0)),
        ("c", toml::Value::String("G\"8\\".into())),
        ("d", toml::Value::Array(vec!["G8".into(), 2.into()])),
        ("e", t["e"].clone()),
    ]);
    assert_eq!(
        point.describe(),
        "a = 1e-5, b = 1.0, c = \"G\\\"8\\\\\", d = [\"G8\", 2], e = { kind = \"constant\", value = 1e-5 }"
    );
}

#[test]
fn extends_can_be_swept() {
    let text = "id = \"ex\"\nseeds = \"base\"\n[set]\ntrials = 1\nsteps = 100\nonly = [\"G1\"]\n[grid]\nextends = [\"table1-maintenance\", \"table3-avoidance\"]\n";
    let s = Sweep::from_toml(text, "ex.toml", None).unwrap();
    let types: Vec<_> = s.experiments.iter().map(|e| e.spec.reward).collect();
    use goalrl::learn::reward::GoalType::*;
    assert_eq!(types, [Some(Maintenance), Some(Avoidance)]);
    // Each point takes its own parent's seeds.
    let from: Vec<_> = s.experiments.iter().map(|e| e.spec.seeds_from.clone()).collect();
    assert_eq!(
        from,
        [Some("table1-maintenance".into()), Some("table3-avoidance".into())]
    );
    assert_eq!(s.points[1].describe(), "extends = \"table3-avoidance\"");
}

fn err(text: &str) -> String {
    Sweep::from_toml(text, "bad.toml", None).unwrap_err().to_string()
}

#[test]
fn bad_sweeps_are_refused_naming_the_field() {
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nlearner.alpah = [0.1]\n");
    assert!(
        e.contains("bad.toml (point 1: learner.alpah = 0.1)") && e.contains("alpah"),
        "{e}"
    );
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nlearner.alpha = 0.1\n");
    assert!(e.contains("field `grid.learner.alpha` is 0.1, not a list"), "{e}");
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nlearner.alpha = []\n");
    assert!(e.contains("has no values"), "{e}");
    let e = err("id = \"s\"\n[grid]\nlearner.alpha = [0.1]\n");
    assert!(
        e.contains("field `base` is missing, and the sweep sets no `extends`"),
        "{e}"
    );
    let e = err("id = \"s\"\n[[point]]\nextends = \"table1-maintenance\"\n[[point]]\nseed = 2\n");
    assert!(
        e.contains("field `base` is missing, and point[1] sets no `extends`"),
        "{e}"
    );
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nid = [\"a\"]\n");
    assert!(e.contains("`grid.id` is set by the sweep"), "{e}");
    let e = err("id = \"a/b\"\nbase = \"table1-maintenance\"\n");
    assert!(e.contains("field `id`"), "{e}");
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nseed = [1, 2]\n[[point]]\nseed = 3\n");
    assert!(e.contains("`grid.seed` is also set by `seed` in point[0]"), "{e}");
    // A field given twice in the grid (a quoted dotted key and a sub-table).
    let e =
        err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\n\"learner.alpha\" = [0.1]\nlearner.alpha = [0.2]\n");
    assert!(e.contains("name the same field"), "{e}");
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\n\"learner.epsilon.value\" = [0.2]\n[grid.learner]\nepsilon = [{ kind = \"constant\", value = 0.1 }]\n");
    assert!(e.contains("name the same field"), "{e}");
    // [set] and a swept field, or a field the sweep overrides.
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[set]\nseed = 9\n[grid]\nseed = [1, 2]\n");
    assert!(e.contains("`grid.seed` is also set by `seed` in [set]"), "{e}");
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[set]\ntitle = \"x\"\n");
    assert!(e.contains("`set.title` is set by the sweep"), "{e}");
    let e = err(
        "id = \"s\"\nbase = \"table1-maintenance\"\n[[set.figure]]\nid = \"t\"\nkind = \"trajectory\"\nrow = \"G1\"\n",
    );
    assert!(
        e.contains("`set.figure` would be dropped") && e.contains("figures = true"),
        "{e}"
    );
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\nbogus = 1\n");
    assert!(e.contains("bogus"), "{e}");
    let big: Vec<String> = (0..400).map(|i| i.to_string()).collect();
    let e = err(&format!(
        "id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nseed = [{0}]\nsteps = [{0}]\n",
        big.join(",")
    ));
    assert!(e.contains("more than 20000 points"), "{e}");
    let e = err("id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nsteps = [100, 0]\n");
    assert!(e.contains("point 2: steps = 0"), "{e}");
}

// A test of its own (8,333 points compiled before the refusal, ~5 s) so that the test
// threads run it beside the others.
#[test]
fn a_sweep_over_the_row_limit_is_refused_at_the_point_that_crosses_it() {
    // 10,000 points of table1's 12 rows: refused as the rows reach 100,000 (point 8,333).
    let big: Vec<String> = (0..10_000).map(|i| i.to_string()).collect();
    let e = err(&format!(
        "id = \"s\"\nbase = \"table1-maintenance\"\n[grid]\nseed = [{}]\n",
        big.join(",")
    ));
    assert!(
        e.contains("more than 100000 rows in all") && e.contains("point 8333"),
        "{e}"
    );
}
