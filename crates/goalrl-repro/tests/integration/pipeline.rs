//! Tests of `goalrl_repro::pipeline` (`crates/goalrl-repro/src/pipeline.rs`).

use goalrl_repro::experiment::{BudgetOverrides, Experiment};
use goalrl_repro::pipeline::*;

#[test]
fn a_run_is_the_same_on_one_thread_and_on_two() {
    let exps = vec![Experiment::load("table2-approach").unwrap()];
    let params = |threads| RunParams {
        budget: BudgetOverrides {
            trials: Some(2),
            steps: Some(600),
            long_steps: Some(600),
        },
        quick: false,
        threads: Some(threads),
        figures: true,
    };
    let one = run(&exps, &params(1), &goalrl_repro::runner::NoStore, |_, _| {}).unwrap();
    let two = run(&exps, &params(2), &goalrl_repro::runner::NoStore, |_, _| {}).unwrap();
    let json = |o: &RunOutput| serde_json::to_string(&o.results).unwrap();
    assert_eq!(json(&one), json(&two));
    assert_eq!(one.stats.trials, two.stats.trials);
    assert_eq!(one.figures.len(), two.figures.len());
    assert!(one.stats.trials > 0 && one.stats.resumed == 0);
}
