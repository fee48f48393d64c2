//! Tests of `goalrl_repro::runner` (`crates/goalrl-repro/src/runner.rs`).

use goalrl_repro::experiment::{BudgetOverrides, Experiment, Policy, Recording, TrialId};
use goalrl_repro::runner::*;

#[test]
fn the_pose_carries_over_and_stored_trials_are_not_run_again() {
    let text = "id = \"mini\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\"]\nreward = \"approach\"\ntrials = 3\nsteps = 150\n";
    let exps = vec![Experiment::from_toml(text, "mini.toml", None).unwrap()];
    let store = MemoryStore::default();
    let ran = std::sync::atomic::AtomicU32::new(0);
    let runs = run_all(&exps, &BudgetOverrides::default(), &store, |_, resumed, _| {
        if !resumed {
            ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    })
    .unwrap();
    let t = &runs[0][0].trials;
    assert_eq!(t.len(), 3);
    // Trial k + 1 is trial k's continuation: rerunning it from trial k's end reproduces it.
    let again = exps[0]
        .run_row_trial(
            0,
            TrialId::Chain(1),
            150,
            Some(&t[0].end),
            Recording::default(),
            Policy::Learner,
        )
        .unwrap();
    assert_eq!(again, t[1]);
    assert_eq!(
        ran.load(std::sync::atomic::Ordering::Relaxed),
        6,
        "3 trials and 3 baseline trials"
    );
    let b = &runs[0][0].baseline;
    assert_eq!(b.len(), 3);
    assert!(b.iter().all(|t| t.policy == Policy::Random));
    assert_ne!(b[0].metrics, t[0].metrics, "the baseline is another trial");
    // A second run finds all three in the store.
    ran.store(0, std::sync::atomic::Ordering::Relaxed);
    let again = run_all(&exps, &BudgetOverrides::default(), &store, |_, resumed, _| {
        if !resumed {
            ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    })
    .unwrap();
    assert_eq!(ran.load(std::sync::atomic::Ordering::Relaxed), 0);
    assert_eq!(again, runs);
    assert_eq!(count_trials(&exps, &BudgetOverrides::default()), 6);
}

#[test]
fn rows_of_one_environment_share_one_walk_scored_as_their_own() {
    // Two experiments in one arena with one seed (maintenance and approach of two goals):
    // one walk job for all four rows; each row's baseline is what its own walk gives.
    let mk = |id: &str, reward: &str| {
        let text = format!(
            "id = \"{id}\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\", \"G5\"]\nreward = \"{reward}\"\ntrials = 2\nsteps = 300\n"
        );
        Experiment::from_toml(&text, "mini.toml", None).unwrap()
    };
    let mut other_seed = mk("c", "maintenance");
    other_seed.rows.iter_mut().for_each(|r| r.walk ^= 1);
    let exps = vec![mk("a", "maintenance"), mk("b", "approach"), other_seed];
    let budget = BudgetOverrides::default();
    let all = jobs(&exps, &budget);
    let walks: Vec<&Vec<(usize, usize)>> = all
        .iter()
        .filter_map(|j| match j {
            Job::Walk { members } => Some(members),
            _ => None,
        })
        .collect();
    assert_eq!(walks.len(), 2, "{all:?}");
    assert_eq!(walks[0], &vec![(0, 0), (0, 1), (1, 0), (1, 1)]);
    let runs = run_all(&exps, &budget, &NoStore, |_, _, _| {}).unwrap();
    for (e, row) in [(0, 1), (1, 0)] {
        let mut start = None;
        for n in 0..2 {
            let own = exps[e]
                .run_row_trial(
                    row,
                    TrialId::Chain(n),
                    300,
                    start.as_ref(),
                    Recording::default(),
                    Policy::Random,
                )
                .unwrap();
            assert_eq!(
                runs[e][row].baseline[n as usize], own,
                "experiment {e}, row {row}, trial {n}"
            );
            start = Some(own.end);
        }
    }
    let (a, b) = (&runs[0][0].baseline[1], &runs[1][1].baseline[1]);
    assert_eq!(a.end, b.end, "one walk");
    assert_ne!(a.metrics, b.metrics, "scored for each row's own reward");
    // A half-journaled walk resumes: only the lacking records are walked again.
    let store = MemoryStore::default();
    run_all(&exps[..1], &budget, &store, |_, _, _| {}).unwrap();
    let walked = std::sync::atomic::AtomicU32::new(0);
    let again = run_all(&exps, &budget, &store, |t, resumed, _| {
        if !resumed && t.policy == Policy::Random {
            walked.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    })
    .unwrap();
    assert!(again == runs, "the resumed run differs");
    assert_eq!(
        walked.load(std::sync::atomic::Ordering::Relaxed),
        2 * 2 + 2 * 2,
        "b's rows and c's"
    );
}

#[test]
fn the_costliest_jobs_start_first() {
    assert_eq!(longest_first(&[1.0, 5.0, 3.0, 5.0, 0.0]), [1, 3, 2, 0, 4]);
    // A learner's chain (Dyna-Q, n = 25) costs more than the walk of its row, and a long
    // run's cost follows its steps.
    let text = "id = \"mini\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\"]\nreward = \"approach\"\ntrials = 3\nsteps = 150\n";
    let exps = vec![Experiment::from_toml(text, "mini.toml", None).unwrap()];
    let b = BudgetOverrides::default();
    let all = jobs(&exps, &b);
    let c = costs(&exps, &b, &all);
    assert!(matches!(all[longest_first(&c)[0]], Job::Chain { .. }), "{all:?} {c:?}");
    assert_eq!(c[0], 3.0 * 150.0 * (1.0 + 25.0 / 8.0));
}
