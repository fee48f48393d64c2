//! Sweeps as data: a grid (or a list) of changes to an experiment, expanded into one experiment
//! per point, run like any other, and summarised per swept value.
//!
//! ```toml
//! id = "alpha-gamma"              # names the points' experiments: alpha-gamma-1, alpha-gamma-2, …
//! title = "Step size and discount on Table 1"
//! base = "table1-maintenance"     # the experiment every point starts from (a built-in id or a
//!                                 # file, relative to this one); a swept `extends` replaces it
//! seeds = "per-point"             # or "base" (below)
//! figures = false                 # default: no figures, no long trajectory runs
//!
//! [set]                           # fields every point changes
//! trials = 5
//! steps = 10000
//!
//! [grid]                          # every combination of these values
//! learner.alpha = [0.1, 0.3, 0.5]
//! learner.gamma = [0.9, 0.95]
//! seed = [1, 2, 3]                # replicates are a swept seed
//!
//! [[point]]                       # or (and) a list of points, each combined with the grid
//! only = ["G1"]
//! ```
//!
//! A field is any experiment field by its dotted path (`learner.epsilon`, `reward_params.rho`,
//! `robot.wheel_radius`, `extends`, `only`, …), with the value it would have in an experiment
//! file. The grid's axes are taken in the order of their paths (alphabetical; `toml` keeps
//! tables sorted), the first axis varying slowest; listed points come in file order, each
//! combined with every grid combination. `id` and `seeds_from` cannot be swept: the sweep sets
//! them.
//!
//! **Seeds from coordinates.** A trial's seed derives from `(seed, seeds_from, row, trial)`
//! ([`Experiment::trial_seed`]). With `seeds = "per-point"` (the default) each point's
//! `seeds_from` is `<sweep id>/<its coordinates>` (`alpha-gamma/learner.alpha = 0.3, …`), so
//! every trial's random streams follow from the sweep's id, the point's coordinates, the row and
//! the trial number: not from the point's position in the grid, the shard that runs it, the
//! machine or the thread. Adding values to the grid leaves the other points' seeds alone. With
//! `seeds = "base"` every point uses its base experiment's trial seeds (common random numbers),
//! so a point that changes nothing reproduces the base experiment's numbers exactly, and
//! differences between points come from the changes alone; a swept `seed` still separates
//! replicates.
//!
//! **Validation.** Every point is compiled (every file read, every field checked, by
//! [`crate::validate`]) when the sweep is loaded, before any work: an error names the sweep file,
//! the point and its coordinates, and the field. A grid of more than [`MAX_POINTS`] points is
//! refused before it is expanded.
//!
//! **Running.** A sweep is a list of experiments, so it runs by [`crate::pipeline::run`] (locally,
//! on rayon) and its `results.json` is the usual one with a `sweep` section ([`SweepInfo`]: the
//! axes, each point's coordinates, and a summary per swept value). Its work is split into
//! [`crate::runner::Job`]s (a row's chain of trials, or a long run): [`shard`] runs a slice of
//! them and merges slices, [`remote`] runs batches of them in other processes (the Ray backend
//! of the Python package) and takes their trials back into the journal. Whatever splits the
//! work, the trials are the same, and the results are assembled from the journal in one fixed
//! order, so `results.json` is the same bytes.

mod info;
pub mod remote;
pub mod shard;
mod summary;

pub use info::{AxisInfo, PointInfo, SeedMode, SummaryLine, SweepInfo};
pub use summary::{chart_file, label, SweepChart};

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

use goalrl::learn::metrics::NAMES;

use goalrl::error::{Error, Result};
use goalrl::rng::hash_str;

use crate::experiment::{BudgetOverrides, Experiment, TrialRecord};
use crate::pipeline::{RunOutput, RunParams};
use crate::results::Results;
use crate::runner::TrialStore;

/// At most this many points per sweep. Each point is a whole experiment, compiled up front and
/// held in memory: about 13 KB a point and 4 KB a row (measured: 20,000 one-row points compile
/// in 9 s to 340 MB; 2,000 points of 12 rows in 2.5 s to 110 MB). 100,000 points took 1.7 GB.
pub const MAX_POINTS: usize = 20_000;

/// At most this many rows in all the points of a sweep (with [`MAX_POINTS`], under 1 GB).
pub const MAX_SWEEP_ROWS: usize = 100_000;

