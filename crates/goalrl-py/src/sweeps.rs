//! Sweeps from Python: the bindings of `goalrl_repro::sweep`, for `goalrl.sweep(...)` and the
//! Ray backend (`goalrl/sweeps.py`).
//!
//! [`SweepPlan`] is the driver's side: the compiled sweep, its budget and its journal; it lists
//! the pending jobs, takes finished batches back (checked: `goalrl_repro::sweep::remote::accept`)
//! and assembles `results.json` from the journal. [`run_sweep_batch`] is a worker's side: it
//! compiles the sweep from the text the driver sent (kept for the next batch of the same sweep),
//! refuses to run if its fingerprint differs from the driver's, and runs the batch's jobs on the
//! calling thread, without the GIL, returning journal lines. One Rust thread per task, so that
//! Ray's scheduler, not rayon, decides how many cores work.

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use goalrl::rng::hash_str;
use goalrl_repro::experiment::BudgetOverrides;
use goalrl_repro::journal::Journal;
use goalrl_repro::pipeline::RunParams;
use goalrl_repro::runner::{jobs, NoStore, TrialStore};
use goalrl_repro::sweep::{remote, Sweep};

use crate::convert::toml_text;
use crate::errors::{config, raise, OrPy};
use crate::experiments::{budget, check_threads};

/// What a worker needs to compile the driver's sweep: its text, origin (for messages) and the
/// absolute folder its relative paths start from.
struct Source {
    text: String,
    origin: String,
    base: PathBuf,
}

/// A sweep file's path (`str`) or a dict of its fields (relative paths from `base`).
fn source(spec: &Bound<'_, PyAny>, base: Option<&str>) -> PyResult<Source> {
    let absolute = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    match spec.cast::<PyString>() {
        Ok(value) => {
            let value = value.to_cow()?;
            let value: &str = &value;
            let path = Path::new(value);
            let text = goalrl_sim::input::read_config(path)
                .map_err(|e| raise("FileError", format!("{value}: {e}; fix: give a sweep TOML file")))?;
            let dir = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            Ok(Source {
                text,
                origin: value.to_string(),
                base: absolute(dir),
            })
        }
        Err(_) => Ok(Source {
            text: toml_text("<dict>", spec)?,
            origin: "<dict>".to_string(),
            base: absolute(Path::new(base.unwrap_or("."))),
        }),
    }
}

fn compile(s: &Source) -> PyResult<Sweep> {
    Sweep::from_toml(&s.text, &s.origin, Some(&s.base)).py()
}

/// `SweepPlan.worker_args()`: the sweep's text, origin and base folder, the budget, the
/// fingerprint and the build id.
type WorkerArgs = (String, String, String, Option<u32>, Option<u64>, bool, String, String);

/// This build's id (`goalrl_repro::BUILD_ID`): builds with the same id compute the same trials.
#[pyfunction]
pub fn build_id() -> &'static str {
    goalrl_repro::BUILD_ID
}

/// The driver's side of a sweep (see the module docs).
#[pyclass(module = "goalrl._goalrl")]
pub struct SweepPlan {
    sweep: Arc<Sweep>,
    source: Source,
    budget: BudgetOverrides,
    quick: bool,
    journal: Option<Journal>,
}

#[pymethods]
impl SweepPlan {
    /// Compiles (validates) the sweep and opens its journal (`journal`: a file, created when
    /// missing; `None`: none, so nothing is resumed or kept).
    #[new]
    #[pyo3(signature = (spec, base=None, trials=None, steps=None, quick=false, journal=None))]
    fn new(
        py: Python<'_>,
        spec: &Bound<'_, PyAny>,
        base: Option<String>,
        trials: Option<u32>,
        steps: Option<u64>,
        quick: bool,
        journal: Option<String>,
    ) -> PyResult<Self> {
        let source = source(spec, base.as_deref())?;
        let sweep = py.detach(|| compile(&source))?;
        let budget = budget(trials, steps, quick);
        let params = RunParams {
            budget,
            quick,
            threads: None,
            figures: false,
        };
        goalrl_repro::pipeline::check(&sweep.experiments, &params).py()?;
        let journal = journal.map(|p| Journal::open(Path::new(&p))).transpose().py()?;
        Ok(SweepPlan {
            sweep: Arc::new(sweep),
            source,
            budget,
            quick,
            journal,
        })
    }

    /// The sweep's id.
    #[getter]
    fn id(&self) -> String {
        self.sweep.spec.id.clone()
    }

    /// Number of points.
    #[getter]
    fn points(&self) -> usize {
        self.sweep.points.len()
    }

    /// Number of jobs (rows' chains of trials, and long runs).
    #[getter]
    fn jobs(&self) -> usize {
        jobs(&self.sweep.experiments, &self.budget).len()
    }

    /// The fingerprint of the sweep's trials under the budget, in hex.
    #[getter]
    fn fingerprint(&self) -> String {
        format!("{:016x}", self.sweep.fingerprint(&self.budget))
    }

    /// Indices of the jobs the journal lacks a trial of (all of them without a journal).
    fn pending(&self) -> Vec<usize> {
        let store: &dyn TrialStore = match &self.journal {
            Some(j) => j,
            None => &NoStore,
        };
        remote::pending(&self.sweep, &self.budget, store)
    }

    /// What `run_sweep_batch` needs besides the jobs: `(text, origin, base, trials, steps,
    /// quick, fingerprint, build)`.
    fn worker_args(&self) -> WorkerArgs {
        (
            self.source.text.clone(),
            self.source.origin.clone(),
            self.source.base.display().to_string(),
            self.budget.trials,
            self.budget.steps,
            self.quick,
            self.fingerprint(),
            goalrl_repro::BUILD_ID.to_string(),
        )
    }

