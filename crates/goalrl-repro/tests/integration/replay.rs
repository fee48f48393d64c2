//! Tests of `goalrl_repro::replay` (`crates/goalrl-repro/src/replay.rs`).

use goalrl_repro::experiment::{BudgetOverrides, Experiment, Policy, TrialId};
use goalrl_repro::replay::*;

const MINI: &str = "id = \"mini\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\", \"G3\"]\nreward = \"maintenance\"\ntrials = 3\nsteps = 600\n";

fn mini() -> Experiment {
    Experiment::from_toml(MINI, "mini.toml", None).unwrap()
}

#[test]
fn a_recording_is_the_trial_the_runner_runs() {
    let e = mini();
    let b = BudgetOverrides::default();
    // Trial 3 starts where trial 2 ended: the chain, as the runner runs it.
    let mut start = None;
    let mut chain = Vec::new();
    for n in 0..3 {
        let t = e
            .run_row_trial(
                1,
                TrialId::Chain(n),
                600,
                start.as_ref(),
                Default::default(),
                Policy::Learner,
            )
            .unwrap();
        start = Some(t.end);
        chain.push(t);
    }
    for (n, t) in chain.iter().enumerate() {
        let opts = ReplayOptions {
            trial: TrialId::Chain(n as u32),
            ..ReplayOptions::default()
        };
        let r = record(&e, "G3", &b, &opts).unwrap();
        r.agrees_with(t).unwrap();
        assert_eq!(r.frames.len(), 600, "every step of a short trial");
        assert_eq!(r.frames.last().unwrap().step, 600);
        let last = r.frames.last().unwrap();
        assert_eq!((last.x, last.y), (t.end.x as f32, t.end.y as f32));
        let rewarded = r.frames.iter().filter(|f| f.success).count() as f64;
        assert_eq!(rewarded, t.metrics.m2, "M2 counts the steps rewarded σ");
    }
    let other = record(&e, "G3", &b, &ReplayOptions::default()).unwrap();
    assert!(other.agrees_with(&chain[1]).is_err(), "another trial");
}

#[test]
fn the_random_policy_replays_the_baseline_walk() {
    let e = mini();
    let walk = e
        .run_row_trial(0, TrialId::Chain(0), 600, None, Default::default(), Policy::Random)
        .unwrap();
    let opts = ReplayOptions {
        policy: Policy::Random,
        ..ReplayOptions::default()
    };
    let r = record(&e, "G1", &BudgetOverrides::default(), &opts).unwrap();
    r.agrees_with(&walk).unwrap();
    assert!(r.frames.iter().all(|f| (f.action as usize) < r.actions.len()));
}

#[test]
fn frames_are_sampled_and_the_reward_between_them_kept() {
    let e = mini();
    let keep = |last, every, max_frames| ReplayOptions {
        keep: Keep {
            last,
            every,
            max_frames,
        },
        ..ReplayOptions::default()
    };
    let b = BudgetOverrides::default();
    let all = record(&e, "G3", &b, &ReplayOptions::default()).unwrap();
    let some = record(&e, "G3", &b, &keep(None, None, 100)).unwrap();
    assert_eq!((some.every, some.frames.len()), (6, 100));
    assert_eq!(some.metrics, all.metrics, "sampling changes nothing of the trial");
    for (k, f) in some.frames.iter().enumerate() {
        assert_eq!(f.step, 6 * (k as u64 + 1));
        let block = &all.frames[6 * k..6 * (k + 1)];
        let share = block.iter().filter(|f| f.success).count() as f32 / 6.0;
        assert_eq!(f.share, share);
        assert_eq!(
            *f,
            Frame {
                share,
                ..all.frames[6 * k + 5]
            }
        );
    }
    let tail = record(&e, "G3", &b, &keep(Some(50), Some(7), 10)).unwrap();
    let steps: Vec<u64> = tail.frames.iter().map(|f| f.step).collect();
    assert_eq!(steps, [557, 564, 571, 578, 585, 592, 599, 600]);
    assert_eq!(tail.frames[7], all.frames[599]);
    assert!(record(&e, "G3", &b, &keep(Some(0), None, 10)).is_err());
    assert!(record(&e, "G3", &b, &keep(None, Some(0), 10)).is_err());
    assert!(record(&e, "G3", &b, &keep(None, None, 0)).is_err());
}

