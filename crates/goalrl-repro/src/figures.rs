//! Figure data: what each figure of a run draws, computed from the trials, so that any renderer
//! (the CLI's SVG and PNG, a notebook's plotting library) draws the same numbers.
//!
//! The files are [`crate::outputs::figures`]'s: every `[[figure]]` of an experiment, then one
//! learning-curve chart over all its rows. This module computes, per figure:
//!
//! - **curves** — per window, the share of steps on which the reward was σ, as mean ± sd over
//!   the learner's trials, with the random policy's mean beside it;
//! - **trajectories** — the recorded path of trial 1 (or of the long run when the figure asks
//!   for more steps), with the robot at the start and at the end;
//! - **opportunity maps** — the geometric map of where the goal can be met
//!   ([`goalrl::goals::opportunity::geometric_map`]), beside where the learner received σ, and
//!   how the two agree cell by cell ([`MapComparison`], stored in `results.json` as the
//!   figure's `maps` by [`record`]).
//!
//! Design decision: shares rather than reward sums, so that rows with different σ and φ share
//! one axis meaning; with σ > φ a window of `n` steps summing to `r` rewarded
//! `(r − nφ) / (n(σ − φ))` of its steps (compound rows give φ when no rule holds, so the same
//! holds for them).

use goalrl::goals::opportunity::{geometric_map, GeometricMap, Grid, WheelReach};
use goalrl_sim::RobotState;
use rayon::prelude::*;

use crate::experiment::{BudgetOverrides, Experiment, FigureKind, RowReward, TrialRecord};
use crate::outputs::FigureFile;
use crate::runner::RowRun;

/// Orientations per position of the geometric opportunity maps, over the whole circle: 8 in
/// each of Section 4's 9 θ bins (as many per bin as when only the goal's bin was sampled).
pub const MAP_SAMPLES: u32 = 72;

/// One panel of a learning-curve chart: a row's learning curve, as shares of steps rewarded per
/// window.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePanel {
    /// The row's name (a goal id).
    pub name: String,
    /// What the row is (the goal's meaning), shown beside the name.
    pub label: String,
    /// Per window, the learner's mean share of steps rewarded over the trials.
    pub mean: Vec<f64>,
    /// Per window, the standard deviation of that share over the trials (the band).
    pub sd: Vec<f64>,
    /// Per window, the random-policy baseline's mean share (empty when there is none).
    pub baseline: Vec<f64>,
}

/// What a figure draws.
#[derive(Debug, Clone)]
pub enum FigureData {
    /// Learning curves, one panel per row drawn.
    Curves {
        /// The panels, in row order.
        panels: Vec<CurvePanel>,
    },
    /// A recorded path in the row's arena.
    Trajectory {
        /// The path (about [`crate::experiment::TRAJECTORY_POINTS`] points).
        points: Vec<[f32; 2]>,
        /// The robot at the start and at the end, when a trial was recorded.
        ends: Option<Box<(RobotState, RobotState)>>,
        /// Steps of the trial drawn.
        steps: u64,
        /// Whether it is the long figure run (otherwise trial 1).
        long: bool,
    },
    /// Where a goal can be met, beside where the learner was rewarded.
    Opportunity {
        /// The geometric map of the goal's sensor pattern.
        geometric: GeometricMap,
        /// Steps rewarded per cell of `geometric.grid`, over all the learner's trials.
        rewarded: Vec<f64>,
        /// How the two maps agree ([`compare_maps`]).
        comparison: MapComparison,
    },
}

pub use crate::outputs::MapComparison;

/// Compares a geometric map with the measured map `rewarded` (steps rewarded per cell of the
/// same grid; [`MapComparison`]).
pub fn compare_maps(geometric: &GeometricMap, rewarded: &[f64]) -> MapComparison {
    let predicted = |c: usize| geometric.value.get(c).is_some_and(|v| *v > 0.0);
    let (mut n_pred, mut n_rew, mut both) = (0u64, 0u64, 0u64);
    let (mut steps, mut steps_pred) = (0.0, 0.0);
    for c in 0..geometric.value.len().max(rewarded.len()) {
        let (p, r) = (predicted(c), rewarded.get(c).copied().unwrap_or(0.0));
        n_pred += p as u64;
        n_rew += (r > 0.0) as u64;
        both += (p && r > 0.0) as u64;
        steps += r;
        if p {
            steps_pred += r;
        }
    }
    let pct = |a: f64, b: f64| (b > 0.0).then(|| 100.0 * a / b);
    MapComparison {
        cells: geometric.grid.len() as u64,
        predicted_cells: n_pred,
        rewarded_cells: n_rew,
        both_cells: both,
        rewarded_predicted_pct: pct(both as f64, n_rew as f64),
        predicted_rewarded_pct: pct(both as f64, n_pred as f64),
        rewarded_steps_predicted_pct: pct(steps_pred, steps),
        coverage_pct: 100.0 * geometric.coverage,
        state_pct: 100.0 * geometric.state_probability,
    }
}

/// Writes every opportunity figure's [`MapComparison`] into `results` (the figure's `maps`,
/// beside its files): figure data is computed after the results are assembled
/// ([`crate::pipeline`]), so a run without figure data has no `maps`.
pub fn record(results: &mut crate::results::Results, figures: &[Figure]) {
    for f in figures {
        let FigureData::Opportunity { comparison, .. } = &f.data else {
            continue;
        };
        let entry = results
            .experiments
            .get_mut(f.experiment)
            .and_then(|e| e.figures.iter_mut().find(|x| x.id == f.file.id));
        if let Some(entry) = entry {
            entry.maps = Some(*comparison);
        }
    }
}

