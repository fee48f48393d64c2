//! Goal-type rewards (the paper's Equations 4–7) and compound rules, one transition at a time or
//! over batches, and metrics M1–M7 over a sequence of steps.
//!
//! Every reward is the core library's own [`Primitive`] or [`Compound`]: the batch functions
//! loop over rows in Rust (without the GIL) calling the same `evaluate` as a single step, so a
//! batch and a loop of single calls give the same numbers by construction. Goal-conditioned
//! batches ([`Reward::evaluate_goals`]) put each row's goal into a copy of the primitive
//! (`Primitive::goal` is public) before evaluating it.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use goalrl::learn::metrics::{Metrics, MetricsAccumulator};
use goalrl::learn::reward::compound::{Compound, Condition, Rule};
use goalrl::learn::reward::{AvoidanceMode, GoalType, Outcome, Primitive, RewardFunction, RewardOn, RewardParams};
use goalrl::learn::space::StateSpace;

use crate::convert::{from_py, preset_or, to_py};
use crate::errors::{config, OrPy};

/// A primitive or a compound reward.
#[derive(Debug, Clone)]
pub enum Kind {
    /// One goal, one type.
    Primitive(Primitive),
    /// If-then rules over primitives.
    Compound(Compound),
}

impl Kind {
    /// The reward for moving from `prev` to `cur`.
    #[inline]
    pub fn evaluate(&self, prev: &[f64], cur: &[f64]) -> Outcome {
        match self {
            Kind::Primitive(p) => p.evaluate(prev, cur),
            Kind::Compound(c) => c.evaluate(prev, cur),
        }
    }
}

/// A reward function over vectors of a fixed length (`dim`).
#[pyclass(module = "goalrl._goalrl", frozen)]
#[derive(Debug, Clone)]
pub struct Reward {
    /// The reward.
    pub kind: Kind,
    /// Length of the vectors it reads.
    pub dim: usize,
    /// The state space it was made for.
    pub space: StateSpace,
}

/// A state space given as a preset name or as a dict of a `StateSpace` (`name`, `attributes`).
pub fn space_from(obj: &Bound<'_, PyAny>) -> PyResult<StateSpace> {
    // A path object is a space file, as its text is.
    let obj = match obj.hasattr("__fspath__")? {
        true => &obj.call_method0("__fspath__")?,
        false => obj,
    };
    let s: StateSpace = preset_or("space", obj, StateSpace::load)?;
    // The checks of a space file (names observed, bins, size), worded as for a file.
    s.validate("space").py()?;
    Ok(s)
}

/// A state space (a preset name or a dict), checked and resolved: a dict of its `name` and
/// `attributes`.
#[pyfunction]
pub fn state_space<'py>(py: Python<'py>, space: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, &space_from(space)?)
}

fn rows<'a>(a: &'a PyReadonlyArray2<'a, f64>, dim: usize, name: &str) -> PyResult<&'a [f64]> {
    let shape = a.shape();
    if shape[1] != dim {
        return Err(config(format!(
            "{name}: has {} columns but the reward reads vectors of length {dim}; fix: pass an array of shape (B, {dim})",
            shape[1]
        )));
    }
    a.as_slice().map_err(|_| {
        config(format!(
            "{name}: not a contiguous array; fix: pass numpy.ascontiguousarray(...)"
        ))
    })
}

fn vector<'a>(a: &'a PyReadonlyArray1<'a, f64>, dim: usize, name: &str) -> PyResult<&'a [f64]> {
    let s = a
        .as_slice()
        .map_err(|_| config(format!("{name}: not a contiguous array")))?;
    if s.len() != dim {
        return Err(config(format!(
            "{name}: has {} values but the reward reads vectors of length {dim}",
            s.len()
        )));
    }
    Ok(s)
}

fn avoidance(mode: &str) -> PyResult<AvoidanceMode> {
    Ok(match mode {
        "combined" => AvoidanceMode::Combined,
        "moving-away" => AvoidanceMode::MovingAway,
        "staying-away" => AvoidanceMode::StayingAway,
        _ => {
            return Err(config(format!(
                "avoidance: `{mode}` is not a mode; fix: use `combined`, `moving-away` or `staying-away`"
            )))
        }
    })
}

type Batch<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
);

fn outcomes<'py>(py: Python<'py>, out: Vec<Outcome>) -> Batch<'py> {
    let r: Vec<f64> = out.iter().map(|o| o.reward).collect();
    let s: Vec<bool> = out.iter().map(|o| o.success).collect();
    let w: Vec<bool> = out.iter().map(|o| o.within).collect();
    (r.into_pyarray(py), s.into_pyarray(py), w.into_pyarray(py))
}

