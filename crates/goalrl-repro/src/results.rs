//! `results.json`: the reproduction's public, versioned output.
//!
//! ```text
//! { "version": 1,
//!   "config": { "goalrl": "0.1.0", "quick": false, "trials": null, "steps": null, "long_steps": null },
//!   "experiments": [
//!     { "id": "table1-maintenance", "title": …, "paper": "Table 1", "arena": "open-5m",
//!       "reward": "maintenance", "trials": 10, "steps": 25000, "metrics_shown": ["M1", …],
//!       "spread": "sd", "paper_note": "…", "discussion": "…",
//!       "goals": [
//!         { "goal": "G1", "label": "Move forward at high speed", "arena": "open-5m",
//!           "reward": "maintenance", "values": [2.5, …],
//!           "metrics": { "M1": { "mean", "sd", "ci95", "values": [one per trial] }, … "M7": … },
//!           "paper": { "M1": { "mean": 37, "spread": 8, "kind": "sd" }, … },
//!           "curve": [mean reward per curve_window steps], "explain": "…",
//!           "catalog_valid": true, "screening": { "valid": false, "reason": "…" } } ],
//!       "table": "tables/table1-maintenance.csv",
//!       "figures": [
//!         { "id": "fig2a", "kind": "trajectory", "row": "G1",
//!           "svg": "figures/table1-maintenance/fig2a.svg",
//!           "png": "figures/table1-maintenance/fig2a.png", "caption": "…" }, …
//!         { "id": "curves", "kind": "curve", "svg": "figures/table1-maintenance/curves.svg",
//!           "png": "…", "caption": "Learning curves, …" } ] } ] }
//! ```
//!
//! The built-in experiments' ids: `table1-maintenance`, `table2-approach`, `table3-avoidance`,
//! `table4-achievement`, `small-arena`, `table5-compound` (the sensitivity runs in
//! `experiments/sensitivity/` keep their own ids). Every metric M1–M7
//! is given for every row; `metrics_shown` lists the paper's columns. `paper`
//! holds only what the paper prints (`spread` is absent where the paper prints none; `kind` says
//! whether it is a standard deviation or a 95% confidence half-width). `paper_note`,
//! `discussion` and `explain` are the experiment file's words, absent when empty; `values` is
//! absent for compound rows.
//!
//! `table` and `figures` say which files of the output directory belong to the experiment
//! (paths relative to it, with `/`; the naming rule is [`crate::outputs`]'s): each figure's `id`
//! (the experiment file's `[[figure]]` id, or `curves` for the chart of every row's learning
//! curve, which has no `row`), its `kind` (`trajectory`, `opportunity`, `curve`), the `row` it
//! draws, its `svg` and `png` files and its `caption` (absent when empty). Both fields were added
//! within version 1.
//!
//! Also added within version 1, for the verdicts ([`crate::agreement`]):
//!
//! - `agreement` (top level: every experiment that is not a sensitivity run; and per
//!   experiment): `{ "pattern": { "agree", "of" }, "numbers": { "agree", "of" },
//!   "median_ratio": { "M1": 1.18, … }, "learned": { "agree", "of" } }`: the paper-agreement
//!   score;
//! - per experiment `reward_on` (`learning-state` or `state-vector`: where Equations 4–7 were
//!   computed) and `sensitivity` (not one of the paper's artifacts);
//! - per goal `baseline` (the random policy's metrics, as `metrics`), `baseline_curve`, and
//!   `learned`: `{ "paper", "reading" }` (the paper's reading applied to its numbers and to
//!   ours), `vs_baseline` (`{ "metric", "learner", "baseline", "higher_is_better", "t", "df",
//!   "p", "better" }`, a one-sided Welch's t-test) and `learned` (the verdict);
//! - compound rows: `behaviour` (`{ "judged_by", "learner", "baseline", "test" }` over the
//!   measures `forward_along_wall_pct`, `contacts_per_1000`, `distance_m`, `on_track_pct`) and
//!   `rules` (per rule: `when`, `goal`, `type`, `active_pct`, `rewarded_pct`,
//!   `baseline_active_pct`).
//!
//! Also added within version 1, per opportunity figure: `maps` (`{ "cells", "predicted_cells",
//! "rewarded_cells", "both_cells", "rewarded_predicted_pct", "predicted_rewarded_pct",
//! "rewarded_steps_predicted_pct", "coverage_pct", "state_pct" }`), how the geometric map and
//! where reward was received agree cell by cell ([`crate::figures::MapComparison`]; a share is
//! absent when what it is a share of is empty). It is measured from the figure data, so it is
//! absent from a run that computed none (`RunParams::figures`, e.g. the Python package's runs
//! without `out`).
//! Also added within version 1, for the paper's claims ([`crate::claims`]): `claims` (top level,
//! after `agreement`; absent when no claim has all the experiments it needs in the run): per
//! claim `id`, `section`, `quote` (the paper's words), `test` (the statistic and the
//! condition), `needs` (the experiment ids it needs; `prefix<bins>` for a family), `numbers`
//! (`[{ "name", "value" }]`, absent when not testable), `verdict` (`supported`,
//! `not-supported`, `not-testable`) and `reason`; and per experiment `curve_window`, the steps
//! per window of the rows' curves.
//! Also added within version 1, for state spaces of one's own: per experiment `seeds_from`
//! (absent when its own) and `space` (`{ "name", "size", "states", "actions", "q_entries" }`),
//! per row `states` (a summary of the distinct learning states the learner visited per trial),
//! and top-level `spaces` (absent when empty): the comparisons of experiments that vary only a
//! default's state space ([`crate::spaces`]).
//!
//! Also added within version 1: `sweep` (top level, after `experiments`), only in the results of
//! `goalrl sweep`: the swept fields, each point's coordinates (each point is one entry of
//! `experiments`) and a summary per swept value ([`crate::sweep`]).
//!
//! The file holds no times and no absolute paths, so the same configuration gives the same bytes. The `version` changes when a field
//! changes meaning or disappears; new fields may be added within a version.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::agreement::{judged_metric, learned_by_reading, welch, Agreement, Welch};
use crate::claims::Claim;
use crate::experiment::{BehaviourMeasure, BudgetOverrides, Experiment, Spread, TrialRecord};
use crate::outputs::FigureFile;
use crate::runner::RowRun;
use crate::spaces::{SpaceComparison, SpaceInfo};
use goalrl::learn::metrics::{Summary, NAMES};

