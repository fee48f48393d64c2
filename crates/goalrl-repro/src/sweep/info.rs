//! The sweep's section of `results.json` as data: what [`super::summary`] assembles from a
//! sweep's results, and what the results hold in their `sweep` field. Types only, importing
//! nothing of the sweep or the results, so that the results can carry the section without
//! either importing the other back (the schema is in [`super::summary`]'s docs).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How the points' trial seeds are chosen (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SeedMode {
    /// From the sweep's id and the point's coordinates (the default).
    #[default]
    PerPoint,
    /// The base experiment's seeds for every point (common random numbers).
    Base,
}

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