/// A sweep file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Names the sweep's points (`<id>-1`, `<id>-2`, …): a plain file name.
    pub id: String,
    /// Words for the report (default: the id).
    #[serde(default)]
    pub title: String,
    /// The experiment every point extends: a built-in id or a file relative to the sweep file
    /// (required unless every point sets `extends`).
    #[serde(default)]
    pub base: Option<String>,
    /// How trial seeds are chosen.
    #[serde(default)]
    pub seeds: SeedMode,
    /// Keep the base experiment's figures (and their long runs) in every point (default false).
    #[serde(default)]
    pub figures: bool,
    /// Fields every point sets.
    #[serde(default)]
    pub set: toml::Table,
    /// Every combination of these values: dotted field paths to arrays of values.
    #[serde(default)]
    pub grid: toml::Table,
    /// Listed points (`[[point]]`), each combined with every grid combination.
    #[serde(default, rename = "point")]
    pub points: Vec<toml::Table>,
}

/// One swept field and its values, in the order points take them.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The field's dotted path.
    pub field: String,
    /// Its values.
    pub values: Vec<toml::Value>,
}

/// One point of the sweep: the field values it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// `(dotted path, value)`, listed fields first, then the grid's in axis order.
    pub coords: Vec<(String, toml::Value)>,
}