/// Schema version of `results.json`.
pub const VERSION: u32 = 1;

/// The whole of `results.json` (the schema above).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// Schema version of the file, [`VERSION`].
    pub version: u32,
    /// The settings the run was made with.
    pub config: RunConfig,
    /// The paper-agreement score over every experiment that is not a sensitivity run.
    pub agreement: Agreement,
    /// The paper's claims, each tested on this run's results ([`crate::claims`]); empty (absent
    /// in the file) when no claim has all the experiments it needs in the run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub claims: Vec<Claim>,
    /// One entry per experiment, in the order the experiments were given.
    pub experiments: Vec<ExperimentResult>,
    /// A sweep's axes, points and summary per swept value ([`crate::sweep::SweepInfo`]);
    /// absent for other runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<crate::sweep::SweepInfo>,
    /// Experiments that vary only a default's state space, side by side
    /// ([`crate::spaces::compare::compare`], which the pipeline calls after [`assemble`]); absent
    /// when the run has none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub spaces: Vec<SpaceComparison>,
}

/// The settings of the run that wrote the file: the crate version and the budget overrides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunConfig {
    /// Version of the goalrl crate that wrote the file.
    pub goalrl: String,
    /// Whether the run used `--quick`'s small budget.
    pub quick: bool,
    /// Trials per row in place of the experiment files' (`--trials` or `--quick`); `null` when
    /// the files' own were run.
    pub trials: Option<u32>,
    /// Steps per trial in place of the experiment files' (`--steps` or `--quick`); `null` when
    /// the files' own were run.
    pub steps: Option<u64>,
    /// Steps of the long figure runs in place of the files' (`--quick`); `null` when as written.
    pub long_steps: Option<u64>,
}