#[pymethods]
impl Reward {
    /// A primitive reward: `goal_type` (`maintenance`, `approach`, `avoidance`, `achievement`),
    /// the goal, the parameters (a dict of `RewardParams`), the state space (a preset name or a
    /// dict), the free attributes and the avoidance mode.
    #[staticmethod]
    #[pyo3(signature = (goal_type, goal, params, space, free=None, avoidance_mode="combined"))]
    fn primitive(
        goal_type: &str,
        goal: Vec<f64>,
        params: &Bound<'_, PyAny>,
        space: &Bound<'_, PyAny>,
        free: Option<Vec<bool>>,
        avoidance_mode: &str,
    ) -> PyResult<Self> {
        let ty = GoalType::parse(goal_type).ok_or_else(|| {
            config(format!(
                "goal_type: `{goal_type}` is not a goal type; fix: use `maintenance`, `approach`, `avoidance` or `achievement`"
            ))
        })?;
        let params: RewardParams = from_py("reward parameters", params)?;
        let space = space_from(space)?;
        if let Some(i) = goal.iter().position(|v| !v.is_finite()) {
            return Err(config(format!(
                "goal: value {i} is {}; fix: give finite numbers",
                goal[i]
            )));
        }
        let mut p = Primitive::new(ty, goal, params, &space)
            .py()?
            .with_avoidance(avoidance(avoidance_mode)?);
        if let Some(f) = free {
            if f.len() != space.len() {
                return Err(config(format!(
                    "free: has {} flags for {} attributes; fix: one flag per attribute",
                    f.len(),
                    space.len()
                )));
            }
            p = p.with_free(&f);
        }
        Ok(Reward {
            dim: space.len(),
            kind: Kind::Primitive(p),
            space,
        })
    }

    /// A built-in rule set (`wall-following`, …) or a rules file, with `params` (a dict of
    /// `RewardParams`).
    #[staticmethod]
    fn compound_file(name_or_path: &str, params: &Bound<'_, PyAny>) -> PyResult<Self> {
        let params: RewardParams = from_py("reward parameters", params)?;
        let c = Compound::load(name_or_path, &params).py()?;
        // The rules' own state space (the file was read and checked by `load` above).
        let text = match goalrl::builtin::text(goalrl::builtin::Kind::Rules, name_or_path) {
            Some((t, _)) => t.to_string(),
            None => goalrl::Error::read_config(name_or_path).py()?,
        };
        let spec = goalrl::learn::reward::compound::parse_rules(&text, name_or_path).py()?;
        let space = StateSpace::preset(&spec.space).py()?;
        Ok(Reward {
            dim: space.len(),
            kind: Kind::Compound(c),
            space,
        })
    }

    /// Rules of one's own: `(condition, reward)` pairs, the first whose condition holds gives
    /// the reward, φ (`phi`) when none does; conditions name the attributes of `space`.
    #[staticmethod]
    fn compound_rules(
        name: &str,
        rules: Vec<(String, Reward)>,
        phi: f64,
        on: &str,
        space: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let space = space_from(space)?;
        let on = match on {
            "state-vector" => RewardOn::StateVector,
            "learning-state" => RewardOn::LearningState,
            _ => {
                return Err(config(format!(
                    "on: `{on}`; fix: use `state-vector` or `learning-state`"
                )))
            }
        };
        if rules.is_empty() {
            return Err(config(
                "rules: none given; fix: give at least one (condition, reward) pair",
            ));
        }
        let mut compiled = Vec::new();
        for (i, (when, r)) in rules.into_iter().enumerate() {
            let condition = Condition::parse(&when, &space).map_err(|m| {
                config(format!(
                    "rules[{i}]: {m}; fix: write comparisons like `x0 > 0.5 and x1 == 1`"
                ))
            })?;
            let Kind::Primitive(p) = r.kind else {
                return Err(config(format!(
                    "rules[{i}]: a compound reward cannot be a rule's reward"
                )));
            };
            if r.dim != space.len() {
                return Err(config(format!(
                    "rules[{i}]: its reward reads vectors of length {} but the space has {}",
                    r.dim,
                    space.len()
                )));
            }
            compiled.push(Rule {
                condition,
                reward: p,
                goal_id: format!("rule{i}"),
            });
        }
        let c = Compound::from_rules(
            &format!("compound rules `{name}`"),
            name.to_string(),
            compiled,
            phi,
            on,
            &space,
        )
        .py()?;
        Ok(Reward {
            dim: space.len(),
            kind: Kind::Compound(c),
            space,
        })
    }

    /// Length of the vectors the reward reads.
    #[getter]
    fn dim(&self) -> usize {
        self.dim
    }

