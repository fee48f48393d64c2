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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_run_elsewhere_come_back_whole_once() {
        let text = "id = \"rb\"\nbase = \"table2-approach\"\n[set]\ntrials = 2\nsteps = 200\nonly = [\"G1\", \"G2\"]\n[grid]\nlearner.alpha = [0.1, 0.5]\n";
        let s = Sweep::from_toml(text, "rb.toml", None).unwrap();
        let budget = BudgetOverrides::default();
        let path = std::env::temp_dir().join(format!("goalrl-remote-{}.jsonl", std::process::id()));
        let _ = std::fs::remove_file(&path);
        let journal = Journal::open(&path).unwrap();
        let todo = pending(&s, &budget, &journal);
        assert_eq!(
            todo.len(),
            5,
            "2 points x 2 rows of learners, and one baseline walk the 4 rows share"
        );
        let parts = batches(&todo, 3);
        assert_eq!(parts.iter().map(Vec::len).collect::<Vec<_>>(), [3, 2]);
        let first = run_batch(&s, &budget, &parts[0]).unwrap();
        // Two learner chains of 2 trials, and the walk's 2 trials scored for 4 rows.
        assert_eq!(accept(&s, &journal, &first).unwrap(), Accepted { new: 12, repeated: 0 });
        // Retried: the same batch again is kept once.
        assert_eq!(accept(&s, &journal, &first).unwrap(), Accepted { new: 0, repeated: 12 });
        assert_eq!(pending(&s, &budget, &journal), todo[3..].to_vec());
        for p in &parts[1..] {
            accept(&s, &journal, &run_batch(&s, &budget, p).unwrap()).unwrap();
        }
        assert!(pending(&s, &budget, &journal).is_empty());
        // The journal holds each trial once, and they are the local run's trials.
        drop(journal);
        let journal = Journal::open(&path).unwrap();
        assert_eq!(journal.len(), 16);
        let text_lines = std::fs::read_to_string(&path).unwrap().lines().count();
        assert_eq!(text_lines, 16, "no duplicate lines");
        let local = crate::runner::run_all(&s.experiments, &budget, &NoStore, |_, _, _| {}).unwrap();
        let resumed = crate::runner::run_all(&s.experiments, &budget, &journal, |_, was, _| assert!(was)).unwrap();
        assert_eq!(local, resumed);
        // A damaged line, or a trial of other settings, is refused.
        let mut bad = first.clone();
        let i = bad.iter().position(|&b| b == b':').unwrap() + 3;
        bad[i] ^= 1;
        assert!(accept(&s, &journal, &bad).unwrap_err().to_string().contains("damaged"));
        let other = Sweep::from_toml(&text.replace("0.5]", "0.6]"), "rb.toml", None).unwrap();
        let foreign = run_batch(&other, &budget, &[4]).unwrap();
        assert!(accept(&s, &journal, &foreign)
            .unwrap_err()
            .to_string()
            .contains("settings this sweep does not have"));
        assert!(run_batch(&s, &budget, &[99])
            .unwrap_err()
            .to_string()
            .contains("job 99 does not exist"));
        let _ = std::fs::remove_file(&path);
    }
}