/// One experiment's results: its settings, its rows and its files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentResult {
    /// The experiment's id (e.g. `table1-maintenance`); it names the table and figure folder.
    pub id: String,
    /// The title of the experiment's section in the report.
    pub title: String,
    /// The paper's artifact the experiment reproduces, e.g. "Table 1".
    pub paper: String,
    /// The arena, or the rows' arenas joined with ", ".
    pub arena: String,
    /// The reward type, or `compound`.
    pub reward: String,
    /// Trials run per row (the file's, or the budget's override).
    pub trials: u32,
    /// Steps run per trial (the file's, or the budget's override).
    pub steps: u64,
    /// Steps per window of the rows' learning curves (`curve`, `baseline_curve`); 0 in files
    /// written before the field was added.
    #[serde(default)]
    pub curve_window: u64,
    /// The metrics the paper's table prints (its columns); every row still carries M1–M7.
    pub metrics_shown: Vec<String>,
    /// How the paper's `±` figures read: `sd`, or `ci95` for Table 4.
    pub spread: Spread,
    /// The experiment file's note on what the paper says where it gives no numbers; absent when
    /// empty.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub paper_note: String,
    /// The experiment file's comparison with the paper in words; absent when empty.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub discussion: String,
    /// Where rewards were computed (`state-vector` or `learning-state`).
    pub reward_on: String,
    /// A sensitivity run: not counted in the run's overall score.
    pub sensitivity: bool,
    /// The experiment whose trial seeds this one uses (a sensitivity run beside its default);
    /// absent when it uses its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds_from: Option<String>,
    /// The state space learned in, and the Q-table it implies.
    #[serde(default)]
    pub space: SpaceInfo,
    /// The paper-agreement score of this table.
    pub agreement: Agreement,
    /// One entry per row (a goal, or a compound rule set), in the report's order.
    pub goals: Vec<RowResult>,
    /// The experiment's table, `tables/<id>.csv` (relative to the output directory).
    #[serde(default)]
    pub table: String,
    /// The experiment's figures and their files, then its learning-curve chart
    /// (`figures/<id>/…`; [`crate::outputs`]).
    #[serde(default)]
    pub figures: Vec<FigureFile>,
}

/// One row of an experiment: a goal (or a compound rule set), our metrics and the baseline's,
/// the paper's numbers and the verdicts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RowResult {
    /// The row's name: a goal id (e.g. `G1`), or the `[[row]]`'s name.
    pub goal: String,
    /// What the row is: the goal's meaning, e.g. "Move forward at high speed".
    pub label: String,
    /// The name of the arena the row ran in.
    pub arena: String,
    /// The reward: `maintenance`, `approach`, `avoidance`, `achievement` or `compound:<rules>`.
    pub reward: String,
    /// The goal's values, one per attribute of the state space; absent for compound rows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// The learner's metrics `M1`…`M7` over the trials (mean, sd, 95% CI half-width and the
    /// per-trial values).
    pub metrics: BTreeMap<String, Summary>,
    /// The paper's printed values for this row by metric: only what the paper prints.
    pub paper: BTreeMap<String, PaperValue>,
    /// The learner's learning curve: the reward summed over each window of `curve_window` steps
    /// (the last window may be shorter), mean over the trials.
    pub curve: Vec<f64>,
    /// The experiment file's explanation of this row's differences from the paper; absent when
    /// it has none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explain: Option<String>,
    /// The goal catalog's validity column (the paper's "Is Goal Valid?" for its catalogs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub catalog_valid: Option<bool>,
    /// Our screening of the goal in the row's arena ([`goalrl::goals::generate::Screen`], without the
    /// cluster-size test): absent for compound rows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub screening: Option<Verdict>,
    /// Distinct learning states the learner visited per trial ([`TrialRecord::states`]); absent
    /// in results written before it was recorded.
    ///
    /// [`TrialRecord::states`]: crate::experiment::TrialRecord::states
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub states: Option<Summary>,
    /// The random-policy baseline's metrics (same arena, start, steps and reward).
    pub baseline: BTreeMap<String, Summary>,
    /// The baseline's mean reward per `curve_window` steps.
    pub baseline_curve: Vec<f64>,
    /// Learned or not, three ways ([`crate::agreement`]).
    pub learned: Learned,
    /// Behaviour measured from the simulator (compound rows).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub behaviour: Option<BehaviourResult>,
    /// Compound rows: each rule's share of the steps, active and rewarded.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rules: Vec<RuleShare>,
}

/// Is the goal learned?
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Learned {
    /// The paper's reading applied to the paper's numbers (absent without them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paper: Option<bool>,
    /// The paper's reading applied to ours.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reading: Option<bool>,
    /// The learner against the random baseline on the judged metric (absent with one trial).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vs_baseline: Option<Welch>,
    /// The verdict: better than the baseline (on the behaviour, for rows that have one).
    pub learned: Option<bool>,
}

