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

use std::fmt::Write as _;

use goalrl::learn::metrics::NAMES;

use super::info::SweepInfo;
use crate::results::Results;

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
    /// The y axis's label: for a sweep, the metric "mean over the points".
    pub axis: String,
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
    let kind = |r: &str| match goalrl::learn::reward::GoalType::parse(r) {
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
                    axis: format!("{metric}, mean over the points"),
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
