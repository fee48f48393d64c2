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
use goalrl::learn::metrics::Summary;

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

/// A unit of work: a row's chain of learner trials, a random-policy walk shared by rows, or one
/// long run. The trials of a chain (and of a walk) run one after another (each starts where the
/// previous one ended), so a job is what can be spread over threads, processes or machines; its
/// trials are looked up in the store one by one, so a half-finished job resumes where it
/// stopped.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Job {
    /// Every learner trial of a row, in order.
    Chain {
        /// Index of the experiment in the run.
        exp: usize,
        /// Index of the row in its experiment.
        row: usize,
    },
    /// The random baseline: one chain of random-policy walks scored for every member row
    /// (`(experiment, row)` indices, in run order), all with the same walk key
    /// ([`crate::experiment::Row::walk`]) and steps. Each member gets its own records (its
    /// experiment's trial count of them); the walk is run once.
    Walk {
        /// The rows sharing the walk, in run order.
        members: Vec<(usize, usize)>,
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

/// One record a job produces: `(experiment index, row index, trial, steps, policy)`.
pub type Expected = (usize, usize, TrialId, u64, Policy);

impl Job {
    /// Every record this job produces, in the order it returns them ([`run_job`]): a chain's
    /// trials in order; a walk's per member, each member's trials in order; the long run.
    pub fn expected(&self, exps: &[Experiment], budget: &BudgetOverrides) -> Vec<Expected> {
        match self {
            Job::Chain { exp, row } => {
                let e = &exps[*exp];
                (0..e.trials(budget))
                    .map(|n| (*exp, *row, TrialId::Chain(n), e.steps(budget), Policy::Learner))
                    .collect()
            }
            Job::Walk { members } => members
                .iter()
                .flat_map(|&(exp, row)| {
                    let e = &exps[exp];
                    (0..e.trials(budget)).map(move |n| (exp, row, TrialId::Chain(n), e.steps(budget), Policy::Random))
                })
                .collect(),
            Job::Long { exp, row, steps } => vec![(*exp, *row, TrialId::Long, *steps, Policy::Learner)],
        }
    }

    /// An estimate of the job's cost, in simulator steps' worth of work: what shards balance and
    /// what the runner starts first. A learner's step with `n` planning updates costs about
    /// `1 + n / 8` random steps (on Section 4's space with n = 25, ~0.5 µs against ~0.12 µs,
    /// docs/PERFORMANCE.md); scoring a walk for one more row about a tenth of a step.
    pub fn cost(&self, exps: &[Experiment], budget: &BudgetOverrides) -> f64 {
        let learner = |exp: usize| 1.0 + f64::from(exps[exp].spec.learner.planning_steps) / 8.0;
        match self {
            Job::Chain { exp, .. } => {
                let e = &exps[*exp];
                f64::from(e.trials(budget)) * e.steps(budget) as f64 * learner(*exp)
            }
            Job::Walk { members } => {
                let (trials, steps) = members.iter().fold((0u32, 0u64), |(t, s), &(exp, _)| {
                    (t.max(exps[exp].trials(budget)), s.max(exps[exp].steps(budget)))
                });
                f64::from(trials) * steps as f64 * (1.0 + 0.1 * members.len() as f64)
            }
            Job::Long { exp, steps, .. } => *steps as f64 * learner(*exp),
        }
    }
}

/// Every job of a run of `exps`, in a fixed order: per experiment, its long runs, then per row
/// the learner's chain, and the random baseline's walk where the walk's first member row is
/// (rows of any experiment with the same walk key and steps share one walk job). Job `i` of this
/// list is the same job on every machine, which is what shards and distributed backends split.
pub fn jobs(exps: &[Experiment], budget: &BudgetOverrides) -> Vec<Job> {
    let mut jobs = Vec::new();
    // Walk key and steps → index of its job in `jobs`.
    let mut walks: std::collections::HashMap<(u64, u64), usize> = std::collections::HashMap::new();
    for (ei, e) in exps.iter().enumerate() {
        for (row, steps, _) in e.long_runs(budget) {
            jobs.push(Job::Long { exp: ei, row, steps });
        }
        for (row, r) in e.rows.iter().enumerate() {
            jobs.push(Job::Chain { exp: ei, row });
            if e.spec.baseline {
                match walks.entry((r.walk, e.steps(budget))) {
                    std::collections::hash_map::Entry::Occupied(o) => {
                        if let Job::Walk { members } = &mut jobs[*o.get()] {
                            members.push((ei, row));
                        }
                    }
                    std::collections::hash_map::Entry::Vacant(v) => {
                        v.insert(jobs.len());
                        jobs.push(Job::Walk {
                            members: vec![(ei, row)],
                        });
                    }
                }
            }
        }
    }
    jobs
}

/// [`Job::cost`] of each job.
pub fn costs(exps: &[Experiment], budget: &BudgetOverrides, jobs: &[Job]) -> Vec<f64> {
    jobs.iter().map(|j| j.cost(exps, budget)).collect()
}

/// The indices of `costs`, the costliest first (ties in index order): the order in which the
/// runner starts jobs and shards are dealt them (longest processing time first).
pub fn longest_first(costs: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    order
}

/// Which trial: of which experiment and row, which trial of the row, and who acted. A store
/// holds one record per key; the record's fingerprint (of everything the trial depends on) and
/// steps say whether it is the trial a run asks for.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TrialKey {
    /// The experiment's id.
    pub experiment: String,
    /// The row's name.
    pub row: String,
    /// Which trial of the row.
    pub trial: TrialId,
    /// Who acted.
    pub policy: Policy,
}