/// Behaviour measures of a row: the learner's and the baseline's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BehaviourResult {
    /// The measure the row is judged by.
    pub judged_by: String,
    /// `forward_along_wall_pct`, `contacts_per_1000`, `on_track_pct`, `distance_m`.
    pub learner: BTreeMap<String, Summary>,
    /// The random-policy baseline's summaries of the same measures.
    pub baseline: BTreeMap<String, Summary>,
    /// The learner against the baseline on `judged_by`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub test: Option<Welch>,
}

/// One rule's share of the steps of a compound row, mean over the trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleShare {
    /// The rule's condition as written.
    pub when: String,
    /// The id of the rule's goal.
    pub goal: String,
    /// The rule's goal type (`type`): `maintenance`, `approach`, `avoidance` or `achievement`.
    #[serde(rename = "type")]
    pub ty: String,
    /// % of steps on which the rule was the one that applied.
    pub active_pct: f64,
    /// % of steps on which it applied and rewarded σ.
    pub rewarded_pct: f64,
    /// The baseline's `active_pct`.
    pub baseline_active_pct: f64,
}

fn behaviour_values(trials: &[TrialRecord], m: Option<BehaviourMeasure>) -> Vec<f64> {
    trials
        .iter()
        .map(|t| match m {
            Some(m) => m.of(&t.behaviour, t.steps),
            None => t.behaviour.distance,
        })
        .collect()
}

fn behaviour_summaries(trials: &[TrialRecord]) -> BTreeMap<String, Summary> {
    let mut out: BTreeMap<String, Summary> = BehaviourMeasure::ALL
        .iter()
        .map(|m| (m.key().to_string(), Summary::of(&behaviour_values(trials, Some(*m)))))
        .collect();
    out.insert("distance_m".into(), Summary::of(&behaviour_values(trials, None)));
    out
}

fn rule_shares(c: &goalrl::learn::reward::compound::Compound, run: &RowRun) -> Vec<RuleShare> {
    let mean = |trials: &[TrialRecord], i: usize, k: usize| {
        let v: Vec<f64> = trials
            .iter()
            .map(|t| 100.0 * t.rule_steps.get(i).map_or(0, |r| r[k]) as f64 / t.steps.max(1) as f64)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    c.rules
        .iter()
        .enumerate()
        .map(|(i, r)| RuleShare {
            when: r.condition.text().to_string(),
            goal: r.goal_id.clone(),
            ty: r.reward.ty.as_str().to_string(),
            active_pct: mean(&run.trials, i, 0),
            rewarded_pct: mean(&run.trials, i, 1),
            baseline_active_pct: mean(&run.baseline, i, 0),
        })
        .collect()
}

/// A screening verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Whether the screening found no reason the goal cannot occur in the row's arena.
    pub valid: bool,
    /// Why the goal cannot be valid; empty (absent in the file) when it is valid.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub reason: String,
}

/// Orientations per cell for the screening's geometry check: fine enough not to miss a pattern
/// that holds over a few tens of degrees.
const SCREEN_SAMPLES: u32 = 16;

/// Screens every goal row of every experiment, each distinct check once, in parallel.
fn screen_rows(exps: &[Experiment]) -> Vec<Vec<Option<Verdict>>> {
    use goalrl::goals::generate::{EventBounds, Screen};
    use rayon::prelude::*;
    use std::collections::BTreeSet;
    // A verdict depends on the arena, the robot, the space, the action set and the goal: rows
    // that agree on all of them (Tables 1-3 share their goals) are screened once.
    let key = |e: &Experiment, r: &crate::experiment::Row| -> Option<String> {
        let g = r.goal.as_ref()?;
        Some(format!(
            "{}|{:?}|{:?}|{:?}|{:?}|{g:?}|{:?}",
            r.arena,
            e.spec.robot,
            e.space,
            e.actions,
            r.goal_meta,
            r.free()
        ))
    };
    let mut seen = BTreeSet::new();
    let jobs: Vec<(String, usize, usize)> = exps
        .iter()
        .enumerate()
        .flat_map(|(ei, e)| {
            e.rows
                .iter()
                .enumerate()
                .filter_map(move |(ri, r)| Some((key(e, r)?, ei, ri)))
        })
        .filter(|(k, _, _)| seen.insert(k.clone()))
        .collect();
    // The one-step bounds depend on the robot and the action set only: once per experiment.
    let bounds: Vec<Option<EventBounds>> = exps
        .par_iter()
        .map(|e| {
            let r = e.rows.iter().find(|r| r.goal.is_some())?;
            Some(EventBounds::measure(&r.sim, &e.space, e.actions).expect("presets compile"))
        })
        .collect();
    let verdicts: BTreeMap<String, Verdict> = jobs
        .par_iter()
        .map(|(k, ei, ri)| {
            let (e, r) = (&exps[*ei], &exps[*ei].rows[*ri]);
            let (kind, _) = r.goal_meta.expect("goal rows have their kind");
            let sc = Screen {
                sim: &r.sim,
                space: &e.space,
                bounds: bounds[*ei].as_ref().expect("measured for experiments with goal rows"),
                min_cluster: 0,
                samples: SCREEN_SAMPLES,
            };
            let why = sc.check_free(kind, r.goal.as_deref().expect("a goal row"), &r.free(), u64::MAX);
            let v = Verdict {
                valid: why.is_none(),
                reason: why.unwrap_or_default(),
            };
            (k.clone(), v)
        })
        .collect();
    exps.iter()
        .map(|e| e.rows.iter().map(|r| key(e, r).map(|k| verdicts[&k].clone())).collect())
        .collect()
}