impl Point {
    /// `learner.alpha = 0.3, learner.gamma = 0.9` (`base` for a point that changes nothing).
    pub fn describe(&self) -> String {
        if self.coords.is_empty() {
            return "base".to_string();
        }
        self.coords
            .iter()
            .map(|(k, v)| format!("{k} = {}", canonical(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The value this point gives `field`, if it sets it.
    pub fn get(&self, field: &str) -> Option<&toml::Value> {
        self.coords.iter().find(|(k, _)| k == field).map(|(_, v)| v)
    }
}

/// A compiled, validated sweep: its points and one experiment per point.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The file as written.
    pub spec: SweepSpec,
    /// Where it came from (for messages).
    pub origin: String,
    /// The swept fields (listed points' fields first, then the grid's).
    pub axes: Vec<Axis>,
    /// The points; `points[i]` is `experiments[i]`.
    pub points: Vec<Point>,
    /// One compiled experiment per point.
    pub experiments: Vec<Experiment>,
}

/// Fields a sweep sets itself.
const RESERVED: [&str; 2] = ["id", "seeds_from"];

impl Sweep {
    /// Reads and validates a sweep file (relative paths start from its folder).
    pub fn load(path: &Path) -> Result<Self> {
        let text = goalrl_sim::input::read_config(path).map_err(|e| Error::Io {
            file: path.display().to_string(),
            message: format!("{e}; fix: give a sweep TOML file"),
        })?;
        Self::from_toml(&text, &path.display().to_string(), path.parent())
    }

    /// Parses, expands and validates a sweep; every point is compiled. Relative paths are
    /// resolved against `base`.
    pub fn from_toml(text: &str, origin: &str, base: Option<&Path>) -> Result<Self> {
        let spec: SweepSpec = toml::from_str(text).map_err(|e: toml::de::Error| Error::Parse {
            origin: origin.to_string(),
            message: goalrl_sim::input::toml_message(origin, text, &e),
        })?;
        let o = origin;
        if !goalrl::input::is_file_name(&spec.id) {
            return Err(Error::invalid(
                o,
                "id",
                format!("`{}` is not a plain file name (it names the points' tables)", spec.id),
                "use letters, digits, `-`, `_` or `.`, e.g. `id = \"alpha-sweep\"`",
            ));
        }
        let set = flatten(&spec.set, "");
        check_set(o, &spec, &set)?;
        let listed = listed_points(o, &spec, &set)?;
        let grid = grid_axes(o, &spec.grid, &set, &listed)?;
        check_base(o, &spec, &grid, &listed)?;
        let count = point_count(o, &listed, &grid)?;
        let points = expand(&listed, &grid, count);
        let mut axes = listed_axes(o, &listed)?;
        axes.extend(grid);
        let experiments = compile_points(&spec, o, base, &points)?;
        Ok(Sweep {
            spec,
            origin: origin.to_string(),
            axes,
            points,
            experiments,
        })
    }

    /// A hash of everything that determines the sweep's trials under `budget`: each point's id
    /// and each row's fingerprint (which hashes the row's settings, arena and reward, and the
    /// program's version). Shards and distributed workers compare it to make sure they run the
    /// same sweep.
    pub fn fingerprint(&self, budget: &BudgetOverrides) -> u64 {
        let written = serde_json::to_string(budget).expect("budgets serialise");
        let mut s = format!("{}|{written}", self.spec.id);
        for e in &self.experiments {
            s.push_str(&format!("|{}:{}x{}", e.spec.id, e.trials(budget), e.steps(budget)));
            for r in &e.rows {
                s.push_str(&format!(",{}={:016x}", r.name, r.fingerprint));
            }
        }
        hash_str(&s)
    }

    /// Whether `record` is a trial of this sweep: of one of its points' rows, with that row's
    /// settings (fingerprint).
    pub fn owns(&self, record: &TrialRecord) -> bool {
        self.experiments
            .iter()
            .filter(|e| e.spec.id == record.experiment)
            .flat_map(|e| &e.rows)
            .any(|r| r.name == record.row && r.fingerprint == record.fingerprint)
    }

    /// The sweep's section of `results.json`, from the assembled results of its points.
    pub fn info(&self, results: &Results) -> SweepInfo {
        summary_info(self, results)
    }

    /// Adds the sweep's section to `results` (assembled from this sweep's points), and, when the
    /// sweep draws no figures, removes the figure files the points would otherwise list.
    pub fn attach(&self, results: &mut Results) {
        if !self.spec.figures {
            for e in &mut results.experiments {
                e.figures.clear();
            }
        }
        results.sweep = Some(self.info(results));
    }
}

/// Runs the whole sweep (as [`crate::pipeline::run`] runs experiments: on a rayon pool of
/// `params.threads`, resuming from `store`) and adds the sweep's section to the results.
/// Figure data is computed only when the sweep keeps its figures.
pub fn run(
    sweep: &Sweep,
    params: &RunParams,
    store: &dyn TrialStore,
    on_trial: impl Fn(&TrialRecord, bool) + Sync,
) -> Result<RunOutput> {
    let params = RunParams {
        figures: params.figures && sweep.spec.figures,
        ..*params
    };
    let mut out = crate::pipeline::run(&sweep.experiments, &params, store, on_trial)?;
    sweep.attach(&mut out.results);
    Ok(out)
}

/// Runs shard `shard`'s jobs only ([`shard`]), on a rayon pool of `params.threads`, keeping
/// their trials in `store` (and taking those it already holds from it); returns the number of
/// the shard's jobs, resumed ones included.
pub fn run_shard(
    sweep: &Sweep,
    params: &RunParams,
    which: shard::Shard,
    store: &dyn TrialStore,
    on_trial: impl Fn(&TrialRecord, bool) + Sync,
) -> Result<usize> {
    crate::pipeline::check(&sweep.experiments, params)?;
    let pool = crate::pipeline::pool(params.threads)?;
    let all = crate::runner::jobs(&sweep.experiments, &params.budget);
    let costs = crate::runner::costs(&sweep.experiments, &params.budget, &all);
    let mine: Vec<crate::runner::Job> = which.select(&all, &costs).into_iter().map(|(_, j)| j).collect();
    pool.install(|| {
        crate::runner::run_jobs(&sweep.experiments, &params.budget, store, &mine, |r, resumed, _| {
            on_trial(r, resumed)
        })
    })?;
    Ok(mine.len())
}

/// Whether two dotted paths name the same field or one lies inside the other.
fn overlaps(a: &str, b: &str) -> bool {
    a == b || a.starts_with(&format!("{b}.")) || b.starts_with(&format!("{a}."))
}

/// Checks the fields of `[set]` (`set`, flattened): each set once, none reserved, none the sweep
/// overrides or drops.
fn check_set(o: &str, spec: &SweepSpec, set: &[(String, toml::Value)]) -> Result<()> {
    no_twice(o, "set", set)?;
    for (path, _) in set {
        reserved(o, &format!("set.{path}"), path)?;
        let overridden = match path.as_str() {
            "extends" => Some("sets the experiment to start from; fix: write it as `base = \"…\"`, or sweep it in `[grid]`"),
            "figure" if !spec.figures => Some("would be dropped: a sweep draws no figures unless `figures = true`; fix: add `figures = true` at the top"),
            "title" | "sensitivity" | "discussion" | "explain" | "paper_note" => Some(
                "is set by the sweep for each point (the title from the sweep's and the coordinates; points are sensitivity runs without the base's words); fix: remove it",
            ),
            _ => None,
        };
        if let Some(why) = overridden {
            let (problem, fix) = why.split_once("; fix: ").expect("problem; fix");
            return Err(Error::invalid(o, format!("set.{path}"), problem, fix));
        }
    }
    Ok(())
}

/// The listed points (`[[point]]`), flattened and checked: each field set once, none reserved,
/// none also in `[set]`.
fn listed_points(o: &str, spec: &SweepSpec, set: &[(String, toml::Value)]) -> Result<Vec<Vec<(String, toml::Value)>>> {
    let listed: Vec<Vec<(String, toml::Value)>> = spec.points.iter().map(|p| flatten(p, "")).collect();
    for (i, p) in listed.iter().enumerate() {
        let table = format!("point[{i}]");
        no_twice(o, &table, p)?;
        for (path, _) in p {
            reserved(o, &format!("{table}.{path}"), path)?;
            clash(o, &format!("{table}.{path}"), path, set, "[set]")?;
        }
    }
    Ok(listed)
}

/// Without `base`, every point must say what it extends (in `[grid]`, or in each listed point).
fn check_base(o: &str, spec: &SweepSpec, grid: &[Axis], listed: &[Vec<(String, toml::Value)>]) -> Result<()> {
    if spec.base.is_none() && !grid.iter().any(|a| a.field == "extends") {
        let without = if listed.is_empty() {
            Some("the sweep sets no `extends` in `[grid]` or `[[point]]`".to_string())
        } else {
            listed
                .iter()
                .position(|p| !p.iter().any(|(k, _)| k == "extends"))
                .map(|i| format!("point[{i}] sets no `extends`"))
        };
        if let Some(which) = without {
            return Err(Error::invalid(
                o,
                "base",
                format!("is missing, and {which}"),
                "name the experiment to start from: `base = \"table1-maintenance\"` (a built-in id or a file)",
            ));
        }
    }
    Ok(())
}

/// The number of points (the listed ones, or one, times every grid axis's values), at most
/// [`MAX_POINTS`].
fn point_count(o: &str, listed: &[Vec<(String, toml::Value)>], grid: &[Axis]) -> Result<usize> {
    let n_listed = listed.len().max(1);
    let count = grid
        .iter()
        .try_fold(n_listed, |n, a| n.checked_mul(a.values.len()))
        .filter(|&n| n <= MAX_POINTS);
    count.ok_or_else(|| {
        Error::invalid(
            o,
            "grid",
            format!("has more than {MAX_POINTS} points"),
            "sweep fewer values, or split the sweep into several files",
        )
    })
}

/// The listed points' fields as axes, in order of first appearance, each with its distinct
/// values in order; every field must make a chart's file name.
fn listed_axes(o: &str, listed: &[Vec<(String, toml::Value)>]) -> Result<Vec<Axis>> {
    let mut axes: Vec<Axis> = Vec::new();
    for (i, p) in listed.iter().enumerate() {
        for (k, v) in p {
            chart_name(o, &format!("point[{i}].{k}"), k)?;
            match axes.iter_mut().find(|a| a.field == *k) {
                Some(a) if !a.values.contains(v) => a.values.push(v.clone()),
                Some(_) => {}
                None => axes.push(Axis {
                    field: k.clone(),
                    values: vec![v.clone()],
                }),
            }
        }
    }
    Ok(axes)
}

/// Compiles every point's experiment, refusing a sweep of more than [`MAX_SWEEP_ROWS`] rows in
/// all (counted as they are compiled).
fn compile_points(spec: &SweepSpec, o: &str, base: Option<&Path>, points: &[Point]) -> Result<Vec<Experiment>> {
    let mut rows = 0;
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let e = compile_point(spec, o, base, i, p)?;
            rows += e.rows.len();
            if rows > MAX_SWEEP_ROWS {
                return Err(Error::invalid(
                    o,
                    "grid",
                    format!(
                        "makes more than {MAX_SWEEP_ROWS} rows in all (point {i} of {} reaches it), which are \
                         compiled and held in memory before any work",
                        points.len()
                    ),
                    "sweep fewer values or rows (`only = [...]` in `[set]`), or split the sweep into several files",
                ));
            }
            Ok(e)
        })
        .collect::<Result<Vec<_>>>()
}

/// Refuses a table (`[set]`, a `[[point]]`, `[grid]`) that names a field twice (a dotted key and
/// a sub-table for the same field, or a field and one inside it).
fn no_twice(origin: &str, table: &str, fields: &[(String, toml::Value)]) -> Result<()> {
    for (i, (a, _)) in fields.iter().enumerate() {
        if let Some((b, _)) = fields[..i].iter().find(|(b, _)| overlaps(a, b)) {
            return Err(Error::invalid(
                origin,
                format!("{table}.{a}"),
                format!("and `{b}` name the same field"),
                "give each field once (a dotted key and a sub-table are the same field)",
            ));
        }
    }
    Ok(())
}

/// Refuses `field` (at `path`) when `others` (of `where_`) also set it: which one would win
/// would be a silent choice.
fn clash(origin: &str, field: &str, path: &str, others: &[(String, toml::Value)], where_: &str) -> Result<()> {
    if let Some((b, _)) = others.iter().find(|(b, _)| overlaps(path, b)) {
        return Err(Error::invalid(
            origin,
            field,
            format!("is also set by `{b}` in {where_}"),
            "set a field in one place: `[set]` for every point, `[grid]` or `[[point]]` to sweep it",
        ));
    }
    Ok(())
}

/// The grid's axes, in the order of their paths, each a non-empty list of values, none set
/// elsewhere in the file.
/// A swept field names its chart, `figures/sweep/<field>.svg`: it must be a plain file name (a
/// dotted path of an experiment's fields is one), checked before any work.
fn chart_name(origin: &str, field: &str, path: &str) -> Result<()> {
    if goalrl_sim::input::check_id(path).is_ok() && goalrl::input::is_file_name(path) {
        return Ok(());
    }
    Err(Error::invalid(
        origin,
        field,
        format!("`{path}` is not a field of an experiment (a swept field names its chart, figures/sweep/<field>.svg)"),
        "sweep a field by its dotted name, e.g. `learner.alpha = [0.1, 0.5]`",
    ))
}

fn grid_axes(
    origin: &str,
    grid: &toml::Table,
    set: &[(String, toml::Value)],
    listed: &[Vec<(String, toml::Value)>],
) -> Result<Vec<Axis>> {
    let mut fields = flatten(grid, "");
    // Sorted by the whole path, so that `"learner.alpha"` (one quoted key) and `learner.alpha`
    // (a sub-table) take the same place.
    fields.sort_by(|a, b| a.0.cmp(&b.0));
    no_twice(origin, "grid", &fields)?;
    let mut axes = Vec::new();
    for (path, v) in fields {
        let field = format!("grid.{path}");
        chart_name(origin, &field, &path)?;
        reserved(origin, &field, &path)?;
        clash(origin, &field, &path, set, "[set]")?;
        for (i, p) in listed.iter().enumerate() {
            clash(origin, &field, &path, p, &format!("point[{i}]"))?;
        }
        let values = match v {
            toml::Value::Array(a) if !a.is_empty() => a,
            toml::Value::Array(_) => {
                return Err(Error::invalid(
                    origin,
                    field,
                    "has no values",
                    "give at least one value, or remove the line",
                ))
            }
            other => {
                return Err(Error::invalid(
                    origin,
                    field,
                    format!("is {other}, not a list of values"),
                    format!("write `{path} = [{other}]`, or set it in `[set]`"),
                ))
            }
        };
        axes.push(Axis { field: path, values });
    }
    Ok(axes)
}

/// A value as the text a point's seeds derive from: written by this crate, not by the `toml`
/// crate, so that a new `toml` cannot change any sweep's trials. Floats as Rust's shortest
/// round-trip form (`0.1`, `1e-5`, `1.0`), strings quoted with `\` and `"` escaped, arrays as
/// `[a, b]`, tables as `{ k = v, … }` in key order.
fn canonical(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\"")),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        toml::Value::Array(a) => format!("[{}]", a.iter().map(canonical).collect::<Vec<_>>().join(", ")),
        toml::Value::Table(t) => {
            let kv: Vec<String> = t.iter().map(|(k, v)| format!("{k} = {}", canonical(v))).collect();
            format!("{{ {} }}", kv.join(", "))
        }
    }
}

