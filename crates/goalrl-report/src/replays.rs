//! The report's replays: for every row a figure of the run draws, trial 1 re-run and recorded
//! ([`goalrl_repro::replay`]) and drawn as a self-contained animation
//! ([`goalrl_draw::replay_html`]: the arena, the robot's pose over time, the sensors lit, each
//! step's reward as colour, play/pause and a time slider), embedded in `report.html`.
//!
//! Design decisions: a trial is a pure function of the configuration and the seed, so the re-run
//! is the run's own trial; each recording is checked against the run's results (metrics and end
//! pose, [`goalrl_repro::replay::Recording::agrees_with_results`]) and a disagreement is an
//! error, not a silently different replay. At most 2,000 frames a replay (about 0.1 MB of HTML
//! for a 25,000-step trial); the recordings run in parallel (20–40 ms each at 25,000 steps).

use std::collections::BTreeMap;

use rayon::prelude::*;

use goalrl::Result;
use goalrl_repro::experiment::{BudgetOverrides, Experiment};
use goalrl_repro::replay::{figure_rows, record_row, ReplayOptions};
use goalrl_repro::results::Results;

/// One replay of a row: its row's name and the HTML fragment.
pub struct Replay {
    /// The row's name (a goal id).
    pub row: String,
    /// What is replayed, for the heading (`trial 1 of 2,000 steps`).
    pub label: String,
    /// The self-contained fragment.
    pub html: String,
}

/// The replays of every figure-bearing row of `exps`, by experiment id, in figure order;
/// `results` are the run's (each recording is checked against them) at the budget `budget`.
pub fn replays(
    exps: &[Experiment],
    results: &Results,
    budget: &BudgetOverrides,
) -> Result<BTreeMap<String, Vec<Replay>>> {
    let jobs: Vec<(usize, usize)> = exps
        .iter()
        .enumerate()
        .flat_map(|(ei, e)| figure_rows(e).into_iter().map(move |ri| (ei, ri)))
        .collect();
    let done: Vec<(usize, Replay)> = jobs
        .par_iter()
        .map(|&(ei, ri)| {
            let (e, row) = (&exps[ei], &exps[ei].rows[ri]);
            let rec = record_row(e, ri, budget, &ReplayOptions::default())?;
            rec.agrees_with_results(results)?;
            let id = format!("replay-{}-{}", e.spec.id, row.name);
            Ok((
                ei,
                Replay {
                    row: row.name.clone(),
                    label: rec.trial_label(),
                    html: goalrl_draw::replay_html(&rec, &id),
                },
            ))
        })
        .collect::<Result<_>>()?;
    let mut by: BTreeMap<String, Vec<Replay>> = BTreeMap::new();
    for (ei, r) in done {
        by.entry(exps[ei].spec.id.clone()).or_default().push(r);
    }
    Ok(by)
}