impl TrialKey {
    /// The key of trial `trial` of row `r` of `e`, run by `policy`.
    pub fn of(e: &Experiment, r: &crate::experiment::Row, trial: TrialId, policy: Policy) -> Self {
        TrialKey {
            experiment: e.spec.id.clone(),
            row: r.name.clone(),
            trial,
            policy,
        }
    }
}

impl TrialRecord {
    /// The record's key.
    pub fn key(&self) -> TrialKey {
        TrialKey {
            experiment: self.experiment.clone(),
            row: self.row.clone(),
            trial: self.trial,
            policy: self.policy,
        }
    }
}

/// Where finished trials are kept and looked up (the journal; in memory for tests).
pub trait TrialStore: Sync {
    /// The stored trial `key` with this fingerprint, if any.
    fn get(&self, key: &TrialKey, fingerprint: u64) -> Option<TrialRecord>;
    /// Stores a finished trial. Called from worker threads.
    fn put(&self, record: &TrialRecord) -> Result<()>;

    /// The stored trial that counts as finished for a run of `steps` steps: this fingerprint and
    /// these steps (a trial of another budget is another trial). Every lookup of the runner
    /// goes through it.
    fn finished(&self, key: &TrialKey, fingerprint: u64, steps: u64) -> Option<TrialRecord> {
        self.get(key, fingerprint).filter(|t| t.steps == steps)
    }
}

/// A store that keeps nothing.
pub struct NoStore;

impl TrialStore for NoStore {
    fn get(&self, _: &TrialKey, _: u64) -> Option<TrialRecord> {
        None
    }
    fn put(&self, _: &TrialRecord) -> Result<()> {
        Ok(())
    }
}

/// A store in memory, filled from finished trials (a merge of shards' journals, or trials
/// gathered from remote workers); what is put later is kept too.
#[derive(Default)]
pub struct MemoryStore(std::sync::Mutex<std::collections::HashMap<TrialKey, TrialRecord>>);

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
        self.0.lock().expect("store lock").insert(r.key(), r);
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
    fn get(&self, key: &TrialKey, fingerprint: u64) -> Option<TrialRecord> {
        self.0
            .lock()
            .expect("store lock")
            .get(key)
            .filter(|r| r.fingerprint == fingerprint)
            .cloned()
    }
    fn put(&self, record: &TrialRecord) -> Result<()> {
        self.insert(record.clone());
        Ok(())
    }
}