/// One figure of a run: its files, whose it is, and what it draws.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The figure's files (`figures/<experiment>/<id>.svg` and `.png`).
    pub file: FigureFile,
    /// The experiment's index in the run.
    pub experiment: usize,
    /// The row it draws (`None`: the learning-curve chart over every row).
    pub row: Option<usize>,
    /// The caption of the experiment file's `[[figure]]` (empty for the learning-curve chart).
    pub caption: String,
    /// Trials per row of the run.
    pub trials: u32,
    /// Steps per trial of the run.
    pub steps: u64,
    /// What it draws.
    pub data: FigureData,
}

/// A learning curve of reward sums per window as shares of steps rewarded (see the module
/// docs). The last window may be shorter.
pub fn shares(curve: &[f64], window: u64, steps: u64, sigma: f64, phi: f64) -> Vec<f64> {
    let w = window.max(1);
    curve
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            let n = (steps.saturating_sub(i as u64 * w)).clamp(1, w) as f64;
            if sigma > phi {
                ((r - n * phi) / (n * (sigma - phi))).clamp(0.0, 1.0)
            } else {
                r / n
            }
        })
        .collect()
}

/// Per window, the mean and the sd (n − 1) of the trials' shares.
pub fn mean_sd(curves: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let len = curves.iter().map(Vec::len).min().unwrap_or(0);
    let n = curves.len() as f64;
    (0..len)
        .map(|i| {
            let m = curves.iter().map(|c| c[i]).sum::<f64>() / n;
            let var = if curves.len() > 1 {
                curves.iter().map(|c| (c[i] - m).powi(2)).sum::<f64>() / (n - 1.0)
            } else {
                0.0
            };
            (m, var.sqrt())
        })
        .unzip()
}

/// A row's learning-curve panel: the learner's trials as mean ± sd of the share of steps
/// rewarded, and the baseline's mean.
pub fn curve_panel(e: &Experiment, ri: usize, run: &RowRun) -> CurvePanel {
    let (w, p) = (e.spec.curve_window, &e.spec.reward_params);
    let to_shares = |trials: &[TrialRecord]| -> Vec<Vec<f64>> {
        trials
            .iter()
            .map(|t| shares(&t.curve, w, t.steps, p.sigma, p.phi))
            .collect()
    };
    let (mean, sd) = mean_sd(&to_shares(&run.trials));
    let (baseline, _) = mean_sd(&to_shares(&run.baseline));
    let row = &e.rows[ri];
    CurvePanel {
        name: row.name.clone(),
        label: row.label.clone(),
        mean,
        sd,
        baseline,
    }
}

/// Every figure of every experiment, with its data, in [`outputs::figures`]'s order; computed
/// in parallel on the current rayon pool (the geometric maps cast rays from every cell).
///
/// [`outputs::figures`]: crate::outputs::figures
pub fn figures(exps: &[Experiment], runs: &[Vec<RowRun>], budget: &BudgetOverrides) -> Vec<Figure> {
    let jobs: Vec<(usize, FigureFile)> = exps
        .iter()
        .enumerate()
        .flat_map(|(ei, e)| crate::outputs::figures(e).into_iter().map(move |f| (ei, f)))
        .collect();
    jobs.into_par_iter()
        .map(|(ei, file)| figure(exps, runs, budget, ei, file))
        .collect()
}

/// One figure's data.
fn figure(exps: &[Experiment], runs: &[Vec<RowRun>], budget: &BudgetOverrides, ei: usize, file: FigureFile) -> Figure {
    let e = &exps[ei];
    let rows = &runs[ei];
    let (trials, steps) = (e.trials(budget), e.steps(budget));
    let Some(f) = e.spec.figures.iter().find(|f| f.id == file.id) else {
        let panels = rows
            .iter()
            .enumerate()
            .map(|(ri, run)| curve_panel(e, ri, run))
            .collect();
        return Figure {
            file,
            experiment: ei,
            row: None,
            caption: String::new(),
            trials,
            steps,
            data: FigureData::Curves { panels },
        };
    };
    let ri = e.row_index(&f.row).expect("validated: a figure names a row");
    let (row, run) = (&e.rows[ri], &rows[ri]);
    let data = match f.kind {
        FigureKind::Trajectory => {
            // Both the first trial and the long run start at the arena's start pose.
            let long = f.steps.is_some();
            let rec = if long { run.long.first() } else { run.trials.first() };
            FigureData::Trajectory {
                points: rec.and_then(|t| t.trajectory.clone()).unwrap_or_default(),
                ends: rec.map(|t| Box::new((row.sim.initial_state(), t.end))),
                steps: rec.map_or(0, |t| t.steps),
                long,
            }
        }
        FigureKind::Opportunity => {
            let RowReward::Primitive(reward) = &row.reward else {
                unreachable!("validated: an opportunity figure draws a goal row")
            };
            let reach = WheelReach::of(&e.actions, &row.sim.params().motor);
            let geometric = geometric_map(&row.sim, &e.space, reward, &reach, MAP_SAMPLES);
            let grid = Grid::of(row.sim.arena());
            let rewarded: Vec<f64> = run.reward_map(grid.len()).into_iter().map(f64::from).collect();
            let comparison = compare_maps(&geometric, &rewarded);
            FigureData::Opportunity {
                geometric,
                rewarded,
                comparison,
            }
        }
        FigureKind::Curve => FigureData::Curves {
            panels: vec![curve_panel(e, ri, run)],
        },
    };
    Figure {
        file,
        experiment: ei,
        row: Some(ri),
        caption: f.caption.clone(),
        trials,
        steps,
        data,
    }
}

// The tests of this module: tests/integration/figures.rs.
