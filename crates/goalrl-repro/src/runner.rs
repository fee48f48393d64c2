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
/// long run. The trials of a chain run one after another (each starts where the previous one
/// ended), so a job is what can be spread over threads, processes or machines; its trials are
/// looked up in the store one by one, so a half-finished chain resumes where it stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Job {
    /// Every trial of a row, in order, with `policy` acting.
    Chain {
        /// Index of the experiment in the run.
        exp: usize,
        /// Index of the row in its experiment.
        row: usize,
        /// Who acts.
        policy: Policy,
    },
    /// A trajectory figure's long run of a row.
    Long {
        /// Index of the experiment in the run.
        exp: usize,
        /// Index of the row in its experiment.
        row: usize,
        /// Steps of the run.
        steps: u64,
    },
}

impl Job {
    /// The experiment's index.
    pub fn exp(&self) -> usize {
        match *self {
            Job::Chain { exp, .. } | Job::Long { exp, .. } => exp,
        }
    }

    /// The trials of this job: `(trial, steps, policy)`, in the order they run.
    pub fn trials(&self, exps: &[Experiment], budget: &BudgetOverrides) -> Vec<(TrialId, u64, Policy)> {
        match *self {
            Job::Chain { exp, policy, .. } => {
                let e = &exps[exp];
                (0..e.trials(budget))
                    .map(|n| (TrialId::Chain(n), e.steps(budget), policy))
                    .collect()
            }
            Job::Long { steps, .. } => vec![(TrialId::Long, steps, Policy::Learner)],
        }
    }

    fn row(&self) -> usize {
        match *self {
            Job::Chain { row, .. } | Job::Long { row, .. } => row,
        }
    }
}

/// Every job of a run of `exps`, in a fixed order: per experiment, its long runs, then per row
/// the learner's chain and the baseline's. Job `i` of this list is the same job on every
/// machine, which is what shards and distributed backends split.
pub fn jobs(exps: &[Experiment], budget: &BudgetOverrides) -> Vec<Job> {
    let mut jobs = Vec::new();
    for (ei, e) in exps.iter().enumerate() {
        for (row, steps, _) in e.long_runs(budget) {
            jobs.push(Job::Long { exp: ei, row, steps });
        }
        for row in 0..e.rows.len() {
            jobs.push(Job::Chain {
                exp: ei,
                row,
                policy: Policy::Learner,
            });
            if e.spec.baseline {
                jobs.push(Job::Chain {
                    exp: ei,
                    row,
                    policy: Policy::Random,
                });
            }
        }
    }
    jobs
}

/// Where finished trials are kept and looked up (the journal; in memory for tests).
pub trait TrialStore: Sync {
    /// A finished trial with this fingerprint, if stored.
    fn get(&self, experiment: &str, row: &str, trial: TrialId, policy: Policy, fingerprint: u64)
        -> Option<TrialRecord>;
    /// Stores a finished trial. Called from worker threads.
    fn put(&self, record: &TrialRecord) -> Result<()>;

    /// The stored trial that counts as finished for a run of `steps` steps: this fingerprint and
    /// these steps (a trial of another budget is another trial). Every lookup of the runner
    /// goes through it.
    fn finished(
        &self,
        experiment: &str,
        row: &str,
        trial: TrialId,
        policy: Policy,
        fingerprint: u64,
        steps: u64,
    ) -> Option<TrialRecord> {
        self.get(experiment, row, trial, policy, fingerprint)
            .filter(|t| t.steps == steps)
    }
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

/// A store in memory, filled from finished trials (a merge of shards' journals, or trials
/// gathered from remote workers); what is put later is kept too.
#[derive(Default)]
pub struct MemoryStore(std::sync::Mutex<std::collections::HashMap<(String, String, TrialId, Policy), TrialRecord>>);

impl MemoryStore {
    /// A store holding `records` (a later record of the same trial replaces an earlier one).
    pub fn of(records: impl IntoIterator<Item = TrialRecord>) -> Self {
        let s = MemoryStore::default();
        for r in records {
            s.insert(r);
        }
        s
    }

    fn insert(&self, r: TrialRecord) {
        let key = (r.experiment.clone(), r.row.clone(), r.trial, r.policy);
        self.0.lock().expect("store lock").insert(key, r);
    }