/// Refuses a field the sweep sets itself.
fn reserved(origin: &str, field: &str, path: &str) -> Result<()> {
    if RESERVED.contains(&path) {
        return Err(Error::invalid(
            origin,
            field,
            "is set by the sweep for each point",
            "remove it: points are named `<sweep id>-<n>` and their seeds follow `seeds = \"per-point\" | \"base\"`",
        ));
    }
    Ok(())
}

/// `(dotted path, value)` of every leaf of `t` (a table value is a path, anything else a
/// leaf), in path order.
fn flatten(t: &toml::Table, prefix: &str) -> Vec<(String, toml::Value)> {
    let mut out = Vec::new();
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(sub) if !sub.is_empty() => out.extend(flatten(sub, &path)),
            _ => out.push((path, v.clone())),
        }
    }
    out
}

/// Every listed point (or one empty point) combined with every grid combination, the last axis
/// varying fastest.
fn expand(listed: &[Vec<(String, toml::Value)>], grid: &[Axis], count: usize) -> Vec<Point> {
    let empty = [Vec::new()];
    let listed = if listed.is_empty() { &empty[..] } else { listed };
    let mut points = Vec::with_capacity(count);
    for l in listed {
        let mut idx = vec![0usize; grid.len()];
        'combos: loop {
            let mut coords = l.clone();
            coords.extend(
                grid.iter()
                    .zip(&idx)
                    .map(|(a, &i)| (a.field.clone(), a.values[i].clone())),
            );
            points.push(Point { coords });
            // The odometer: the last axis turns fastest.
            let mut d = grid.len();
            loop {
                if d == 0 {
                    break 'combos;
                }
                d -= 1;
                idx[d] += 1;
                if idx[d] < grid[d].values.len() {
                    continue 'combos;
                }
                idx[d] = 0;
            }
        }
    }
    points
}

