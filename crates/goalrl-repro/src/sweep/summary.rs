//! The sweep's section of `results.json` and its two tables.
//!
//! ```text
//! "sweep": { "id": "alpha-gamma", "title": "…", "seeds": "per-point",
//!   "axes": [ { "field": "learner.alpha", "values": [0.1, 0.5] }, … ],
//!   "points": [ { "experiment": "alpha-gamma-1", "coords": { "learner.alpha": 0.1, … } }, … ],
//!   "summary": [ { "field": "learner.alpha", "value": 0.1, "row": "G1", "points": 3,
//!                  "learned": [3, 3], "mean": { "M1": 12.5, …, "M7": 0.9 } }, … ] }
//! ```
//!
//! A summary line is one swept value of one field, for one row: over the points that give the
//! field that value (whatever the other fields), the number of points, how many of them learned
//! the row against the random baseline (`[learned, judged]`, the verdict of
//! [`crate::agreement`]), and the mean over those points of each metric's mean over trials
//! (`null` where a metric has no value). It is the marginal view: how a metric moves with one
//! field, the others averaged over the grid.
//!
//! `sweep.csv` has one line per point and row (its coordinates, the verdict and the metric
//! means); `summary.csv` one per summary line. [`SweepInfo::charts`] draws the summary as one
//! chart per swept field: the rows' mean of the metric that judges learning, against the
//! field's values.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;

use goalrl::metrics::NAMES;

use super::{SeedMode, Sweep};
use crate::results::Results;

/// The sweep's section of `results.json` (the module docs give the schema).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepInfo {
    /// The sweep's id.
    pub id: String,
    /// The sweep's title (its id when it has none).
    pub title: String,
    /// How the points' seeds were chosen.
    pub seeds: SeedMode,
    /// The swept fields and their values.
    pub axes: Vec<AxisInfo>,
    /// Each point: its experiment's id and its coordinates.
    pub points: Vec<PointInfo>,
    /// Per swept value and row: the marginal means.
    pub summary: Vec<SummaryLine>,
}

/// A swept field and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisInfo {
    /// The field's dotted path.
    pub field: String,
    /// Its values, in the order points take them.
    pub values: Vec<serde_json::Value>,
}

/// One point of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointInfo {
    /// The id of the point's experiment (its entry in `experiments`).
    pub experiment: String,
    /// The values it gives the swept fields.
    pub coords: BTreeMap<String, serde_json::Value>,
}

/// One swept value of one field, for one row (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryLine {
    /// The field.
    pub field: String,
    /// The value.
    pub value: serde_json::Value,
    /// The row's name.
    pub row: String,
    /// Points with this value that have this row.
    pub points: usize,
    /// `[learned, judged]`: of those points, how many learned the row against the random
    /// baseline, and how many could be judged.
    pub learned: [usize; 2],
    /// Per metric, the mean over the points of its mean over trials.
    pub mean: BTreeMap<String, Option<f64>>,
}

fn json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// A value as a CSV cell: strings bare, anything else as JSON writes it, quoted when needed.
fn cell(v: &serde_json::Value) -> String {
    let text = label(v);
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text
    }
}

fn number(x: Option<f64>) -> String {
    x.map(|x| x.to_string()).unwrap_or_default()
}

pub(super) fn info(sweep: &Sweep, results: &Results) -> SweepInfo {
    let points: Vec<PointInfo> = sweep
        .points
        .iter()
        .zip(&sweep.experiments)
        .map(|(p, e)| PointInfo {
            experiment: e.spec.id.clone(),
            coords: p.coords.iter().map(|(k, v)| (k.clone(), json(v))).collect(),
        })
        .collect();
    let by_id: BTreeMap<&str, &crate::results::ExperimentResult> =
        results.experiments.iter().map(|e| (e.id.as_str(), e)).collect();
    let mut summary = Vec::new();
    for axis in &sweep.axes {
        for value in &axis.values {
            let chosen: Vec<&crate::results::ExperimentResult> = sweep
                .points
                .iter()
                .zip(&sweep.experiments)
                .filter(|(p, _)| p.get(&axis.field) == Some(value))
                .filter_map(|(_, e)| by_id.get(e.spec.id.as_str()).copied())
                .collect();
            let mut rows: Vec<&str> = Vec::new();
            for e in &chosen {
                for g in &e.goals {
                    if !rows.contains(&g.goal.as_str()) {
                        rows.push(&g.goal);
                    }
                }
            }
            for row in rows {
                let goals: Vec<&crate::results::RowResult> = chosen
                    .iter()
                    .filter_map(|e| e.goals.iter().find(|g| g.goal == row))
                    .collect();
                let verdicts: Vec<bool> = goals.iter().filter_map(|g| g.learned.learned).collect();
                let mean = NAMES
                    .iter()
                    .map(|m| {
                        let v: Vec<f64> = goals
                            .iter()
                            .filter_map(|g| g.metrics.get(*m).map(|s| s.mean))
                            .filter(|x| x.is_finite())
                            .collect();
                        let mean = (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
                        (m.to_string(), mean)
                    })
                    .collect();
                summary.push(SummaryLine {
                    field: axis.field.clone(),
                    value: json(value),
                    row: row.to_string(),
                    points: goals.len(),
                    learned: [verdicts.iter().filter(|&&b| b).count(), verdicts.len()],
                    mean,
                });
            }
        }
    }
    SweepInfo {
        id: sweep.spec.id.clone(),
        title: if sweep.spec.title.is_empty() {
            sweep.spec.id.clone()
        } else {
            sweep.spec.title.clone()
        },
        seeds: sweep.spec.seeds,
        axes: sweep
            .axes
            .iter()
            .map(|a| AxisInfo {
                field: a.field.clone(),
                values: a.values.iter().map(json).collect(),
            })
            .collect(),
        points,
        summary,
    }
}

/// One swept field's chart ([`SweepInfo::charts`]): per row, the mean over points of `metric`
/// at each of the field's values.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepChart {
    /// The swept field.
    pub field: String,
    /// Its values, as the x axis labels them.
    pub values: Vec<String>,
    /// The metric drawn (`M1`…`M7`).
    pub metric: String,
    /// Per row: its name and the metric's mean at each value (`None`: no point has it).
    pub series: Vec<(String, Vec<Option<f64>>)>,
}

