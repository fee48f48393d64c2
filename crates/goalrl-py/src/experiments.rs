//! Experiments from Python: every use of the core's experiment, runner and results modules is in
//! this file, so that the bindings follow those modules wherever they live.
//!
//! `run` does what `goalrl run` does up to `results.json` — load and validate every experiment,
//! check the budgets and that outputs do not clash, run every trial (in a rayon pool of the
//! given size, without the GIL), assemble the results — and returns that file's JSON text. The
//! same configuration and seed give the same text as the command line, whatever the thread
//! count. Nothing is written: no journal, tables, figures or report.

use pyo3::prelude::*;
use std::path::Path;

use goalrl::experiment::{Budget, Experiment};
use goalrl::results::assemble;
use goalrl::runner::{run_all, NoStore};

use crate::errors::{config, OrPy};

/// `--quick`'s budget (the command line's): 2 trials × 2,000 steps, long runs of 4,000.
const QUICK: Budget = Budget {
    trials: Some(2),
    steps: Some(2_000),
    long_steps: Some(4_000),
};

/// Runs experiments and returns `results.json`'s text. Each source is `("path", path)` (a file
/// or a built-in id), `("toml", text)` or `("json", text)` (a dict from Python: the fields of an
/// experiment file), relative paths in the latter two starting from `base`.
#[pyfunction]
#[pyo3(signature = (sources, trials=None, steps=None, quick=false, threads=None, base=None))]
pub fn run(
    py: Python<'_>,
    sources: Vec<(String, String)>,
    trials: Option<u32>,
    steps: Option<u64>,
    quick: bool,
    threads: Option<usize>,
    base: Option<String>,
) -> PyResult<String> {
    if sources.is_empty() {
        return Err(config(
            "config: no experiment given; fix: give a file, a built-in id or a dict",
        ));
    }
    let mut exps = Vec::new();
    for (i, (kind, value)) in sources.iter().enumerate() {
        exps.push(match kind.as_str() {
            "path" => Experiment::load(value).py()?,
            "json" => {
                let origin = if sources.len() == 1 {
                    "<dict>".to_string()
                } else {
                    format!("<dict {i}>")
                };
                let v: toml::Value = serde_json::from_str(value)
                    .map_err(|e| config(format!("{origin}: cannot be written as an experiment file: {e}")))?;
                let text = toml::to_string(&v)
                    .map_err(|e| config(format!("{origin}: cannot be written as an experiment file (TOML has no null; leave such keys out): {e}")))?;
                Experiment::from_toml(&text, &origin, base.as_deref().map(Path::new)).py()?
            }
            _ => {
                let origin = if sources.len() == 1 {
                    "<dict>".to_string()
                } else {
                    format!("<dict {i}>")
                };
                Experiment::from_toml(value, &origin, base.as_deref().map(Path::new)).py()?
            }
        });
    }
    let mut budget = if quick { QUICK } else { Budget::default() };
    if trials.is_some() {
        budget.trials = trials;
    }
    if steps.is_some() {
        budget.steps = steps;
    }
    for e in &exps {
        goalrl::validate::limits::budget(e, &budget).py()?;
    }
    goalrl::outputs::check(&exps).py()?;
    // As the command line's --threads: the work is CPU-bound, more threads than cores only cost
    // memory.
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    match threads {
        Some(0) => {
            return Err(config(
                "threads: is 0; fix: omit it for one thread per core, or give at least 1",
            ));
        }
        Some(n) if n > 8 * cores => {
            return Err(config(format!(
                "threads: {n} is more than 8 per core ({cores} cores); results do not depend on the thread count; fix: omit it, or give at most {}",
                8 * cores
            )));
        }
        _ => {}
    }
    let results = py.detach(|| -> goalrl::Result<String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .build()
            .map_err(|e| goalrl::Error::flag("threads", e.to_string(), "give fewer threads"))?;
        let runs = pool.install(|| run_all(&exps, &budget, &NoStore, |_, _, _| {}))?;
        let results = pool.install(|| assemble(&exps, &runs, &budget, quick));
        Ok(serde_json::to_string_pretty(&results).expect("results serialise") + "\n")
    });
    results.py()
}

/// The built-in experiment ids.
#[pyfunction]
pub fn builtin_experiments() -> PyResult<Vec<String>> {
    Ok(Experiment::builtin().py()?.into_iter().map(|e| e.spec.id).collect())
}
