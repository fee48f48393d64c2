//! A sweep's jobs run in other processes: what a distributed backend (the Python package's Ray
//! backend, `goalrl.sweep(…, backend="ray")`) needs from the library, and nothing of Ray itself.
//!
//! The driver compiles the sweep, opens its journal and asks for the [`pending`] jobs (those with
//! a trial missing from the journal), groups them into batches and sends each batch to a worker
//! with the sweep's text. The worker compiles the same sweep, checks its
//! [`super::Sweep::fingerprint`] against the driver's (so a worker with other files or another
//! goalrl build refuses to run, instead of returning other numbers), runs the batch's jobs one
//! after another on its one thread ([`run_batch`]) and returns the finished trials as journal
//! lines, each with its CRC-32 ([`crate::journal::encode`]). The driver takes them back with
//! [`accept`]: every line's checksum is verified, every trial must belong to the sweep with its
//! row's fingerprint, and a trial the journal already holds is not written again (a retried
//! batch, a chain that had been half journaled and was run again whole), so nothing is lost or
//! duplicated whatever is retried. When nothing is pending the results are assembled from the
//! journal as in a local run, so `results.json` is the same bytes.

use goalrl::error::{Error, Result};

use super::Sweep;
use crate::experiment::BudgetOverrides;
use crate::journal::{decode, encode, Journal, Line};
use crate::runner::{jobs, missing, run_job, NoStore, TrialStore};

/// Indices (into [`crate::runner::jobs`]) of the jobs of which `store` lacks a trial.
pub fn pending(sweep: &Sweep, budget: &BudgetOverrides, store: &dyn TrialStore) -> Vec<usize> {
    missing(&sweep.experiments, budget, store)
        .into_iter()
        .map(|(i, _)| i)
        .collect()
}

/// `pending` split into batches of at most `size` jobs, in order.
pub fn batches(pending: &[usize], size: usize) -> Vec<Vec<usize>> {
    pending.chunks(size.max(1)).map(<[usize]>::to_vec).collect()
}

/// Runs jobs `batch` of the sweep on the calling thread and returns their trials as journal
/// lines (every trial of each job, in order).
pub fn run_batch(sweep: &Sweep, budget: &BudgetOverrides, batch: &[usize]) -> Result<Vec<u8>> {
    let all = jobs(&sweep.experiments, budget);
    let mut out = Vec::new();
    for &i in batch {
        let job = all.get(i).ok_or_else(|| {
            Error::parameter(
                "jobs",
                format!("job {i} does not exist: the sweep has {} jobs", all.len()),
                "send the worker the driver's sweep",
            )
        })?;
        for t in run_job(&sweep.experiments, budget, &NoStore, job, |_, _, _| {})? {
            out.extend_from_slice(&encode(&t));
        }
    }
    Ok(out)
}

/// What [`accept`] did with a batch's trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Accepted {
    /// Trials written to the journal.
    pub new: usize,
    /// Trials the journal already held (identical), not written again.
    pub repeated: usize,
}

/// Takes a batch's journal lines back into `journal` (see the module docs).
pub fn accept(sweep: &Sweep, journal: &Journal, lines: &[u8]) -> Result<Accepted> {
    let mut done = Accepted::default();
    for line in lines.split(|&b| b == b'\n').filter(|l| !l.is_empty()) {
        let record = match decode(line) {
            Line::Record(r) => r,
            Line::Corrupt | Line::Unreadable => {
                return Err(Error::Parse {
                    origin: "a worker's batch".to_string(),
                    message: "a trial came back damaged (its checksum or format does not hold); fix: run the sweep \
                              again: it resumes, and the batch is run again"
                        .to_string(),
                })
            }
        };
        if !sweep.owns(&record) {
            return Err(Error::Parse {
                origin: "a worker's batch".to_string(),
                message: format!(
                    "a worker returned trial {:?} of row {} of {} with settings this sweep does not have; fix: run \
                     every worker with the same goalrl build and the same files as the driver",
                    record.trial, record.row, record.experiment
                ),
            });
        }
        if journal.put_new(&record)? {
            done.new += 1;
        } else {
            done.repeated += 1;
        }
    }
    Ok(done)
}

// The tests of this module: tests/integration/sweep_remote.rs.