    /// Takes a batch's journal lines into the journal; returns `(new, repeated)` trials.
    fn accept(&self, py: Python<'_>, lines: &[u8]) -> PyResult<(usize, usize)> {
        let journal = self
            .journal
            .as_ref()
            .ok_or_else(|| config("accept: this plan has no journal; fix: give journal=PATH"))?;
        let sweep = self.sweep.clone();
        let a = py.detach(|| remote::accept(&sweep, journal, lines)).py()?;
        Ok((a.new, a.repeated))
    }

    /// `results.json` as `(dicts, text)`: the trials from the journal, the rest run here on `threads`
    /// threads, unless `compute` is false, when a missing trial is an error.
    #[pyo3(signature = (threads=None, compute=true))]
    fn finish<'py>(
        &self,
        py: Python<'py>,
        threads: Option<usize>,
        compute: bool,
    ) -> PyResult<(Bound<'py, PyAny>, String)> {
        check_threads(threads)?;
        let left = self.pending();
        if !compute && !left.is_empty() {
            return Err(raise(
                "GoalrlError",
                format!(
                    "{} of {} jobs still lack trials in the journal; fix: run the sweep again (it resumes)",
                    left.len(),
                    self.jobs()
                ),
            ));
        }
        let params = RunParams {
            budget: self.budget,
            quick: self.quick,
            threads,
            figures: false,
        };
        let sweep = self.sweep.clone();
        let store: &dyn TrialStore = match &self.journal {
            Some(j) => j,
            None => &NoStore,
        };
        let out = py
            .detach(|| goalrl_repro::sweep::run(&sweep, &params, store, |_, _| {}))
            .py()?;
        let text = serde_json::to_string_pretty(&out.results).expect("results serialise") + "\n";
        Ok((crate::convert::to_py(py, &out.results)?, text))
    }
}

/// The sweep a worker compiled last, by the hash of its source: the next batch of the same
/// sweep reuses it.
static COMPILED: Mutex<Option<(u64, Arc<Sweep>)>> = Mutex::new(None);

/// A worker's side: runs jobs `jobs` of the sweep `(text, origin, base)` under the budget, on
/// this thread without the GIL, after checking that this build is the driver's (`build`) and
/// that the sweep compiles to the driver's fingerprint here (the same files); returns the
/// trials as journal lines.
#[pyfunction]
#[pyo3(signature = (text, origin, base, trials, steps, quick, fingerprint, build, jobs))]
#[allow(clippy::too_many_arguments)]
pub fn run_sweep_batch<'py>(
    py: Python<'py>,
    text: String,
    origin: String,
    base: String,
    trials: Option<u32>,
    steps: Option<u64>,
    quick: bool,
    fingerprint: String,
    build: String,
    jobs: Vec<usize>,
) -> PyResult<Bound<'py, PyBytes>> {
    if build != goalrl_repro::BUILD_ID {
        return Err(config(format!(
            "this worker's goalrl is build {}, the driver's build {build}: they may compute other trials; fix: install \
             the same goalrl wheel on every node as on the driver",
            goalrl_repro::BUILD_ID
        )));
    }
    let key = hash_str(&format!("{text}\u{0}{origin}\u{0}{base}"));
    let budget = budget(trials, steps, quick);
    let source = Source {
        text,
        origin,
        base: PathBuf::from(base),
    };
    let lines = py.detach(|| -> PyResult<Vec<u8>> {
        let cached = COMPILED.lock().expect("cache lock").clone();
        let sweep = match cached {
            Some((k, s)) if k == key => s,
            _ => {
                let s = Arc::new(compile(&source)?);
                *COMPILED.lock().expect("cache lock") = Some((key, s.clone()));
                s
            }
        };
        let here = format!("{:016x}", sweep.fingerprint(&budget));
        if here != fingerprint {
            return Err(raise(
                "ConfigError",
                format!(
                    "this worker's sweep has fingerprint {here}, the driver's {fingerprint}: its files (under {}) or its goalrl \
                     build differ; fix: give every node the same files and the same goalrl wheel",
                    source.base.display()
                ),
            ));
        }
        remote::run_batch(&sweep, &budget, &jobs).py()
    })?;
    Ok(PyBytes::new(py, &lines))
}

/// A held lock file ([`lock_file`]); the lock goes with `release()` or when the object does.
#[pyclass(module = "goalrl._goalrl")]
pub struct FileLock {
    file: Option<std::fs::File>,
}

#[pymethods]
impl FileLock {
    /// Releases the lock (the file stays: removing a lock file that others may have opened
    /// would let two processes hold "the" lock).
    fn release(&mut self) {
        self.file = None;
    }
}

/// Takes the exclusive advisory lock on `path` (created when missing), the lock `goalrl sweep`
/// and `goalrl run` take (the output library's [`goalrl_report::outdir::try_lock_file`]:
/// `flock` on Unix, `LockFileEx` on Windows): the held lock, or `None` at once when another
/// process holds it. An OS failure raises `OSError`.
#[pyfunction]
pub fn lock_file(path: &str) -> PyResult<Option<FileLock>> {
    match goalrl_report::outdir::try_lock_file(std::path::Path::new(path)) {
        Ok(file) => Ok(file.map(|f| FileLock { file: Some(f) })),
        Err(e) => Err(pyo3::exceptions::PyOSError::new_err(e.to_string())),
    }
}