/// The chart's file, relative to the output folder: `figures/sweep/<field>.svg` (or `.png`).
pub fn chart_file(field: &str, ext: &str) -> String {
    format!("figures/sweep/{field}.{ext}")
}

/// A value as a label (charts, tables): strings bare, anything else as JSON writes it.
pub fn label(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The metric that judges learning for every row of `rows` (results rows' `reward`), if they
/// share one; else M2, the steps rewarded, which every goal type has.
fn shared_metric<'a>(rewards: impl Iterator<Item = &'a str>) -> String {
    use crate::experiment::RewardKind;
    let kind = |r: &str| match goalrl::reward::GoalType::parse(r) {
        Some(t) => RewardKind::Goal(t),
        None => RewardKind::Compound,
    };
    let mut metrics = rewards.map(|r| crate::agreement::judged_metric(kind(r)).as_str().to_string());
    let first = metrics.next().unwrap_or_else(|| "M2".to_string());
    if metrics.all(|m| m == first) {
        first
    } else {
        "M2".to_string()
    }
}

impl SweepInfo {
    /// One chart per swept field, from the summary (see the module docs).
    pub fn charts(&self, results: &Results) -> Vec<SweepChart> {
        let metric = shared_metric(
            results
                .experiments
                .iter()
                .flat_map(|e| e.goals.iter().map(|g| g.reward.as_str())),
        );
        self.axes
            .iter()
            .map(|a| {
                let mut rows: Vec<String> = Vec::new();
                for l in self.summary.iter().filter(|l| l.field == a.field) {
                    if !rows.contains(&l.row) {
                        rows.push(l.row.clone());
                    }
                }
                let series = rows
                    .into_iter()
                    .map(|row| {
                        let ys = a
                            .values
                            .iter()
                            .map(|v| {
                                self.summary
                                    .iter()
                                    .find(|l| l.field == a.field && &l.value == v && l.row == row)
                                    .and_then(|l| l.mean.get(&metric).copied().flatten())
                            })
                            .collect();
                        (row, ys)
                    })
                    .collect();
                SweepChart {
                    field: a.field.clone(),
                    values: a.values.iter().map(label).collect(),
                    metric: metric.clone(),
                    series,
                }
            })
            .collect()
    }

    /// `sweep.csv`: one line per point and row of `results` (this sweep's).
    pub fn points_csv(&self, results: &Results) -> String {
        let mut s = String::from("point,experiment");
        for a in &self.axes {
            let _ = write!(s, ",{}", cell(&serde_json::Value::String(a.field.clone())));
        }
        s.push_str(",row,learned");
        for m in NAMES {
            let _ = write!(s, ",{m}_mean");
        }
        s.push('\n');
        for (i, p) in self.points.iter().enumerate() {
            let Some(e) = results.experiments.iter().find(|e| e.id == p.experiment) else {
                continue;
            };
            for g in &e.goals {
                let _ = write!(s, "{},{}", i + 1, p.experiment);
                for a in &self.axes {
                    let _ = write!(s, ",{}", p.coords.get(&a.field).map(cell).unwrap_or_default());
                }
                let learned = g.learned.learned.map(|b| b.to_string()).unwrap_or_default();
                let _ = write!(s, ",{},{learned}", cell(&serde_json::Value::String(g.goal.clone())));
                for m in NAMES {
                    let _ = write!(
                        s,
                        ",{}",
                        number(g.metrics.get(m).map(|x| x.mean).filter(|x| x.is_finite()))
                    );
                }
                s.push('\n');
            }
        }
        s
    }

    /// `summary.csv`: one line per summary line.
    pub fn summary_csv(&self) -> String {
        let mut s = String::from("field,value,row,points,learned,judged");
        for m in NAMES {
            let _ = write!(s, ",{m}_mean");
        }
        s.push('\n');
        for l in &self.summary {
            let _ = write!(
                s,
                "{},{},{},{},{},{}",
                cell(&serde_json::Value::String(l.field.clone())),
                cell(&l.value),
                cell(&serde_json::Value::String(l.row.clone())),
                l.points,
                l.learned[0],
                l.learned[1]
            );
            for m in NAMES {
                let _ = write!(s, ",{}", number(l.mean.get(m).copied().flatten()));
            }
            s.push('\n');
        }
        s
    }
}
