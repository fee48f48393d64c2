//! The names of a run's output files, and the check that no two of them are the same.
//!
//! A run (`goalrl reproduce`, or `goalrl run a.toml b.toml …`) writes into one directory:
//!
//! ```text
//! results.json  report.md  report.html  timing.json  journal.jsonl   one each per run
//! tables/<experiment>.csv                                             one per experiment
//! figures/<experiment>/<figure>.svg and .png                         one per [[figure]]
//! figures/<experiment>/curves.svg and .png                           the learning curves
//! ```
//!
//! so that the paper's reproduction writes `figures/table1-maintenance/fig2a.svg`: the paper's
//! figure number stays the file's name, under the table it belongs to.
//!
//! ## Why a folder per experiment
//!
//! Experiments are meant to be run together, and `extends` makes them share figures: two
//! sensitivity runs that both extend `table5-compound` both draw `fig7`. The figure's file must
//! therefore say which experiment drew it, and the rule that says so is the same for every figure
//! of every run, so that a file's name never depends on which other experiments happened to be in
//! the run (a prefix added "only when needed" would rename a figure when a second experiment
//! joins). Of the two uniform rules, a folder per experiment (`figures/<experiment>/fig7.svg`)
//! rather than a prefix (`figures/<experiment>-fig7.svg`):
//!
//! - keeps the figure's own id as its file name, so the paper's `fig2a` is found as `fig2a.svg`;
//! - cannot make two pairs meet: with a prefix, experiment `a-b`'s figure `c` and experiment
//!   `a`'s figure `b-c` would both be `a-b-c.svg`;
//! - lists one experiment's figures together.
//!
//! Tables stay `tables/<experiment>.csv`: an experiment has one table, so its id alone names it.
//!
//! ## Why names cannot clash
//!
//! Every name above is built from an experiment id and, for figures, a figure id, and both are
//! checked when the experiment is loaded ([`crate::experiment::Experiment::from_toml`]): each is
//! a plain file name (letters, digits, `-`, `_`, `.`, not starting with `.`, so never a path that
//! leaves its folder; nor ending with `.`, which Windows drops), figure ids are unique within
//! their experiment and none is [`CURVES`].
//! Across experiments, [`check`] refuses a run whose experiments would write the same file, which
//! with these rules means two experiments whose ids are equal ignoring case (one file given
//! twice, or a file that extends another and keeps the id it inherits, run beside its parent).
//! Names are compared ignoring case,
//! because on case-insensitive file systems (macOS, Windows by default) `Fig2a.svg` and
//! `fig2a.svg` are one file. Every refusal happens before any trial runs and before anything is
//! written.
//!
//! `results.json` lists each experiment's table and figures with these paths
//! ([`crate::results::ExperimentResult::figures`]); the paths are relative to the output
//! directory and always use `/`.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use crate::experiment::{Experiment, FigureKind};
use goalrl::error::{Error, Result};

/// The file stem of every experiment's learning-curve chart (all its rows, mean over trials).
/// No `[[figure]]` may take it.
pub const CURVES: &str = "curves";

/// An experiment's table, relative to the output directory.
pub fn table_file(experiment: &str) -> String {
    format!("tables/{experiment}.csv")
}

/// A figure's file (`ext` is `svg` or `png`), relative to the output directory.
pub fn figure_file(experiment: &str, figure: &str, ext: &str) -> String {
    format!("figures/{experiment}/{figure}.{ext}")
}

pub use goalrl::input::{is_file_name, FILE_NAME_RULE};

/// One figure of an experiment, as `results.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureFile {
    /// The figure's id (`fig2a`), or [`CURVES`] for the learning-curve chart.
    pub id: String,
    /// What it draws.
    pub kind: FigureKind,
    /// The row it draws; absent for the learning-curve chart, which draws every row.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub row: Option<String>,
    /// `figures/<experiment>/<id>.svg`.
    pub svg: String,
    /// `figures/<experiment>/<id>.png`, the same drawing rasterised.
    pub png: String,
    /// The experiment file's caption (empty when none).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
    /// An opportunity map's two maps compared ([`MapComparison`]); absent for
    /// other figures and when the run computed no figure data ([`crate::figures::record`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maps: Option<MapComparison>,
}

