//! Experiments from Python: the bindings of `goalrl-repro` (experiments and the pipeline) are
//! all in this file.
//!
//! `run` does what `goalrl run` does up to `results.json` — load and validate every experiment,
//! then the library's pipeline ([`goalrl_repro::pipeline::run`]: budgets and output clashes
//! checked, every trial run in a rayon pool of the given size without the GIL, results
//! assembled) — and returns that file's content, as Python objects and as its text. The
//! same configuration and seed give the same text as the command line, whatever the thread
//! count. Without `out` nothing is written. With `out`, the run goes into that folder exactly as
//! `goalrl run --out` does it, through the same output library ([`goalrl_report::run_into`]):
//! the folder locked, the journal resumed, and results.json, tables, figures and both reports
//! written.

use pyo3::prelude::*;
use pyo3::types::PyString;
use std::path::Path;

use goalrl_repro::experiment::{BudgetOverrides, Experiment};
use goalrl_repro::pipeline::{self, RunParams};
use goalrl_repro::runner::NoStore;

use crate::convert::{to_py, toml_text};
use crate::errors::{config, OrPy};

/// Runs experiments and returns `(results, text)`: `results.json` as dicts and lists, and its
/// text byte for byte. Each source is a path (a file or a built-in id) or a dict (the fields of
/// an experiment file), relative paths in a dict starting from `base`.
///
/// With `out`, the run is written into that folder as the command line writes it (`force`
/// replaces another configuration's results there; `command` is what the report's run details
/// show as the call).
#[pyfunction]
#[pyo3(signature = (sources, trials=None, steps=None, quick=false, threads=None, base=None, out=None, force=false, command=None))]
#[allow(clippy::too_many_arguments)]
pub fn run<'py>(
    py: Python<'py>,
    sources: Vec<Bound<'py, PyAny>>,
    trials: Option<u32>,
    steps: Option<u64>,
    quick: bool,
    threads: Option<usize>,
    base: Option<String>,
    out: Option<String>,
    force: bool,
    command: Option<String>,
) -> PyResult<(Bound<'py, PyAny>, String)> {
    if sources.is_empty() {
        return Err(config(
            "config: no experiment given; fix: give a file, a built-in id or a dict",
        ));
    }
    let mut exps = Vec::new();
    for (i, source) in sources.iter().enumerate() {
        exps.push(match source.cast::<PyString>() {
            Ok(path) => Experiment::load(&path.to_cow()?).py()?,
            Err(_) => {
                let origin = if sources.len() == 1 {
                    "<dict>".to_string()
                } else {
                    format!("<dict {i}>")
                };
                let text = toml_text(&origin, source)?;
                Experiment::from_toml(&text, &origin, base.as_deref().map(Path::new)).py()?
            }
        });
    }
    let budget = budget(trials, steps, quick);
    if let Some(out) = out {
        check_threads(threads)?;
        let opts = goalrl_report::RunOptions {
            out: out.into(),
            budget,
            quick,
            threads,
            force,
            command: command.unwrap_or_else(|| "goalrl.run(...)".into()),
            journal_only: false,
        };
        let done = py
            .detach(|| goalrl_report::run_into(&exps, None, &opts, &goalrl_report::Quiet, |_| Ok(())))
            .py()?;
        let results = &done.output.results;
        let text = serde_json::to_string_pretty(results).expect("results serialise") + "\n";
        return Ok((to_py(py, results)?, text));
    }
    let params = RunParams {
        budget,
        quick,
        threads,
        figures: false,
    };
    pipeline::check(&exps, &params).py()?;
    check_threads(threads)?;
    let results = py.detach(|| pipeline::run(&exps, &params, &NoStore, |_, _| {})).py()?;
    let text = serde_json::to_string_pretty(&results.results).expect("results serialise") + "\n";
    Ok((to_py(py, &results.results)?, text))
}

/// The budget overrides of `trials`, `steps` and `quick`, as the command line's flags.
pub(crate) fn budget(trials: Option<u32>, steps: Option<u64>, quick: bool) -> BudgetOverrides {
    let mut budget = if quick {
        BudgetOverrides::QUICK
    } else {
        BudgetOverrides::default()
    };
    if trials.is_some() {
        budget.trials = trials;
    }
    if steps.is_some() {
        budget.steps = steps;
    }
    budget
}

/// As the command line's --threads: the work is CPU-bound, more threads than cores only cost
/// memory.
pub(crate) fn check_threads(threads: Option<usize>) -> PyResult<()> {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    match threads {
        Some(0) => Err(config(
            "threads: is 0; fix: omit it for one thread per core, or give at least 1",
        )),
        Some(n) if n > 8 * cores => Err(config(format!(
            "threads: {n} is more than 8 per core ({cores} cores); results do not depend on the thread count; fix: omit it, or give at most {}",
            8 * cores
        ))),
        _ => Ok(()),
    }
}

/// The built-in experiment ids.
#[pyfunction]
pub fn builtin_experiments() -> PyResult<Vec<String>> {
    Ok(Experiment::builtin().py()?.into_iter().map(|e| e.spec.id).collect())
}