    /// Trials held.
    pub fn len(&self) -> usize {
        self.0.lock().expect("store lock").len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every trial held, in no particular order.
    pub fn records(&self) -> Vec<TrialRecord> {
        self.0.lock().expect("store lock").values().cloned().collect()
    }
}

impl TrialStore for MemoryStore {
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
            .expect("store lock")
            .get(&(experiment.to_string(), row.to_string(), trial, policy))
            .filter(|r| r.fingerprint == fingerprint)
            .cloned()
    }
    fn put(&self, record: &TrialRecord) -> Result<()> {
        self.insert(record.clone());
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
/// time it took, 0 when resumed). Returns, per experiment, per row, the finished trials.
pub fn run_all<F>(
    exps: &[Experiment],
    budget: &BudgetOverrides,
    store: &dyn TrialStore,
    on_trial: F,
) -> Result<Vec<Vec<RowRun>>>
where
    F: Fn(&TrialRecord, bool, f64) + Sync,
{
    let all = jobs(exps, budget);
    let done = run_jobs(exps, budget, store, &all, on_trial)?;
    Ok(gather(exps, &all, done))
}

/// Runs `jobs` (in the current rayon pool, one job per worker at a time), skipping trials the
/// store already has; returns each job's trials, in the order of `jobs`.
pub fn run_jobs<F>(
    exps: &[Experiment],
    budget: &BudgetOverrides,
    store: &dyn TrialStore,
    jobs: &[Job],
    on_trial: F,
) -> Result<Vec<Vec<TrialRecord>>>
where
    F: Fn(&TrialRecord, bool, f64) + Sync,
{
    use rayon::prelude::*;
    jobs.par_iter()
        .map(|job| run_job(exps, budget, store, job, &on_trial))
        .collect()
}

/// Runs one job on the calling thread: each of its trials from the store if it holds it with
/// these settings, else run and stored.
pub fn run_job<F>(
    exps: &[Experiment],
    budget: &BudgetOverrides,
    store: &dyn TrialStore,
    job: &Job,
    on_trial: F,
) -> Result<Vec<TrialRecord>>
where
    F: Fn(&TrialRecord, bool, f64),
{
    let e = &exps[job.exp()];
    let row = job.row();
    let r = &e.rows[row];
    let mut out: Vec<TrialRecord> = Vec::new();
    for (trial, steps, policy) in job.trials(exps, budget) {
        if let Some(t) = store.finished(&e.spec.id, &r.name, trial, policy, r.fingerprint, steps) {
            on_trial(&t, true, 0.0);
            out.push(t);
            continue;
        }
        let start = out.last().map(|t| t.end);
        let rec = match (job, policy) {
            (Job::Long { .. }, _) => Recording {
                trajectory: true,
                rewards: false,
            },
            (Job::Chain { .. }, Policy::Learner) => e.recording(row, trial),
            // The baseline records its curve only (no trajectory, no reward map).
            (Job::Chain { .. }, Policy::Random) => Recording::default(),
        };
        let t0 = std::time::Instant::now();
        let t = e.run_row_trial(row, trial, steps, start.as_ref(), rec, policy)?;
        let secs = t0.elapsed().as_secs_f64();
        store.put(&t)?;
        on_trial(&t, false, secs);
        out.push(t);
    }
    Ok(out)
}

/// The jobs of which the store lacks a trial (with these settings), with their index in
/// [`jobs`]: what a run that must not compute anything (a merge of shards, the end of a
/// distributed run) checks before it assembles results.
pub fn missing(exps: &[Experiment], budget: &BudgetOverrides, store: &dyn TrialStore) -> Vec<(usize, Job)> {
    jobs(exps, budget)
        .into_iter()
        .enumerate()
        .filter(|(_, job)| {
            let e = &exps[job.exp()];
            let r = &e.rows[job.row()];
            job.trials(exps, budget).into_iter().any(|(trial, steps, policy)| {
                store
                    .finished(&e.spec.id, &r.name, trial, policy, r.fingerprint, steps)
                    .is_none()
            })
        })
        .collect()
}

/// Sorts finished jobs (`done[i]` the trials of `jobs[i]`) into rows: per experiment, per row.
pub fn gather(exps: &[Experiment], jobs: &[Job], done: Vec<Vec<TrialRecord>>) -> Vec<Vec<RowRun>> {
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
    for (job, recs) in jobs.iter().zip(done) {
        match *job {
            Job::Chain {
                exp,
                row,
                policy: Policy::Learner,
            } => runs[exp][row].trials = recs,
            Job::Chain {
                exp,
                row,
                policy: Policy::Random,
            } => runs[exp][row].baseline = recs,
            Job::Long { exp, row, .. } => runs[exp][row].long.extend(recs),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
