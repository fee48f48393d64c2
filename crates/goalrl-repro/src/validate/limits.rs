//! Budgets and numbers the program can hold: refused at validation, with the limit and why,
//! instead of an allocation failure, an overflow or a run that cannot finish.
//!
//! The limits are far above the paper's budgets (10 trials × 25,000 steps, n = 25: Section 4)
//! and are documented in `docs/LIMITS.md`:
//!
//! - a trial has at most [`MAX_STEPS`] steps (about a minute at the measured 2 M steps/s, see
//!   `docs/PERFORMANCE.md`), a row at most [`MAX_TRIALS`] trials, and an experiment at most
//!   [`MAX_EXPERIMENT_STEPS`] steps in all (rows × trials × steps, plus its long runs);
//! - a learning curve has at most [`MAX_CURVE_POINTS`] points a trial and an experiment at most
//!   [`MAX_EXPERIMENT_CURVE_POINTS`] in all: every trial's curve is kept in memory and in the
//!   journal;
//! - Dyna-Q plans at most [`MAX_PLANNING_STEPS`] updates a step, and an experiment has at most
//!   [`MAX_ROWS`] rows;
//! - σ, φ and the initial Q-value lie within ±[`MAX_REWARD`]: the Q-table holds `f32`
//!   (±3.4·10³⁸), and one Q-learning update moves a value by at most the largest reward plus the
//!   largest value, so a trial of [`MAX_STEPS`] × ([`MAX_PLANNING_STEPS`] + 1) ≈ 10¹¹ updates
//!   stays below 10¹¹ × 10²⁴ = 10³⁵ whatever γ;
//! - goal generation holds its experience in memory (16 bytes per attribute and step) and
//!   gathers at most [`MAX_GENERATE_STEPS`] steps; `goalrl sim` writes about 100 bytes a step
//!   and runs at most [`MAX_SIM_STEPS`].

use crate::experiment::{BudgetOverrides, Experiment};
use goalrl::error::{Error, Result};
pub use goalrl::input::{reward_number, MAX_GENERATE_STEPS, MAX_REWARD, MAX_SIM_STEPS};

/// Steps of one trial (or one long figure run).
pub const MAX_STEPS: u64 = 100_000_000;
/// Trials of one row.
pub const MAX_TRIALS: u32 = 10_000;
/// Steps of one experiment: rows × trials × steps plus the long runs. At about 1.5 M learner
/// steps a second a core (docs/PERFORMANCE.md), with the random baselines beside them, about ten
/// minutes on 2 cores: 200 times the paper's largest table. (It was 10¹⁰, hours.)
pub const MAX_EXPERIMENT_STEPS: u64 = 1_000_000_000;
/// Points of one trial's learning curve (`steps / curve_window`).
pub const MAX_CURVE_POINTS: u64 = 100_000;
/// Curve points of all the trials of one experiment (kept in memory: 8 bytes each).
pub const MAX_EXPERIMENT_CURVE_POINTS: u64 = 20_000_000;
/// Dyna-Q's planning updates per real step.
pub const MAX_PLANNING_STEPS: u32 = 1_000;
/// Rows of one experiment: as many as a catalog may hold goals ([`goalrl::learn::goal::MAX_GOALS`]),
/// so that an experiment can learn every goal of any catalog.
pub const MAX_ROWS: usize = goalrl::learn::goal::MAX_GOALS;

/// Where a budget number came from: the experiment file's field, or an override (a parameter of
/// the run: the command line's `--steps`, Python's `steps=`).
fn source(e: &Experiment, param: Option<&str>, field: &str, problem: String, fix: &str) -> Error {
    match param {
        Some(p) => Error::parameter(p, problem, fix),
        None => Error::invalid(&e.origin, field, problem, fix),
    }
}

