//! Goal catalogs and goal generation (`goalrl::goal`, `goalrl::generate`) from Python: catalogs
//! cross as JSON of the core's `Catalog` (the same fields as the TOML files).

use pyo3::prelude::*;

use goalrl::generate::{generate, GenerateParams};
use goalrl::goal::Catalog;

use crate::errors::{json, OrPy};

/// A built-in catalog (`paper-table1`, …) or a catalog file, as JSON; with its state space
/// resolved (JSON of a `StateSpace`).
#[pyfunction]
pub fn load_catalog(name_or_path: &str) -> PyResult<(String, String)> {
    let c = Catalog::load(name_or_path).py()?;
    Ok((
        serde_json::to_string(&c).expect("catalogs serialise"),
        serde_json::to_string(&c.state_space()).expect("spaces serialise"),
    ))
}

/// Goal generation: random-policy experience in `arena`, clustered with SART into state goals
/// and event goals, screened and described. `params` is the JSON of `GenerateParams`; returns
/// the two catalogs as JSON.
#[pyfunction]
#[pyo3(signature = (arena, space, actions, params, motor=None))]
pub fn generate_goals(
    py: Python<'_>,
    arena: &str,
    space: &str,
    actions: &str,
    params: &str,
    motor: Option<&str>,
) -> PyResult<(String, String)> {
    let p: GenerateParams = json("generation parameters", params)?;
    let mut ep = goalrl_sim::EpuckParams::default();
    if let Some(m) = motor {
        ep.motor.model = json("motor", m)?;
    }
    let limit = goalrl::input::MAX_GENERATE_STEPS;
    if p.steps > limit || p.steps == 0 {
        return Err(crate::errors::config(format!(
            "steps: is {}; fix: give 1 to {limit} steps",
            p.steps
        )));
    }
    let sim = goalrl_sim::Simulator::new(goalrl_sim::Arena::load(arena, ep.body_radius).py()?, ep).py()?;
    let space = crate::rewards::space_from(space)?;
    let actions = if actions.trim_start().starts_with('{') {
        json("actions", actions)?
    } else {
        goalrl::env::ActionSet::preset(actions).py()?
    };
    let (states, events) = py.detach(|| generate(&sim, &space, actions, &p)).py()?;
    Ok((
        serde_json::to_string(&states).expect("catalogs serialise"),
        serde_json::to_string(&events).expect("catalogs serialise"),
    ))
}