/// Number of trial records (baselines and long runs included) a run of these experiments
/// produces: what `on_trial` is called for. (Rows that share a walk share its computation, so
/// the baseline costs less than its count suggests.)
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
/// time it took, 0 when resumed; a walk's time is shared among the records it scored). Returns,
/// per experiment, per row, the finished trials.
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
    Ok(gather(exps, budget, &all, done))
}

/// Runs `jobs` on the current rayon pool's threads, skipping trials the store already has;
/// returns each job's trials, in the order of `jobs`.
///
/// The jobs are taken from one queue, the costliest first ([`Job::cost`]; longest processing
/// time first), so that a long chain does not start last and leave the other threads idle: wall
/// time comes close to CPU time over the threads. Which thread runs a job changes nothing in
/// its trials. After a job fails no new job is started, and the first error is returned.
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
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::Mutex;
    let order = longest_first(&costs(exps, budget, jobs));
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let done: Vec<Mutex<Option<Result<Vec<TrialRecord>>>>> = jobs.iter().map(|_| Mutex::new(None)).collect();
    let workers = rayon::current_num_threads().min(jobs.len()).max(1);
    rayon::scope(|s| {
        for _ in 0..workers {
            s.spawn(|_| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= order.len() || failed.load(Ordering::Relaxed) {
                    break;
                }
                let i = order[k];
                let r = run_job(exps, budget, store, &jobs[i], &on_trial);
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                *done[i].lock().expect("result slot") = Some(r);
            });
        }
    });
    let mut out = Vec::with_capacity(jobs.len());
    let mut first_err = None;
    for slot in done {
        match slot.into_inner().expect("result slot") {
            Some(Ok(t)) => out.push(t),
            Some(Err(e)) => {
                first_err.get_or_insert(e);
            }
            None => {}
        }
    }
    match first_err {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

/// Runs one job on the calling thread: each of its trials from the store if it holds it with
/// these settings, else run and stored. Returns the records in [`Job::expected`]'s order.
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
    if let Job::Walk { members } = job {
        return run_walk_job(exps, budget, store, members, on_trial);
    }
    let mut out: Vec<TrialRecord> = Vec::new();
    for (exp, row, trial, steps, policy) in job.expected(exps, budget) {
        let e = &exps[exp];
        let r = &e.rows[row];
        if let Some(t) = store.finished(&TrialKey::of(e, r, trial, policy), r.fingerprint, steps) {
            on_trial(&t, true, 0.0);
            out.push(t);
            continue;
        }
        let start = out.last().map(|t| t.end);
        let rec = match job {
            Job::Long { .. } => Recording {
                trajectory: true,
                rewards: false,
            },
            _ => e.recording(row, trial),
        };
        let t0 = ThreadClock::start();
        let t = e.run_row_trial(row, trial, steps, start.as_ref(), rec, policy)?;
        let secs = t0.seconds();
        store.put(&t)?;
        on_trial(&t, false, secs);
        out.push(t);
    }
    Ok(out)
}

/// The CPU time of the calling thread, so that a trial's seconds do not grow when other work
/// shares the cores (on a machine at load 7 with 2 cores, wall time per trial came out 1.7× its
/// CPU time). Unix: `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`; elsewhere the wall clock.
struct ThreadClock(f64);

impl ThreadClock {
    fn start() -> Self {
        ThreadClock(Self::now())
    }

    /// Seconds since [`ThreadClock::start`].
    fn seconds(&self) -> f64 {
        Self::now() - self.0
    }

    #[cfg(unix)]
    fn now() -> f64 {
        let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: `ts` is a valid, writable timespec; the call only writes it.
        let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0;
        if ok {
            ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
        } else {
            0.0
        }
    }

    #[cfg(not(unix))]
    fn now() -> f64 {
        use std::sync::OnceLock;
        static T0: OnceLock<std::time::Instant> = OnceLock::new();
        T0.get_or_init(std::time::Instant::now).elapsed().as_secs_f64()
    }
}