/// Checks `e`'s budget after the overrides of `b` (the file's own when `b` is the default).
/// Errors name the parameter when the number came from an override (`trials`, `steps`).
pub fn budget(e: &Experiment, b: &BudgetOverrides) -> Result<()> {
    let points = trial_budget(e, b)?;
    if e.rows.len() > MAX_ROWS {
        return Err(Error::invalid(
            &e.origin,
            "row",
            format!(
                "makes {} rows, more than the {MAX_ROWS} an experiment may have",
                e.rows.len()
            ),
            "split the experiment, or pick the rows to run with `only = [...]`",
        ));
    }
    let long = e.long_runs(b);
    for (_, s, id) in &long {
        if *s > MAX_STEPS {
            return Err(Error::invalid(
                &e.origin,
                format!("figure `{id}`.steps"),
                format!("is {s}, more than the {MAX_STEPS} steps a run may have"),
                "give the long run fewer steps",
            ));
        }
    }
    let long_steps: u64 = long.iter().map(|(_, s, _)| *s).sum();
    experiment_budget(e, b, points, long_steps)
}

/// One trial's budget: its trials, its steps and its learning-curve points within the limits.
/// Returns the curve points of a trial.
fn trial_budget(e: &Experiment, b: &BudgetOverrides) -> Result<u64> {
    let trials = e.trials(b);
    let steps = e.steps(b);
    let tparam = b.trials.map(|_| "trials");
    let sparam = b.steps.map(|_| "steps");
    if trials > MAX_TRIALS {
        return Err(source(
            e,
            tparam,
            "trials",
            format!("is {trials}, more than the {MAX_TRIALS} trials a row may have"),
            "run fewer trials (the paper runs 10)",
        ));
    }
    if steps > MAX_STEPS {
        return Err(source(
            e,
            sparam,
            "steps",
            format!(
                "is {steps}, more than the {MAX_STEPS} steps a trial may have (about a minute of \
                 computing; the paper's trials have 25,000)"
            ),
            "give fewer steps",
        ));
    }
    let window = e.spec.curve_window.max(1);
    let points = steps.div_ceil(window);
    if points > MAX_CURVE_POINTS {
        return Err(source(
            e,
            sparam,
            "curve_window",
            format!(
                "gives {points} learning-curve points a trial ({steps} steps / {window}), more than \
                 the {MAX_CURVE_POINTS} kept in memory and in the journal"
            ),
            &format!("use a curve_window of at least {}", steps.div_ceil(MAX_CURVE_POINTS)),
        ));
    }
    Ok(points)
}

/// The whole experiment's budget: its steps (rows × trials × steps, plus `long_steps` of long
/// runs) and its learning-curve points (`points` a trial) within the limits.
fn experiment_budget(e: &Experiment, b: &BudgetOverrides, points: u64, long_steps: u64) -> Result<()> {
    let trials = e.trials(b);
    let steps = e.steps(b);
    let param = b.steps.map(|_| "steps").or(b.trials.map(|_| "trials"));
    let rows = e.rows.len() as u64;
    let total = rows
        .saturating_mul(trials as u64)
        .saturating_mul(steps)
        .saturating_add(long_steps);
    if total > MAX_EXPERIMENT_STEPS {
        return Err(source(
            e,
            param,
            "steps",
            format!(
                "makes {total} steps in all ({rows} rows × {trials} trials × {steps} steps, plus long runs), \
                 more than the {MAX_EXPERIMENT_STEPS} an experiment may run (about ten minutes on 2 cores)"
            ),
            "run fewer trials or steps, or split the experiment",
        ));
    }
    let curve_total = rows.saturating_mul(trials as u64).saturating_mul(points);
    if curve_total > MAX_EXPERIMENT_CURVE_POINTS {
        return Err(source(
            e,
            param,
            "curve_window",
            format!(
                "gives {curve_total} learning-curve points in all ({rows} rows × {trials} trials × {points}), \
                 more than the {MAX_EXPERIMENT_CURVE_POINTS} kept in memory"
            ),
            "use a larger curve_window, or fewer trials or steps",
        ));
    }
    Ok(())
}