/// A value printed in the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaperValue {
    /// The printed mean over the paper's trials.
    pub mean: f64,
    /// The printed `±` figure; absent where the paper prints none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread: Option<f64>,
    /// What the spread is: a sample standard deviation (`sd`) or a 95% confidence half-width
    /// (`ci95`), as the experiment's [`ExperimentResult::spread`].
    pub kind: Spread,
}

fn joined(items: impl Iterator<Item = String>) -> String {
    let mut v: Vec<String> = Vec::new();
    for i in items {
        if !v.contains(&i) {
            v.push(i);
        }
    }
    v.join(", ")
}

/// Assembles the results of finished runs; the paper's claims are added from them by the
/// pipeline ([`crate::claims::paper::evaluate`], kept apart so that the claims, which read
/// these results, are not a dependency of them).
pub fn assemble(exps: &[Experiment], runs: &[Vec<RowRun>], budget: &BudgetOverrides, quick: bool) -> Results {
    let screening = screen_rows(exps);
    let experiments: Vec<ExperimentResult> = exps
        .iter()
        .zip(runs)
        .zip(&screening)
        .map(|((e, rows), verdicts)| {
            let steps = e.steps(budget);
            let goals: Vec<RowResult> = e
                .rows
                .iter()
                .zip(rows)
                .zip(verdicts)
                .map(|((r, run), verdict)| goal_result(e, r, run, verdict.clone(), steps))
                .collect();
            ExperimentResult {
                id: e.spec.id.clone(),
                title: e.spec.title.clone(),
                paper: e.spec.paper.clone(),
                arena: joined(e.rows.iter().map(|r| r.arena.clone())),
                reward: joined(e.rows.iter().map(|r| r.reward.kind().as_str().to_string())),
                trials: e.trials(budget),
                steps,
                curve_window: e.spec.curve_window,
                metrics_shown: e.spec.metrics.clone(),
                spread: e.spec.spread,
                paper_note: e.spec.paper_note.trim().to_string(),
                discussion: e.spec.discussion.trim().to_string(),
                reward_on: e.spec.reward_params.on.as_str().to_string(),
                sensitivity: e.spec.sensitivity,
                seeds_from: e.spec.seeds_from.clone(),
                space: SpaceInfo::of(&e.space, e.actions.len()),
                agreement: agreement_of(&goals),
                goals,
                table: crate::outputs::table_file(&e.spec.id),
                figures: crate::outputs::figures(e),
            }
        })
        .collect();
    Results {
        version: VERSION,
        claims: Vec::new(),
        config: RunConfig {
            goalrl: env!("CARGO_PKG_VERSION").to_string(),
            quick,
            trials: budget.trials,
            steps: budget.steps,
            long_steps: budget.long_steps,
        },
        agreement: Agreement::total(experiments.iter().filter(|e| !e.sensitivity).map(|e| &e.agreement)),
        spaces: Vec::new(),
        experiments,
        sweep: None,
    }
}