/// An experiment's figures, in the order of its file, then its learning-curve chart.
pub fn figures(e: &Experiment) -> Vec<FigureFile> {
    let id = &e.spec.id;
    let file = |fig: &str, kind, row, caption| FigureFile {
        id: fig.to_string(),
        kind,
        row,
        svg: figure_file(id, fig, "svg"),
        png: figure_file(id, fig, "png"),
        caption,
        maps: None,
    };
    e.spec
        .figures
        .iter()
        .map(|f| file(&f.id, f.kind, Some(f.row.clone()), f.caption.clone()))
        .chain(std::iter::once(file(
            CURVES,
            FigureKind::Curve,
            None,
            match e.spec.title.trim() {
                "" => "Learning curves".to_string(),
                t => format!("Learning curves, {t}"),
            },
        )))
        .collect()
}

/// Every file an experiment writes, relative to the output directory.
pub fn files(e: &Experiment) -> Vec<String> {
    let mut v = vec![table_file(&e.spec.id)];
    for f in figures(e) {
        v.push(f.svg);
        v.push(f.png);
    }
    v
}

/// Refuses experiments that would write the same file in one run (compared ignoring case),
/// naming both experiments and the fix.
pub fn check(exps: &[Experiment]) -> Result<()> {
    let mut seen: BTreeMap<String, &Experiment> = BTreeMap::new();
    for e in exps {
        for f in files(e) {
            let Some(first) = seen.get(&f.to_lowercase()) else {
                seen.insert(f.to_lowercase(), e);
                continue;
            };
            let fix = if std::ptr::eq(*first, e) {
                // Not from a loaded file (those have unique figure ids), but `spec` is public.
                "give every figure of the experiment its own id, other than `curves`"
            } else if first.origin == e.origin {
                "name each experiment file once"
            } else {
                "give one of them another `id` (a run's files are named after its experiments' ids: \
                 tables/<id>.csv, figures/<id>/…; ids that differ only in case name the same files)"
            };
            return Err(Error::Clash {
                file: f,
                first: format!("{} (id `{}`)", first.origin, first.spec.id),
                second: format!("{} (id `{}`)", e.origin, e.spec.id),
                fix: fix.to_string(),
            });
        }
    }
    Ok(())
}

/// How an opportunity figure's two maps agree, cell by cell: the geometric map's prediction
/// (opportunity > 0) against where reward σ was received in the run (`results.json`: the
/// figure's `maps`).
///
/// Design decision: cells, not values. The geometric map is a share of sampled poses and the
/// measured map a count of steps; they have no common scale, but both say *where*. The two
/// shares answer two questions: does the geometry explain where the learner was rewarded
/// (`rewarded_predicted_pct`, which should be near 100% when the map matches the reward), and
/// how much of the predicted region the learner used (`predicted_rewarded_pct`, which depends on
/// where the learner went, not only on the map).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapComparison {
    /// Cells of the grid.
    pub cells: u64,
    /// Cells the geometric map predicts: opportunity > 0.
    pub predicted_cells: u64,
    /// Cells where reward was received in some trial.
    pub rewarded_cells: u64,
    /// Cells both predicted and rewarded.
    pub both_cells: u64,
    /// `100 · both / rewarded`: % of the rewarded cells that the geometric map predicts;
    /// absent when no cell was rewarded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rewarded_predicted_pct: Option<f64>,
    /// `100 · both / predicted`: % of the predicted cells where reward was received; absent
    /// when the map predicts no cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predicted_rewarded_pct: Option<f64>,
    /// % of the rewarded steps that were received in predicted cells; absent when none was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rewarded_steps_predicted_pct: Option<f64>,
    /// The geometric map's coverage ([`goalrl::goals::opportunity::GeometricMap::coverage`]), as a %.
    pub coverage_pct: f64,
    /// The chance of the whole goal state ([`goalrl::goals::opportunity::GeometricMap::state_probability`]), as a %.
    pub state_pct: f64,
}

// The tests of this module: tests/integration/outputs.rs.
