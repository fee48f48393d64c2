//! Shards: one slice of a sweep's jobs per process (a SLURM array task, or one machine each), and
//! the merge of their journals into the whole sweep's results.
//!
//! Shard `K/N` (1 ≤ K ≤ N) takes the jobs of [`crate::runner::jobs`] that [`Shard::plan`] gives
//! it: balanced by estimated cost ([`Job::cost`]), longest first, so that the shards' CPU times
//! come out alike whatever the mix of learner chains, shared baseline walks and long runs. Job
//! `i` is the same job wherever it runs and its trials' seeds follow from their coordinates, so
//! a shard's trials are the very trials the whole sweep would run.
//!
//! A shard's folder holds its `journal.jsonl` and a [`Manifest`] (`shard.json`): which sweep
//! (its file, and the [`super::Sweep::fingerprint`] of its trials under the budget), which
//! shard, and the budget. [`check_set`] accepts a set of manifests only if they are one sweep's
//! shards `1..N`, each once; the merge then reads every journal into one store, refuses to go on
//! if any job still lacks a trial (naming the shard that should have run it), and assembles the
//! results exactly as an unsharded run does: the same bytes.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use goalrl::error::{Error, Result};

use crate::experiment::BudgetOverrides;
use crate::runner::Job;

/// One slice of a sweep: shard `k` of `n`, 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which shard, `1..=n`.
    pub k: u32,
    /// How many shards.
    pub n: u32,
}

impl Shard {
    /// Parses `K/N` (as `--shard` takes it; SLURM's `$SLURM_ARRAY_TASK_ID` is 1-based with
    /// `--array=1-N`).
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |problem: String| {
            Error::parameter(
                "shard",
                problem,
                "give K/N with 1 <= K <= N, e.g. 2/8 for the second of eight shards",
            )
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad(format!("`{text}` is not K/N")))?;
        let num = |s: &str| {
            s.trim()
                .parse::<u32>()
                .map_err(|_| bad(format!("`{text}`: `{s}` is not a whole number")))
        };
        let (k, n) = (num(k)?, num(n)?);
        if n == 0 || k == 0 || k > n {
            return Err(bad(format!("`{text}` is not a shard of {n}")));
        }
        Ok(Shard { k, n })
    }

    /// The shard (1-based) of every job, given each job's estimated cost ([`Job::cost`]):
    /// longest processing time first — the jobs from the costliest down (ties by index), each to
    /// the shard with the least cost so far (ties to the lowest `k`). A pure function of the
    /// costs, so every process computes the same plan; learner and baseline jobs and long runs
    /// spread over the shards by what they cost, not by where they sit in the list.
    pub fn plan(costs: &[f64], n: u32) -> Vec<u32> {
        let n = n.max(1) as usize;
        let order = crate::runner::longest_first(costs);
        let mut load = vec![0.0f64; n];
        let mut owner = vec![0u32; costs.len()];
        for i in order {
            let k = (0..n)
                .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
                .unwrap_or(0);
            load[k] += costs[i];
            owner[i] = k as u32 + 1;
        }
        owner
    }

    /// The shard of `n` that runs job `index`, given every job's cost ([`Shard::plan`]).
    pub fn of(index: usize, n: u32, costs: &[f64]) -> Shard {
        Shard {
            k: Shard::plan(costs, n).get(index).copied().unwrap_or(1),
            n,
        }
    }

    /// This shard's jobs, with their indices, given every job's cost ([`Shard::plan`]).
    pub fn select(&self, jobs: &[Job], costs: &[f64]) -> Vec<(usize, Job)> {
        let plan = Shard::plan(costs, self.n);
        jobs.iter()
            .cloned()
            .enumerate()
            .filter(|(i, _)| plan.get(*i) == Some(&self.k))
            .collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// `shard.json`: what a shard's folder holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The sweep's id.
    pub sweep: String,
    /// The sweep file, as an absolute path when it was given as a file (for the merge to read
    /// it again; `goalrl sweep merge --spec` gives another).
    pub spec: String,
    /// [`super::Sweep::fingerprint`] of the sweep under the budget, in hex.
    pub fingerprint: String,
    /// Which shard.
    pub shard: Shard,
    /// The budget's overrides (`--trials`, `--steps`, `--quick`).
    pub budget: BudgetOverrides,
    /// Whether `--quick` was given.
    pub quick: bool,
    /// The shard's jobs.
    pub jobs: usize,
    /// Whether every job of the shard finished.
    pub complete: bool,
}