    /// The attribute names of the state space.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.space.attributes.iter().map(|a| a.name.clone()).collect()
    }

    /// `(reward, success, within)` of the transition `prev → cur`.
    fn evaluate(&self, prev: PyReadonlyArray1<'_, f64>, cur: PyReadonlyArray1<'_, f64>) -> PyResult<(f64, bool, bool)> {
        let p = vector(&prev, self.dim, "prev")?;
        let c = vector(&cur, self.dim, "cur")?;
        let o = self.kind.evaluate(p, c);
        Ok((o.reward, o.success, o.within))
    }

    /// Rewards, successes and within-ρ flags of `B` transitions, row by row (arrays `(B, d)`).
    fn evaluate_batch<'py>(
        &self,
        py: Python<'py>,
        prev: PyReadonlyArray2<'py, f64>,
        cur: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Batch<'py>> {
        if prev.shape()[0] != cur.shape()[0] {
            return Err(config("prev and cur: have different numbers of rows"));
        }
        let p = rows(&prev, self.dim, "prev")?;
        let c = rows(&cur, self.dim, "cur")?;
        let d = self.dim;
        let out = py.detach(|| {
            p.chunks_exact(d)
                .zip(c.chunks_exact(d))
                .map(|(a, b)| self.kind.evaluate(a, b))
                .collect::<Vec<_>>()
        });
        Ok(outcomes(py, out))
    }

    /// As [`Reward::evaluate_batch`], with row `i`'s goal replaced by `goals[i]` (primitive
    /// rewards only): hindsight relabelling.
    fn evaluate_goals<'py>(
        &self,
        py: Python<'py>,
        prev: PyReadonlyArray2<'py, f64>,
        cur: PyReadonlyArray2<'py, f64>,
        goals: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Batch<'py>> {
        let Kind::Primitive(prim) = &self.kind else {
            return Err(config(
                "goals: a compound reward has one goal per rule; relabelling needs a primitive reward",
            ));
        };
        let n = cur.shape()[0];
        if prev.shape()[0] != n || goals.shape()[0] != n {
            return Err(config(format!(
                "prev, cur and goals: have {}, {n} and {} rows; fix: give the same number of rows",
                prev.shape()[0],
                goals.shape()[0]
            )));
        }
        let p = rows(&prev, self.dim, "prev")?;
        let c = rows(&cur, self.dim, "cur")?;
        let g = rows(&goals, self.dim, "goals")?;
        let d = self.dim;
        let out = py.detach(|| {
            let mut one = prim.clone();
            p.chunks_exact(d)
                .zip(c.chunks_exact(d))
                .zip(g.chunks_exact(d))
                .map(|((a, b), goal)| {
                    one.goal.copy_from_slice(goal);
                    one.evaluate(a, b)
                })
                .collect::<Vec<_>>()
        });
        Ok(outcomes(py, out))
    }

    /// The event `E = S_t − S_{t−1}` of each row as the reward reads it (on its view; angle
    /// attributes wrapped when the distance is angle-aware), `(B, d)`.
    fn events<'py>(
        &self,
        py: Python<'py>,
        prev: PyReadonlyArray2<'py, f64>,
        cur: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = rows(&prev, self.dim, "prev")?;
        let c = rows(&cur, self.dim, "cur")?;
        let mut out = vec![0.0; c.len()];
        event_rows(self.prim()?, p, c, &mut out);
        let n = c.len() / self.dim;
        numpy::ndarray::Array2::from_shape_vec((n, self.dim), out)
            .map(|a| a.into_pyarray(py))
            .map_err(|e| config(e.to_string()))
    }

    /// The same reward reading events directly: a twin on the state vector, so that
    /// `twin.evaluate(0, E)` is `self.evaluate(prev, cur)` for `E = events(prev, cur)`.
    fn event_twin(&self) -> PyResult<Reward> {
        let p = self.prim()?;
        let mut params = p.params.clone();
        params.on = RewardOn::StateVector;
        let free: Vec<bool> = (0..self.dim).map(|i| !p.active().contains(&i)).collect();
        let twin = Primitive::new(p.ty, p.goal.clone(), params, &self.space)
            .py()?
            .with_free(&free)
            .with_avoidance(p.avoidance);
        Ok(Reward {
            kind: Kind::Primitive(twin),
            dim: self.dim,
            space: self.space.clone(),
        })
    }

    /// `d(s, G)` of each row of `states` (`(B, d)`), as the reward reads states.
    fn distance<'py>(
        &self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = self.prim()?;
        let s = rows(&states, self.dim, "states")?;
        let d: Vec<f64> = s.chunks_exact(self.dim).map(|r| p.distance_to(r)).collect();
        Ok(d.into_pyarray(py))
    }

    /// The goal type's name, or `compound`.
    #[getter]
    fn goal_type(&self) -> &'static str {
        match &self.kind {
            Kind::Primitive(p) => p.ty.as_str(),
            Kind::Compound(_) => "compound",
        }
    }

    /// The goal (primitive rewards).
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.prim()?.goal.clone().into_pyarray(py))
    }

    /// ρ, σ, φ, the distance and where rewards are computed, as a dict (primitive rewards).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.prim()?.params)
    }

    /// `repr()`.
    fn __repr__(&self) -> String {
        match &self.kind {
            Kind::Primitive(p) => format!(
                "Reward({}, goal={:?}, rho={}, sigma={}, phi={}, on={})",
                p.ty.as_str(),
                p.goal,
                p.params.rho,
                p.params.sigma,
                p.params.phi,
                p.params.on.as_str()
            ),
            Kind::Compound(c) => format!("Reward(compound `{}`, {} rules)", c.name, c.rules.len()),
        }
    }
}