/// Sets `value` at the dotted `path` of `t`, creating tables on the way (and replacing a
/// non-table in the way).
fn set_path(t: &mut toml::Table, path: &str, value: toml::Value) {
    match path.split_once('.') {
        None => {
            t.insert(path.to_string(), value);
        }
        Some((head, rest)) => {
            let entry = t
                .entry(head.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if !entry.is_table() {
                *entry = toml::Value::Table(toml::Table::new());
            }
            if let toml::Value::Table(sub) = entry {
                set_path(sub, rest, value);
            }
        }
    }
}

/// Point `i` as an experiment: `extends` the base (or its own), `[set]`, its coordinates; then
/// its id, seeds, title, and (without `figures`) no figures.
fn compile_point(spec: &SweepSpec, origin: &str, base: Option<&Path>, i: usize, p: &Point) -> Result<Experiment> {
    let mut table = toml::Table::new();
    for (k, v) in flatten(&spec.set, "") {
        set_path(&mut table, &k, v);
    }
    if let Some(b) = &spec.base {
        table.insert("extends".into(), toml::Value::String(b.clone()));
    }
    for (k, v) in &p.coords {
        set_path(&mut table, k, v.clone());
    }
    let coords = p.describe();
    let point_origin = format!("{origin} (point {}: {coords})", i + 1);
    let id = format!("{}-{}", spec.id, i + 1);
    let title = if spec.title.is_empty() {
        spec.id.clone()
    } else {
        spec.title.clone()
    };
    Experiment::from_table(table, &point_origin, base, |t| {
        let parent = |k: &str| t.get(k).and_then(|v| v.as_str()).map(str::to_string);
        let seeds_from = match spec.seeds {
            SeedMode::PerPoint => format!("{}/{coords}", spec.id),
            SeedMode::Base => parent("seeds_from").or_else(|| parent("id")).unwrap_or_default(),
        };
        t.insert("id".into(), id.into());
        t.insert("seeds_from".into(), seeds_from.into());
        t.insert("title".into(), format!("{title}: {coords}").into());
        t.insert("sensitivity".into(), true.into());
        // The base's words describe the base, not this point.
        for k in ["discussion", "explain", "paper_note"] {
            t.remove(k);
        }
        if !spec.figures {
            t.remove("figure");
        }
        Ok(())
    })
}

/// A swept value as JSON (`null` if it has none).
fn json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// The sweep's section of `results.json` for `results`, the results of `sweep`'s points.
fn summary_info(sweep: &Sweep, results: &Results) -> SweepInfo {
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

// The tests of this module: tests/integration/sweep.rs.
