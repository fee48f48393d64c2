//! The runner: every row of every experiment on rayon's pool, resuming from a [`TrialStore`].
//!
//! A row's trials form a chain (each starts where the previous one left the robot), so the unit
//! of parallel work is a row, or one long figure run; within a chain, each trial is first looked
//! up in the store (the journal) by experiment, row, trial number and the row's fingerprint,
//! and run only if missing. A trial's result depends only on its seed and its start pose (see
//! [`crate::experiment`]), so the results do not depend on the number of threads, and a
//! resumed run gives the same bytes as an uninterrupted one.

use crate::experiment::{BudgetOverrides, Experiment, Policy, Recording, TrialId, TrialRecord};
use goalrl::error::Result;
use goalrl::metrics::Summary;
use goalrl_sim::RobotState;

/// The finished trials of one row, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct RowRun {
    /// The learner's trials, in order.
    pub trials: Vec<TrialRecord>,
    /// The long figure runs.
    pub long: Vec<TrialRecord>,
    /// The random-policy baseline's trials (same count, steps, reward and arena).
    pub baseline: Vec<TrialRecord>,
}

impl RowRun {
    /// Mean and spread of a metric over the trials.
    pub fn summary(&self, metric: &str) -> Summary {
        summary_of(&self.trials, metric)
    }

    /// Mean and spread of a metric over the baseline's trials.
    pub fn baseline_summary(&self, metric: &str) -> Summary {
        summary_of(&self.baseline, metric)
    }

    /// Mean learning curve over the trials.
    pub fn mean_curve(&self) -> Vec<f64> {
        mean_curve_of(&self.trials)
    }

    /// Mean learning curve of the baseline.
    pub fn baseline_curve(&self) -> Vec<f64> {
        mean_curve_of(&self.baseline)
    }

    /// Reward counts per cell summed over the trials.
    pub fn reward_map(&self, cells: usize) -> Vec<u32> {
        let mut m = vec![0u32; cells];
        for t in &self.trials {
            for [c, n] in t.reward_cells.iter().flatten() {
                if let Some(x) = m.get_mut(*c as usize) {
                    *x = x.saturating_add(*n);
                }
            }
        }
        m
    }
}

fn summary_of(trials: &[TrialRecord], metric: &str) -> Summary {
    let v: Vec<f64> = trials
        .iter()
        .map(|t| t.metrics.get(metric).unwrap_or(f64::NAN))
        .collect();
    Summary::of(&v)
}

fn mean_curve_of(trials: &[TrialRecord]) -> Vec<f64> {
    let n = trials.iter().map(|t| t.curve.len()).max().unwrap_or(0);
    (0..n)
        .map(|i| {
            let v: Vec<f64> = trials.iter().filter_map(|t| t.curve.get(i).copied()).collect();
            v.iter().sum::<f64>() / v.len().max(1) as f64
        })
        .collect()
}

/// A unit of work: a row's chain of trials (of the learner or of the random baseline), or one
/// long run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Task {
    Chain { exp: usize, row: usize, policy: Policy },
    Long { exp: usize, row: usize, steps: u64 },
}

/// Where finished trials are kept and looked up (the journal; in memory for tests).
pub trait TrialStore: Sync {
    /// A finished trial with this fingerprint, if stored.
    fn get(&self, experiment: &str, row: &str, trial: TrialId, policy: Policy, fingerprint: u64)
        -> Option<TrialRecord>;
    /// Stores a finished trial. Called from worker threads.
    fn put(&self, record: &TrialRecord) -> Result<()>;
}

/// A store that keeps nothing.
pub struct NoStore;

impl TrialStore for NoStore {
    fn get(&self, _: &str, _: &str, _: TrialId, _: Policy, _: u64) -> Option<TrialRecord> {
        None
    }
    fn put(&self, _: &TrialRecord) -> Result<()> {
        Ok(())
    }
}

/// Number of trials (baselines and long runs included) a run of these experiments does.
pub fn count_trials(exps: &[Experiment], budget: &BudgetOverrides) -> u64 {
    exps.iter()
        .map(|e| {
            let chains = if e.spec.baseline { 2 } else { 1 };
            chains * e.rows.len() as u64 * e.trials(budget) as u64 + e.long_runs(budget).len() as u64
        })
        .sum()
}