impl Reward {
    /// The primitive, or an error for a compound reward.
    pub fn prim(&self) -> PyResult<&Primitive> {
        match &self.kind {
            Kind::Primitive(p) => Ok(p),
            Kind::Compound(c) => Err(config(format!(
                "compound reward `{}`: this needs a primitive (single-goal) reward",
                c.name
            ))),
        }
    }
}

/// Writes the event of each row of `prev → cur` (`d` values each) into `out`: the difference of
/// the vectors as `p` reads them, angles wrapped as its distance wraps them.
pub fn event_rows(p: &Primitive, prev: &[f64], cur: &[f64], out: &mut [f64]) {
    let d = p.goal.len();
    let angle_aware = matches!(p.params.distance, goalrl::learn::reward::Distance::AngleAware);
    for ((a, b), e) in prev
        .chunks_exact(d)
        .zip(cur.chunks_exact(d))
        .zip(out.chunks_exact_mut(d))
    {
        for (i, ei) in e.iter_mut().enumerate() {
            let diff = p.view().get(b, i) - p.view().get(a, i);
            *ei = if angle_aware && p.is_angle(i) {
                goalrl_sim::wrap_angle(diff)
            } else {
                diff
            };
        }
    }
}

/// Metrics M1–M7 as a dict.
pub fn metrics_dict<'py>(py: Python<'py>, m: &Metrics, steps: u64) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for name in goalrl::learn::metrics::NAMES {
        d.set_item(name, m.get(name).expect("known metric"))?;
    }
    d.set_item("consecutive_steps", m.consecutive_steps)?;
    d.set_item("periods", m.periods)?;
    d.set_item("steps", steps)?;
    Ok(d)
}

/// Metrics M1–M7 accumulated step by step.
#[pyclass(module = "goalrl._goalrl")]
#[derive(Debug, Clone, Default)]
pub struct MetricsAccumulator_ {
    acc: MetricsAccumulator,
}

#[pymethods]
impl MetricsAccumulator_ {
    /// An empty accumulator.
    #[new]
    fn new() -> Self {
        Self::default()
    }

    /// Records one step: whether it was a success (reward σ) and whether `d(S_t, G) < ρ`.
    #[pyo3(signature = (success, within=false))]
    fn push(&mut self, success: bool, within: bool) {
        self.acc.push(success, within);
    }

    /// Steps recorded.
    #[getter]
    fn steps(&self) -> u64 {
        self.acc.steps()
    }

    /// The metrics of the steps so far, as a dict (`M1`…`M7`, `consecutive_steps`, `periods`,
    /// `steps`).
    fn result<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.acc.finish(), self.acc.steps())
    }

    /// Forgets every step.
    fn clear(&mut self) {
        self.acc = MetricsAccumulator::default();
    }
}

/// Metrics M1–M7 of a sequence of steps: `success[t]` (reward σ) and `within[t]` (`d < ρ`).
#[pyfunction]
#[pyo3(signature = (success, within=None))]
pub fn metrics<'py>(
    py: Python<'py>,
    success: PyReadonlyArray1<'py, bool>,
    within: Option<PyReadonlyArray1<'py, bool>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = success.as_array();
    let w = within.as_ref().map(|w| w.as_array());
    if let Some(w) = &w {
        if w.len() != s.len() {
            return Err(config(format!(
                "within: has {} steps but success has {}; fix: one flag per step in both",
                w.len(),
                s.len()
            )));
        }
    }
    let mut acc = MetricsAccumulator::default();
    for (t, &ok) in s.iter().enumerate() {
        acc.push(ok, w.as_ref().map(|w| w[t]).unwrap_or(false));
    }
    metrics_dict(py, &acc.finish(), acc.steps())
}

/// Mean, sample standard deviation and 95% confidence half-width of values (the report's).
#[pyfunction]
pub fn summary<'py>(py: Python<'py>, values: Vec<f64>) -> PyResult<Bound<'py, PyDict>> {
    let s = goalrl::learn::metrics::Summary::of(&values);
    let d = PyDict::new(py);
    d.set_item("mean", s.mean)?;
    d.set_item("sd", s.sd)?;
    d.set_item("ci95", s.ci95)?;
    d.set_item("n", values.len())?;
    Ok(d)
}
