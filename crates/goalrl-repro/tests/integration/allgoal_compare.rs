//! The all-goal comparison (the paper's Section 6.2): deterministic across threads, and a bad
//! configuration refused before any work.

use goalrl_repro::allgoal::AllGoalConfig;

fn quick_config() -> AllGoalConfig {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../experiments/extensions/all-goal.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut cfg: AllGoalConfig = toml::from_str(&text).unwrap();
    cfg = cfg.quick();
    cfg.steps_per_goal = 500;
    cfg.repeats = 2;
    cfg
}

#[test]
fn the_comparison_is_the_same_whatever_the_thread_count() {
    let run = |threads: usize| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../experiments/extensions/all-goal.toml"
        );
        let p = quick_config()
            .prepare(path, std::path::Path::new(path).parent())
            .unwrap();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let c = pool.install(|| p.run(&|_, _| {})).unwrap();
        serde_json::to_string(&c).unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(3));
    assert!(one.contains("\"opportunity\""));
}

#[test]
fn a_bad_config_is_refused_naming_the_field() {
    let mut cfg = quick_config();
    if let Some(goalrl::learn::allgoal::Strategy::Opportunity { threshold, .. }) = cfg
        .strategy
        .iter_mut()
        .find(|s| matches!(s, goalrl::learn::allgoal::Strategy::Opportunity { .. }))
    {
        *threshold = 2.0;
    }
    let e = cfg.prepare("all-goal.toml", None).err().unwrap().to_string();
    assert!(e.contains("all-goal.toml") && e.contains("threshold"), "{e}");
    let mut cfg = quick_config();
    cfg.competence.metrics.maintenance = "M9".into();
    let e = cfg.prepare("all-goal.toml", None).err().unwrap().to_string();
    assert!(e.contains("competence.metrics.maintenance"), "{e}");
}

#[test]
fn random_runs_and_strategies_are_bounded_at_their_limits() {
    // Issue 24, item 4: `random_runs = 4294967295` was accepted and never finished.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../experiments/extensions/all-goal.toml"
    );
    let base = std::path::Path::new(path).parent();
    let with_runs = |n: u32| {
        let mut cfg = quick_config();
        cfg.competence.random_runs = n;
        cfg.prepare(path, base).map(|_| ()).map_err(|e| e.to_string())
    };
    assert!(with_runs(1000).is_ok());
    assert!(with_runs(1).is_ok(), "one run from each of several poses");
    for n in [0, 1001, u32::MAX] {
        let e = with_runs(n).unwrap_err();
        assert!(
            e.contains("competence.random_runs") && e.contains("between 1 and 1000"),
            "{e}"
        );
    }
    let with_strategies = |n: usize| {
        let mut cfg = quick_config();
        let s = cfg.strategy[0].clone();
        cfg.strategy = (0..n)
            .map(|i| {
                let mut t: toml::Table = toml::Table::try_from(&s).unwrap();
                t.insert("name".into(), format!("s{i}").into());
                t.try_into().unwrap()
            })
            .collect();
        cfg.prepare(path, base).map(|_| ()).map_err(|e| e.to_string())
    };
    assert!(with_strategies(32).is_ok());
    let e = with_strategies(33).unwrap_err();
    assert!(e.contains("33 strategies") && e.contains("at most 32"), "{e}");
}
