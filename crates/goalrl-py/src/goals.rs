//! Goal catalogs and goal generation (`goalrl::learn::goal`, `goalrl::goals::generate`) from Python: catalogs
//! cross as dicts of the core's `Catalog` (the same fields as the TOML files).

use pyo3::prelude::*;

use goalrl::goals::generate::{generate, GenerateParams};
use goalrl::learn::goal::Catalog;

use crate::convert::{from_py, to_py};
use crate::errors::OrPy;

/// A built-in catalog (`paper-table1`, …) or a catalog file, as a dict; with its state space
/// resolved (a dict of a `StateSpace`).
#[pyfunction]
pub fn load_catalog<'py>(py: Python<'py>, name_or_path: &str) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let c = Catalog::load(name_or_path).py()?;
    Ok((to_py(py, &c)?, to_py(py, &c.state_space())?))
}

/// Goal generation: random-policy experience in `arena`, clustered with SART into state goals
/// and event goals, screened and described. `params` is a dict of `GenerateParams`; returns
/// the two catalogs as dicts.
#[pyfunction]
#[pyo3(signature = (arena, space, actions, params, motor=None))]
pub fn generate_goals<'py>(
    py: Python<'py>,
    arena: &str,
    space: &Bound<'py, PyAny>,
    actions: &Bound<'py, PyAny>,
    params: &Bound<'py, PyAny>,
    motor: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let p: GenerateParams = from_py("generation parameters", params)?;
    let ep = crate::env::robot(None, motor)?;
    let limit = goalrl::input::MAX_GENERATE_STEPS;
    if p.steps > limit || p.steps == 0 {
        return Err(crate::errors::config(format!(
            "steps: is {}; fix: give 1 to {limit} steps",
            p.steps
        )));
    }
    let sim = goalrl_sim::Simulator::new(goalrl_sim::Arena::load(arena, ep.body_radius).py()?, ep).py()?;
    let space = crate::rewards::space_from(space)?;
    let actions = crate::env::actions_from(actions)?;
    let (states, events) = py.detach(|| generate(&sim, &space, actions, &p)).py()?;
    Ok((to_py(py, &states)?, to_py(py, &events)?))
}