#[test]
fn a_recording_agrees_with_the_results_of_its_run() {
    let e = mini();
    let params = goalrl_repro::RunParams::default();
    let out = goalrl_repro::run(
        std::slice::from_ref(&e),
        &params,
        &goalrl_repro::runner::NoStore,
        |_, _| {},
    )
    .unwrap();
    let b = BudgetOverrides::default();
    for (policy, n) in [(Policy::Learner, 0), (Policy::Learner, 2), (Policy::Random, 1)] {
        let opts = ReplayOptions {
            trial: TrialId::Chain(n),
            policy,
            ..ReplayOptions::default()
        };
        let r = record(&e, "G3", &b, &opts).unwrap();
        r.agrees_with_results(&out.results).unwrap();
        let run = &out.runs[0][1];
        let t = match policy {
            Policy::Learner => &run.trials[n as usize],
            Policy::Random => &run.baseline[n as usize],
        };
        r.agrees_with(t).unwrap();
    }
    // Another budget is another trial, and the check says so.
    let short = BudgetOverrides { steps: Some(500), ..b };
    let r = record(&e, "G3", &short, &ReplayOptions::default()).unwrap();
    let err = r.agrees_with_results(&out.results).unwrap_err().to_string();
    assert!(err.contains("ran 600 steps a trial, the replay 500"), "{err}");
}

#[test]
fn the_rows_with_figures_are_listed_once_in_figure_order() {
    let e = Experiment::load("table1-maintenance").unwrap();
    let names: Vec<&str> = figure_rows(&e).iter().map(|&r| e.rows[r].name.as_str()).collect();
    assert_eq!(names, ["G1", "G3", "G12", "G5", "G8"]);
    assert!(figure_rows(&mini()).is_empty());
}

#[test]
fn a_bad_row_or_trial_is_refused_with_the_fix() {
    let e = mini();
    let b = BudgetOverrides::default();
    let err = record(&e, "G4", &b, &ReplayOptions::default()).unwrap_err().to_string();
    assert!(
        err.starts_with("row = G4: experiment `mini` has no such row (did you mean `G"),
        "{err}"
    );
    assert!(err.contains("`G1` or `G3`"), "{err}");
    let opts = ReplayOptions {
        trial: TrialId::Chain(3),
        ..ReplayOptions::default()
    };
    let err = record(&e, "G1", &b, &opts).unwrap_err().to_string();
    assert!(err.contains("trial = 4") && err.contains("from 1 to 3"), "{err}");
    let opts = ReplayOptions {
        trial: TrialId::Long,
        ..ReplayOptions::default()
    };
    let err = record(&e, "G1", &b, &opts).unwrap_err().to_string();
    assert!(err.contains("no long run"), "{err}");
}

#[test]
fn the_arena_and_robot_are_copied_as_geometry_and_read_back() {
    let e = Experiment::load("table5-compound").unwrap();
    let b = BudgetOverrides {
        trials: Some(1),
        steps: Some(300),
        long_steps: None,
    };
    let row = e
        .rows
        .iter()
        .find(|r| !r.sim.arena().tracks.is_empty())
        .unwrap()
        .name
        .clone();
    let r = record(&e, &row, &b, &ReplayOptions::default()).unwrap();
    assert!(!r.arena.tracks.is_empty() && r.robot.ground_used, "{}", r.arena.name);
    assert!(r.reward.starts_with("compound:"));
    assert_eq!(r.actions.len(), e.actions.len());
    let json = serde_json::to_string(&r).unwrap();
    let back: Recording = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
    let [x0, y0, x1, y1] = r.arena.bounds;
    assert!(r
        .frames
        .iter()
        .all(|f| (x0..=x1).contains(&(f.x as f64)) && (y0..=y1).contains(&(f.y as f64))));
    assert!(r
        .frames
        .iter()
        .all(|f| f.ir_distance.iter().all(|d| *d <= r.robot.ir_max_range as f32)));
}