/// Runs every row of every experiment (in the current rayon pool), skipping trials the store
/// already has. `on_trial(record, resumed, seconds)` is called after each trial (`seconds`: the
/// time it took, 0 when resumed). Returns, per
/// experiment, per row, the finished trials.
pub fn run_all<F>(
    exps: &[Experiment],
    budget: &BudgetOverrides,
    store: &dyn TrialStore,
    on_trial: F,
) -> Result<Vec<Vec<RowRun>>>
where
    F: Fn(&TrialRecord, bool, f64) + Sync,
{
    use rayon::prelude::*;
    let mut tasks = Vec::new();
    for (ei, e) in exps.iter().enumerate() {
        for (row, steps, _) in e.long_runs(budget) {
            tasks.push(Task::Long { exp: ei, row, steps });
        }
        for row in 0..e.rows.len() {
            tasks.push(Task::Chain {
                exp: ei,
                row,
                policy: Policy::Learner,
            });
            if e.spec.baseline {
                tasks.push(Task::Chain {
                    exp: ei,
                    row,
                    policy: Policy::Random,
                });
            }
        }
    }
    // One trial: from the store if it holds it with these settings, else run and stored.
    let fetch = |e: &Experiment,
                 row: usize,
                 trial: TrialId,
                 steps: u64,
                 start: Option<&RobotState>,
                 rec: Recording,
                 policy: Policy|
     -> Result<TrialRecord> {
        let r = &e.rows[row];
        if let Some(t) = store
            .get(&e.spec.id, &r.name, trial, policy, r.fingerprint)
            .filter(|t| t.steps == steps)
        {
            on_trial(&t, true, 0.0);
            return Ok(t);
        }
        let t0 = std::time::Instant::now();
        let t = e.run_row_trial(row, trial, steps, start, rec, policy)?;
        let secs = t0.elapsed().as_secs_f64();
        store.put(&t)?;
        on_trial(&t, false, secs);
        Ok(t)
    };
    let done: Vec<(Task, Vec<TrialRecord>)> = tasks
        .par_iter()
        .map(|&task| -> Result<(Task, Vec<TrialRecord>)> {
            let mut out: Vec<TrialRecord> = Vec::new();
            match task {
                Task::Chain { exp, row, policy } => {
                    let e = &exps[exp];
                    let steps = e.steps(budget);
                    for n in 0..e.trials(budget) {
                        let trial = TrialId::Chain(n);
                        let start = out.last().map(|t| t.end);
                        // The baseline records its curve only (no trajectory, no reward map).
                        let rec = match policy {
                            Policy::Learner => e.recording(row, trial),
                            Policy::Random => Recording::default(),
                        };
                        out.push(fetch(e, row, trial, steps, start.as_ref(), rec, policy)?);
                    }
                }
                Task::Long { exp, row, steps } => {
                    let rec = Recording {
                        trajectory: true,
                        rewards: false,
                    };
                    out.push(fetch(
                        &exps[exp],
                        row,
                        TrialId::Long,
                        steps,
                        None,
                        rec,
                        Policy::Learner,
                    )?);
                }
            }
            Ok((task, out))
        })
        .collect::<Result<Vec<_>>>()?;

    let mut runs: Vec<Vec<RowRun>> = exps
        .iter()
        .map(|e| {
            e.rows
                .iter()
                .map(|_| RowRun {
                    trials: vec![],
                    long: vec![],
                    baseline: vec![],
                })
                .collect()
        })
        .collect();
    for (task, recs) in done {
        match task {
            Task::Chain {
                exp,
                row,
                policy: Policy::Learner,
            } => runs[exp][row].trials = recs,
            Task::Chain {
                exp,
                row,
                policy: Policy::Random,
            } => runs[exp][row].baseline = recs,
            Task::Long { exp, row, .. } => runs[exp][row].long.extend(recs),
        }
    }
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// A store in memory.
    #[derive(Default)]
    struct Memory(Mutex<Vec<TrialRecord>>);

    impl TrialStore for Memory {
        fn get(
            &self,
            experiment: &str,
            row: &str,
            trial: TrialId,
            policy: Policy,
            fingerprint: u64,
        ) -> Option<TrialRecord> {
            self.0
                .lock()
                .unwrap()
                .iter()
                .find(|r| {
                    r.experiment == experiment
                        && r.row == row
                        && r.trial == trial
                        && r.policy == policy
                        && r.fingerprint == fingerprint
                })
                .cloned()
        }
        fn put(&self, record: &TrialRecord) -> Result<()> {
            self.0.lock().unwrap().push(record.clone());
            Ok(())
        }
    }

    #[test]
    fn the_pose_carries_over_and_stored_trials_are_not_run_again() {
        let text = "id = \"mini\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\"]\nreward = \"approach\"\ntrials = 3\nsteps = 150\n";
        let exps = vec![Experiment::from_toml(text, "mini.toml", None).unwrap()];
        let store = Memory::default();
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
}
