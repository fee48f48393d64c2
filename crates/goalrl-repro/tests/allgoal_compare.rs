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
    if let Some(goalrl::allgoal::Strategy::Opportunity { threshold, .. }) = cfg
        .strategy
        .iter_mut()
        .find(|s| matches!(s, goalrl::allgoal::Strategy::Opportunity { .. }))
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
