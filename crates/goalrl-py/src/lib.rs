//! The `goalrl` Python package's native module, `goalrl._goalrl`.
//!
//! The module is small and typed: each class holds a core-library object (an environment, a
//! reward, a SART clustering) and exchanges numpy arrays; configuration crosses as dicts read
//! straight into the core's own serde types (module `convert`), so a Python dict means what the
//! TOML files mean, and results come back as dicts and lists. The Gymnasium
//! classes, the wrapper and the friendly constructors are Python (`python/goalrl/`), over this
//! module. Long Rust work (batches, vector steps, SART, experiments, goal generation, rendering)
//! releases the GIL. Errors become the package's exception classes (module `errors`).
//!
//! Experiment code is used in the modules `experiments` and `sweeps` only.

use pyo3::prelude::*;

mod convert;
mod env;
mod errors;
mod experiments;
mod goals;
mod rewards;
mod sart;
mod sweeps;

#[pymodule]
fn _goalrl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<env::EpuckCore>()?;
    m.add_class::<env::VecCore>()?;
    m.add_class::<rewards::Reward>()?;
    m.add_class::<rewards::MetricsAccumulator_>()?;
    m.add_class::<sart::SartCore>()?;
    m.add_function(wrap_pyfunction!(rewards::metrics, m)?)?;
    m.add_function(wrap_pyfunction!(rewards::summary, m)?)?;
    m.add_function(wrap_pyfunction!(rewards::state_space, m)?)?;
    m.add_function(wrap_pyfunction!(goals::load_catalog, m)?)?;
    m.add_function(wrap_pyfunction!(goals::generate_goals, m)?)?;
    m.add_function(wrap_pyfunction!(experiments::run, m)?)?;
    m.add_function(wrap_pyfunction!(experiments::builtin_experiments, m)?)?;
    m.add_class::<sweeps::SweepPlan>()?;
    m.add_function(wrap_pyfunction!(sweeps::run_sweep_batch, m)?)?;
    m.add_function(wrap_pyfunction!(sweeps::build_id, m)?)?;
    m.add_class::<sweeps::FileLock>()?;
    m.add_function(wrap_pyfunction!(sweeps::lock_file, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