/// A table's paper-agreement score from its rows.
fn agreement_of(goals: &[RowResult]) -> Agreement {
    let mut a = Agreement::default();
    for g in goals {
        if let (Some(p), Some(o)) = (g.learned.paper, g.learned.reading) {
            a.pattern.add(p == o);
        }
        if let Some(l) = g.learned.learned {
            a.learned.add(l);
        }
        for (m, p) in &g.paper {
            a.number(m, p.mean, p.spread, g.metrics[m].mean);
        }
    }
    a.finish()
}

fn goal_result(
    e: &Experiment,
    r: &crate::experiment::Row,
    run: &RowRun,
    screening: Option<Verdict>,
    steps: u64,
) -> RowResult {
    let metrics: BTreeMap<String, Summary> = NAMES.iter().map(|m| (m.to_string(), run.summary(m))).collect();
    let baseline: BTreeMap<String, Summary> = NAMES.iter().map(|m| (m.to_string(), run.baseline_summary(m))).collect();
    let paper: BTreeMap<String, PaperValue> = e
        .spec
        .paper_values
        .get(&r.name)
        .map(|vals| {
            vals.iter()
                .map(|(m, v)| {
                    (
                        m.clone(),
                        PaperValue {
                            mean: v[0],
                            spread: v.get(1).copied(),
                            kind: e.spec.spread,
                        },
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let kind = r.reward.kind();
    let judged = judged_metric(kind).as_str();
    let vs_baseline = welch(judged, &metrics[judged].values, &baseline[judged].values, true);
    let behaviour = r.behaviour.map(|m| BehaviourResult {
        judged_by: m.key().to_string(),
        learner: behaviour_summaries(&run.trials),
        baseline: behaviour_summaries(&run.baseline),
        test: welch(
            m.key(),
            &behaviour_values(&run.trials, Some(m)),
            &behaviour_values(&run.baseline, Some(m)),
            m.higher_is_better(),
        ),
    });
    let learned = match &behaviour {
        Some(b) => b.test.as_ref().map(|t| t.better),
        None => vs_baseline.as_ref().map(|t| t.better),
    };
    let rules = match &r.reward {
        crate::experiment::RowReward::Compound(c) => rule_shares(c, run),
        crate::experiment::RowReward::Primitive(_) => vec![],
    };
    RowResult {
        goal: r.name.clone(),
        label: r.label.clone(),
        arena: r.arena.clone(),
        reward: r.reward.label(),
        values: r.goal.clone(),
        learned: Learned {
            // The paper's reading of its numbers, or its statement that the row was learned.
            paper: learned_by_reading(kind, steps, |m| paper.get(m.as_str()).map(|p| p.mean))
                .or_else(|| e.spec.paper_learned.contains(&r.name).then_some(true)),
            reading: learned_by_reading(kind, steps, |m| metrics.get(m.as_str()).map(|s| s.mean)),
            vs_baseline,
            learned,
        },
        metrics,
        paper,
        curve: run.mean_curve(),
        baseline_curve: run.baseline_curve(),
        states: (!run.trials.is_empty()).then(|| {
            let v: Vec<f64> = run.trials.iter().map(|t| t.states as f64).collect();
            Summary::of(&v)
        }),
        baseline,
        explain: e.spec.explain.get(&r.name).map(|s| s.trim().to_string()),
        catalog_valid: r.goal_meta.and_then(|m| m.1),
        screening,
        behaviour,
        rules,
    }
}

impl ExperimentResult {
    /// The experiment's table as CSV (`tables/<experiment>.csv`): paper and ours for every
    /// shown metric, one line per row.
    pub fn to_csv(&self) -> String {
        let e = self;
        let mut s = String::from("goal,label,arena");
        for m in &e.metrics_shown {
            let _ = write!(s, ",paper_{m},paper_{m}_spread,{m}_mean,{m}_sd,{m}_ci95");
        }
        s.push('\n');
        for g in &e.goals {
            let _ = write!(s, "{},\"{}\",{}", g.goal, g.label.replace('"', "'"), g.arena);
            for m in &e.metrics_shown {
                let (pm, ps) = match g.paper.get(m) {
                    Some(p) => (p.mean.to_string(), p.spread.map(|x| x.to_string()).unwrap_or_default()),
                    None => (String::new(), String::new()),
                };
                let o = &g.metrics[m];
                let _ = write!(s, ",{pm},{ps},{},{},{}", o.mean, o.sd, o.ci95);
            }
            s.push('\n');
        }
        s
    }
}