/// A walk job: trial by trial, the members that still lack the trial get it from one walk (from
/// where the previous trial's walk ended); a trial every member has is not walked again.
fn run_walk_job<F>(
    exps: &[Experiment],
    budget: &BudgetOverrides,
    store: &dyn TrialStore,
    members: &[(usize, usize)],
    on_trial: F,
) -> Result<Vec<TrialRecord>>
where
    F: Fn(&TrialRecord, bool, f64),
{
    let mut per_member: Vec<Vec<TrialRecord>> = members.iter().map(|_| Vec::new()).collect();
    let trials = members.iter().map(|&(e, _)| exps[e].trials(budget)).max().unwrap_or(0);
    // Where trial n starts: where trial n − 1 ended (the arena's start pose for the first).
    let mut start: Option<goalrl_sim::RobotState> = None;
    for n in 0..trials {
        let trial = TrialId::Chain(n);
        let mut end: Option<goalrl_sim::RobotState> = None;
        let mut lacking: Vec<usize> = Vec::new();
        for (k, &(exp, row)) in members.iter().enumerate() {
            let e = &exps[exp];
            if n >= e.trials(budget) {
                continue;
            }
            let r = &e.rows[row];
            match store.finished(
                &TrialKey::of(e, r, trial, Policy::Random),
                r.fingerprint,
                e.steps(budget),
            ) {
                Some(t) => {
                    on_trial(&t, true, 0.0);
                    end = Some(t.end);
                    per_member[k].push(t);
                }
                None => lacking.push(k),
            }
        }
        if let Some(&first) = lacking.first() {
            let steps = exps[members[first].0].steps(budget);
            let who: Vec<(&Experiment, usize)> = lacking.iter().map(|&k| (&exps[members[k].0], members[k].1)).collect();
            let t0 = ThreadClock::start();
            let recs = crate::experiment::run_walk_trial(&who, trial, steps, start.as_ref())?;
            let secs = t0.seconds() / recs.len().max(1) as f64;
            for (k, t) in lacking.into_iter().zip(recs) {
                store.put(&t)?;
                on_trial(&t, false, secs);
                end = Some(t.end);
                per_member[k].push(t);
            }
        }
        start = end;
    }
    Ok(per_member.into_iter().flatten().collect())
}

/// The jobs of which the store lacks a trial (with these settings), with their index in
/// [`jobs`]: what a run that must not compute anything (a merge of shards, the end of a
/// distributed run) checks before it assembles results.
pub fn missing(exps: &[Experiment], budget: &BudgetOverrides, store: &dyn TrialStore) -> Vec<(usize, Job)> {
    jobs(exps, budget)
        .into_iter()
        .enumerate()
        .filter(|(_, job)| {
            job.expected(exps, budget)
                .into_iter()
                .any(|(exp, row, trial, steps, policy)| {
                    let e = &exps[exp];
                    let r = &e.rows[row];
                    store
                        .finished(&TrialKey::of(e, r, trial, policy), r.fingerprint, steps)
                        .is_none()
                })
        })
        .collect()
}

/// Sorts finished jobs (`done[i]` the trials of `jobs[i]`, in [`Job::expected`]'s order) into
/// rows: per experiment, per row.
pub fn gather(
    exps: &[Experiment],
    budget: &BudgetOverrides,
    jobs: &[Job],
    done: Vec<Vec<TrialRecord>>,
) -> Vec<Vec<RowRun>> {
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
        for ((exp, row, trial, _, policy), rec) in job.expected(exps, budget).into_iter().zip(recs) {
            let run = &mut runs[exp][row];
            match (trial, policy) {
                (TrialId::Long, _) => run.long.push(rec),
                (_, Policy::Learner) => run.trials.push(rec),
                (_, Policy::Random) => run.baseline.push(rec),
            }
        }
    }
    runs
}

// The tests of this module: tests/integration/runner.rs.