/// The file name of a shard's manifest.
pub const MANIFEST: &str = "shard.json";

impl Manifest {
    /// Reads `dir/shard.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(MANIFEST);
        let fix = "give folders written by shard runs of the sweep (each run with a shard K/N)";
        let text = crate::files::read_bounded(&path, "a shard manifest", crate::files::MAX_MANIFEST_BYTES, fix)
            .map_err(|e| match e {
                Error::Io { file, message } if !message.contains("fix:") => Error::Io {
                    file,
                    message: format!("{message}; fix: {fix}"),
                },
                e => e,
            })?;
        let m: Manifest = serde_json::from_slice(&text).map_err(|e| Error::Parse {
            origin: path.display().to_string(),
            message: format!(
                "{e} (not a shard manifest of this goalrl version?)\nfix: give the folder as its shard run wrote it, \
                 or run that shard again"
            ),
        })?;
        if m.shard.n == 0 || m.shard.k == 0 || m.shard.k > m.shard.n {
            return Err(Error::invalid(
                &path.display().to_string(),
                "shard",
                format!("{} is not a shard of {}", m.shard, m.shard.n),
                "give the folder as its shard run wrote it (the file was edited)",
            ));
        }
        Ok(m)
    }
}

/// Checks that `set` (folder, manifest) is one sweep's shards `1..N`, each once, all finished.
pub fn check_set(set: &[(PathBuf, Manifest)]) -> Result<()> {
    let Some((d0, first)) = set.first() else {
        return Err(Error::parameter(
            "shards",
            "no shard folders given",
            "give the folders of every shard",
        ));
    };
    let n = first.shard.n;
    let mut seen: Vec<Option<&Path>> = vec![None; n as usize];
    for (dir, m) in set {
        let here = || dir.display().to_string();
        if (&m.sweep, &m.fingerprint, m.budget, m.quick)
            != (&first.sweep, &first.fingerprint, first.budget, first.quick)
        {
            return Err(Error::parameter(
                "shards",
                format!(
                    "{} holds sweep `{}` ({} {:?}) but {} holds sweep `{}` ({} {:?})",
                    here(),
                    m.sweep,
                    m.fingerprint,
                    m.budget,
                    d0.display(),
                    first.sweep,
                    first.fingerprint,
                    first.budget
                ),
                "merge the shards of one sweep, run with the same file and budget flags",
            ));
        }
        if m.shard.n != n {
            return Err(Error::parameter(
                "shards",
                format!(
                    "{} is shard {} but {} is shard {}",
                    here(),
                    m.shard,
                    d0.display(),
                    first.shard
                ),
                "merge shards of one split (the same N)",
            ));
        }
        if let Some(other) = seen[(m.shard.k - 1) as usize].replace(dir) {
            return Err(Error::parameter(
                "shards",
                format!("shard {} is given twice: {} and {}", m.shard, other.display(), here()),
                "give each shard's folder once",
            ));
        }
        if !m.complete {
            return Err(Error::parameter(
                "shards",
                format!("shard {} in {} did not finish", m.shard, here()),
                format!(
                    "run shard {} of the sweep again into {} (it resumes), then merge",
                    m.shard,
                    here()
                ),
            ));
        }
    }
    let missing: Vec<String> = seen
        .iter()
        .enumerate()
        .filter(|(_, d)| d.is_none())
        .map(|(k, _)| format!("{}/{n}", k + 1))
        .collect();
    if !missing.is_empty() {
        return Err(Error::parameter(
            "shards",
            format!("shards {} are missing", missing.join(", ")),
            "give the folder of every shard 1..N",
        ));
    }
    Ok(())
}

// The tests of this module: tests/integration/sweep_shard.rs.
