//! The e-puck environment's Rust side: one environment ([`EpuckCore`]) and many stepped in one
//! call ([`VecCore`]). The Gymnasium classes (`goalrl/envs.py`, `goalrl/vector.py`) hold these
//! and add the spaces, seeding and rendering protocol.
//!
//! Rewards are computed here from the transition, as in the core library's trial loop (the
//! environment itself knows no reward: `goalrl::learn::env`). The Rust seed of each episode comes from
//! the Python side (drawn from the env's `np_random`), so Gymnasium's seeding decides every
//! episode.
//!
//! The vector environment implements Gymnasium 1.x's default autoreset mode, *next step*: the
//! step after an episode ended resets that sub-environment and returns its first observation
//! with reward 0 and `terminated = truncated = False`; the action given for it is ignored.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1};
use pyo3::prelude::*;

use goalrl::learn::env::{ActionSet, EpuckEnv};
use goalrl::Environment;
use goalrl_sim::{Arena, EpuckParams, MotorModel, Simulator};
use rayon::prelude::*;

use crate::convert::{from_py, preset_or};
use crate::errors::{config, raise, OrPy};
use crate::rewards::{event_rows, space_from, Kind, Reward};

/// An action set given as a preset name or as a dict of an `ActionSet`.
pub fn actions_from(obj: &Bound<'_, PyAny>) -> PyResult<ActionSet> {
    let a: ActionSet = preset_or("actions", obj, ActionSet::preset)?;
    a.validate("actions").py()?;
    Ok(a)
}

/// The robot's parameters: `robot` (a dict of `EpuckParams`, as an experiment file's `[robot]`
/// table; `None`: Webots' e-puck) with the motor model `motor` (a dict of a `MotorModel`) when
/// given.
pub fn robot(robot: Option<&Bound<'_, PyAny>>, motor: Option<&Bound<'_, PyAny>>) -> PyResult<EpuckParams> {
    let mut params: EpuckParams = match robot {
        Some(r) => from_py("robot", r)?,
        None => EpuckParams::default(),
    };
    if let Some(m) = motor {
        let model: MotorModel = from_py("motor", m)?;
        params.motor.model = model;
    }
    Ok(params)
}

/// The simulator for an arena (preset or file) and the robot (as [`robot`]).
fn simulator(
    arena: &str,
    robot_params: Option<&Bound<'_, PyAny>>,
    motor: Option<&Bound<'_, PyAny>>,
) -> PyResult<Simulator> {
    let params = robot(robot_params, motor)?;
    let arena = Arena::load(arena, params.body_radius).py()?;
    Simulator::new(arena, params).py()
}

/// Everything one episode needs besides the simulator.
#[derive(Debug, Clone)]
struct Episode {
    env: EpuckEnv,
    prev: Vec<f64>,
    steps: u64,
}

/// What [`EpuckCore`] and [`VecCore`] share: the parts that do not change between episodes.
#[derive(Debug, Clone)]
struct Setup {
    sim: Simulator,
    space: goalrl::learn::space::StateSpace,
    actions: ActionSet,
    reward: Option<Kind>,
    /// Steps until `truncated`; `None`: never (the single environment leaves truncation to
    /// Gymnasium's `TimeLimit`).
    max_steps: Option<u64>,
}

impl Setup {
    fn new(
        arena: &str,
        space: &Bound<'_, PyAny>,
        actions: &Bound<'_, PyAny>,
        motor: Option<&Bound<'_, PyAny>>,
        robot: Option<&Bound<'_, PyAny>>,
        reward: Option<&Reward>,
        max_steps: Option<u64>,
    ) -> PyResult<Self> {
        let sim = simulator(arena, robot, motor)?;
        let space = space_from(space)?;
        let actions = actions_from(actions)?;
        if let Some(r) = reward {
            if r.space.names() != space.names() {
                return Err(config(format!(
                    "reward: is over ({}) but the environment's space is ({}); fix: make the reward in the environment's space",
                    r.space.names().join(", "),
                    space.names().join(", ")
                )));
            }
        }
        if max_steps == Some(0) {
            return Err(config("max_episode_steps: is 0; fix: give at least 1"));
        }
        // Checks that every attribute is something the robot observes.
        EpuckEnv::new(sim.clone(), space.clone(), actions, 0).py()?;
        Ok(Setup {
            sim,
            space,
            actions,
            reward: reward.map(|r| r.kind.clone()),
            max_steps,
        })
    }

    fn episode(&self, seed: u64) -> Episode {
        let env =
            EpuckEnv::new(self.sim.clone(), self.space.clone(), self.actions, seed).expect("checked in Setup::new");
        Episode {
            prev: env.observation().to_vec(),
            env,
            steps: 0,
        }
    }

    /// One step of `ep`: `(reward, success, within, truncated)`; reward 0 when there is no reward
    /// function.
    #[inline]
    fn step(&self, ep: &mut Episode, action: usize) -> (f64, bool, bool, bool) {
        ep.prev.copy_from_slice(ep.env.observation());
        ep.env.step(action);
        ep.steps += 1;
        let (r, s, w) = match &self.reward {
            Some(k) => {
                let o = k.evaluate(&ep.prev, ep.env.observation());
                (o.reward, o.success, o.within)
            }
            None => (0.0, false, false),
        };
        (r, s, w, self.max_steps.is_some_and(|m| ep.steps >= m))
    }
}

fn check_action(a: i64, n: usize) -> PyResult<usize> {
    if a < 0 || a as usize >= n {
        return Err(config(format!(
            "action: {a} is not an action; fix: give an integer in 0..{n}"
        )));
    }
    Ok(a as usize)
}

/// One e-puck environment.
#[pyclass(module = "goalrl._goalrl")]
pub struct EpuckCore {
    setup: Setup,
    ep: Episode,
    /// Whether `reset` has been called: stepping before it is refused.
    started: bool,
    trail: Option<Vec<(f64, f64)>>,
}

/// Longest trail kept for rendering (older positions are thinned out).
const TRAIL: usize = 4_000;

#[pymethods]
impl EpuckCore {
    /// An environment: arena (preset or file), state space and action set (preset names or
    /// dicts), motor model (a dict or `None`), the reward (or `None`: reward 0), the episode
    /// length (`None`: no limit; Gymnasium's `TimeLimit` truncates), whether to record a trail
    /// for rendering, and the robot's parameters (a dict of `EpuckParams`, or `None`).
    #[new]
    #[pyo3(signature = (arena, space, actions, motor=None, reward=None, max_steps=None, trail=false, robot=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        arena: &str,
        space: &Bound<'_, PyAny>,
        actions: &Bound<'_, PyAny>,
        motor: Option<&Bound<'_, PyAny>>,
        reward: Option<PyRef<'_, Reward>>,
        max_steps: Option<u64>,
        trail: bool,
        robot: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let setup = Setup::new(arena, space, actions, motor, robot, reward.as_deref(), max_steps)?;
        let ep = setup.episode(0);
        Ok(Self {
            setup,
            ep,
            started: false,
            trail: trail.then(Vec::new),
        })
    }

    /// Starts a new episode with the simulator seeded by `seed`; returns the first observation.
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> Bound<'py, PyArray1<f64>> {
        self.ep = self.setup.episode(seed);
        self.started = true;
        if let Some(t) = &mut self.trail {
            t.clear();
            let r = self.ep.env.robot();
            t.push((r.x, r.y));
        }
        self.ep.env.observation().to_vec().into_pyarray(py)
    }

    /// One step: `(observation, reward, success, within, truncated, state_index)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: i64,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, bool, bool, bool, u64)> {
        if !self.started {
            return Err(raise(
                "ResetNeeded",
                "step: called before reset(); fix: call env.reset() (or env.reset(seed=...)) first",
            ));
        }
        let a = check_action(action, self.setup.actions.len())?;
        let (r, s, w, t) = self.setup.step(&mut self.ep, a);
        if let Some(tr) = &mut self.trail {
            if tr.len() >= TRAIL {
                // Keep every other point: the trail stays bounded and spans the episode.
                let thinned: Vec<_> = tr.iter().copied().step_by(2).collect();
                *tr = thinned;
            }
            let rb = self.ep.env.robot();
            tr.push((rb.x, rb.y));
        }
        Ok((
            self.ep.env.observation().to_vec().into_pyarray(py),
            r,
            s,
            w,
            t,
            self.ep.env.state_index(),
        ))
    }

    /// Replaces the goal of the environment's (primitive) reward.
    fn set_goal(&mut self, goal: Vec<f64>) -> PyResult<()> {
        match &mut self.setup.reward {
            Some(Kind::Primitive(p)) if p.goal.len() == goal.len() => {
                p.goal = goal;
                Ok(())
            }
            Some(Kind::Primitive(p)) => Err(config(format!(
                "goal: has {} values for {} attributes",
                goal.len(),
                p.goal.len()
            ))),
            _ => Err(config(
                "goal: the environment has no primitive reward whose goal could change",
            )),
        }
    }

    /// The previous observation (`S_{t−1}`; the current one right after a reset).
    fn previous<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.ep.prev.clone().into_pyarray(py)
    }

    /// The event of the last step as the reward reads it (achievement's achieved goal).
    fn event<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let Some(Kind::Primitive(p)) = &self.setup.reward else {
            return Err(config("event: the environment has no primitive reward"));
        };
        let mut out = vec![0.0; p.goal.len()];
        event_rows(p, &self.ep.prev, self.ep.env.observation(), &mut out);
        Ok(out.into_pyarray(py))
    }

    /// The discrete learning state's index (the Q-table row).
    fn state_index(&self) -> u64 {
        self.ep.env.state_index()
    }

    /// Number of actions.
    #[getter]
    fn num_actions(&self) -> usize {
        self.setup.actions.len()
    }

    /// The action names.
    #[getter]
    fn action_names(&self) -> Vec<&'static str> {
        self.setup.actions.names()
    }

    /// The state space's attribute names.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.setup.space.attributes.iter().map(|a| a.name.clone()).collect()
    }

    /// Lower and upper bounds of each attribute of the observation.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        bounds(&self.setup)
    }

    /// `(x, y, theta)` of the robot, metres and radians.
    fn pose(&self) -> (f64, f64, f64) {
        let r = self.ep.env.robot();
        (r.x, r.y, r.theta)
    }

    /// The arena and the robot (with the episode's trail when recorded), `(H, W, 3)` `uint8`;
    /// with `goal`, under them a table of the (primitive) reward's desired goal beside the
    /// achieved one (`goal_rows`).
    #[pyo3(signature = (goal=false))]
    fn render<'py>(&self, py: Python<'py>, goal: bool) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let robot = *self.ep.env.robot();
        let trail = self.trail.clone().unwrap_or_default();
        let sim = &self.setup.sim;
        let rows = if goal { Some(self.goal_rows()?) } else { None };
        let names: Vec<String> = self.setup.space.attributes.iter().map(|a| a.name.clone()).collect();
        let opts = goalrl_draw::SceneOptions {
            goal: rows
                .as_ref()
                .map(|(heading, desired, achieved)| goalrl_draw::GoalTable {
                    heading,
                    names: &names,
                    desired,
                    achieved: Some(achieved),
                }),
        };
        let (h, w, px) = py
            .detach(|| goalrl_draw::scene_rgb_with(sim, &robot, &trail, &opts))
            .map_err(|e| raise("RenderError", e.to_string()))?;
        numpy::ndarray::Array3::from_shape_vec((h, w, 3), px)
            .map(|a| a.into_pyarray(py))
            .map_err(|e| raise("RenderError", e.to_string()))
    }
}

impl EpuckCore {
    /// The goal table of a frame: its heading (the goal type), the desired goal (`None` for a
    /// free attribute) and the achieved goal — the observation, or for achievement the event of
    /// the last step, as the goal-conditioned environment's `achieved_goal`.
    fn goal_rows(&self) -> PyResult<(String, Vec<Option<f64>>, Vec<f64>)> {
        let Some(Kind::Primitive(p)) = &self.setup.reward else {
            return Err(config(
                "render(goal=True): the environment has no primitive reward, so no goal to show",
            ));
        };
        let achievement = p.ty == goalrl::learn::reward::GoalType::Achievement;
        let heading = if achievement {
            "desired goal G (achievement: an event, the change of the state over one step)".to_string()
        } else {
            format!("desired goal G ({})", p.ty.as_str())
        };
        let active = p.active();
        let desired = (p.goal.iter().enumerate())
            .map(|(i, &g)| active.contains(&i).then_some(g))
            .collect();
        let obs = self.ep.env.observation();
        let achieved = if achievement {
            let mut out = vec![0.0; p.goal.len()];
            event_rows(p, &self.ep.prev, obs, &mut out);
            out
        } else {
            obs.to_vec()
        };
        Ok((heading, desired, achieved))
    }
}

/// Observation bounds: binary attributes `[0, 1]`, θ `[-π, π]`, wheel speeds `±max_speed`,
/// positions the arena's bounds.
fn bounds(setup: &Setup) -> (Vec<f64>, Vec<f64>) {
    use goalrl::learn::env::Observable;
    use std::f64::consts::PI;
    let (lo_a, hi_a) = setup.sim.arena().bounds;
    let vmax = setup.sim.params().motor.max_speed;
    setup
        .space
        .attributes
        .iter()
        .map(
            |a| match Observable::from_name(&a.name).expect("checked in Setup::new") {
                Observable::WheelSpeed(_) => (-vmax, vmax),
                Observable::Theta => (-PI, PI),
                Observable::Position(0) => (lo_a.x, hi_a.x),
                Observable::Position(_) => (lo_a.y, hi_a.y),
                _ => (0.0, 1.0),
            },
        )
        .unzip()
}

/// `n` e-puck environments stepped together (Gymnasium's autoreset mode *next step*).
#[pyclass(module = "goalrl._goalrl")]
pub struct VecCore {
    setup: Setup,
    eps: Vec<Episode>,
    /// Per environment: the base seed of the current `reset`, and the episodes started since.
    seeds: Vec<(u64, u64)>,
    done: Vec<bool>,
}

/// From this many environments a vector step runs on rayon's threads, one contiguous slice per
/// thread; below it, on the calling thread. Measured on 2 cores of an AMD EPYC (docs/PYTHON.md,
/// "Vector environments"): with 64 environments a step takes about 24 µs of Rust, as long as
/// waking the pool, and the pool's spinning workers then slow the Python around the call, so
/// threads ran at 0.72× (0.42× with a task per environment); at 1,024 environments they ran
/// at 1.11×, at 4,096 at 1.65×. Results do not depend on it (each environment has its own
/// random stream).
pub const PARALLEL_FROM: usize = 1024;

/// One vector step's outcome for one environment.
#[derive(Debug, Clone, Copy, Default)]
struct StepOut {
    reward: f64,
    success: bool,
    within: bool,
    truncated: bool,
    /// The environment was reset instead of stepped (next-step autoreset).
    reset: bool,
}

impl Setup {
    /// Steps environments `eps` (or resets those whose episode ended: next-step autoreset),
    /// writing their observations (`d` values each) and outcomes.
    fn step_all(
        &self,
        eps: &mut [Episode],
        seeds: &mut [(u64, u64)],
        done: &mut [bool],
        acts: &[usize],
        obs: &mut [f64],
        out: &mut [StepOut],
    ) {
        let d = self.space.len();
        for (i, ep) in eps.iter_mut().enumerate() {
            if done[i] {
                seeds[i].1 += 1;
                *ep = self.episode(episode_seed(seeds[i].0, seeds[i].1));
                done[i] = false;
                out[i] = StepOut {
                    reset: true,
                    ..StepOut::default()
                };
            } else {
                let (reward, success, within, truncated) = self.step(ep, acts[i]);
                done[i] = truncated;
                out[i] = StepOut {
                    reward,
                    success,
                    within,
                    truncated,
                    reset: false,
                };
            }
            obs[i * d..(i + 1) * d].copy_from_slice(ep.env.observation());
        }
    }
}

fn episode_seed(base: u64, k: u64) -> u64 {
    if k == 0 {
        base
    } else {
        goalrl::rng::derive_seed(base, &[k])
    }
}

/// The most environments of one [`VecCore`] (about 90 MB of simulators).
const MAX_ENVS: usize = 65_536;

#[pymethods]
impl VecCore {
    /// `n` environments of one kind (as [`EpuckCore`]), stepped on rayon's threads from
    /// [`PARALLEL_FROM`] environments (results do not depend on it).
    #[new]
    #[pyo3(signature = (n, arena, space, actions, motor=None, reward=None, max_steps=1000, robot=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        n: usize,
        arena: &str,
        space: &Bound<'_, PyAny>,
        actions: &Bound<'_, PyAny>,
        motor: Option<&Bound<'_, PyAny>>,
        reward: Option<PyRef<'_, Reward>>,
        max_steps: u64,
        robot: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(config("num_envs: is 0; fix: give at least 1"));
        }
        if n > MAX_ENVS {
            return Err(config(format!(
                "num_envs: is {n}, more than the {MAX_ENVS} one vector env may hold (each holds a simulator, \
                 about 1.4 KB: 10**7 asked for 14 GB); fix: give at most {MAX_ENVS}, or use several vector envs"
            )));
        }
        let setup = Setup::new(arena, space, actions, motor, robot, reward.as_deref(), Some(max_steps))?;
        let eps = (0..n).map(|_| setup.episode(0)).collect();
        Ok(Self {
            setup,
            eps,
            seeds: vec![(0, 0); n],
            done: vec![false; n],
        })
    }

    /// Resets every environment, environment `i` with `seeds[i]`; returns the observations
    /// `(n, d)`.
    fn reset<'py>(&mut self, py: Python<'py>, seeds: Vec<u64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if seeds.len() != self.eps.len() {
            return Err(config(format!(
                "seeds: {} for {} environments",
                seeds.len(),
                self.eps.len()
            )));
        }
        for (i, s) in seeds.into_iter().enumerate() {
            self.eps[i] = self.setup.episode(s);
            self.seeds[i] = (s, 0);
            self.done[i] = false;
        }
        Ok(self.observations(py))
    }

    /// One step of every environment: `(observations (n, d), rewards, terminated, truncated,
    /// successes, within, reset)`, `reset[i]` true where environment `i` was reset instead of
    /// stepped (next-step autoreset).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray1<'py, i64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let acts = actions.as_array();
        let n = self.eps.len();
        if acts.len() != n {
            return Err(config(format!("actions: {} for {n} environments", acts.len())));
        }
        let na = self.setup.actions.len();
        let acts: Vec<usize> = acts
            .iter()
            .enumerate()
            .map(|(i, &a)| {
                check_action(a, na).map_err(|_| {
                    let bad = acts.iter().filter(|&&b| b < 0 || b as usize >= na).count();
                    config(format!(
                        "actions[{i}]: {a} is out of range ({bad} of {n} are); fix: give integers in 0..{}",
                        na - 1
                    ))
                })
            })
            .collect::<PyResult<_>>()?;
        let d = self.setup.space.len();
        let mut obs = vec![0.0; n * d];
        let mut out = vec![StepOut::default(); n];
        let setup = &self.setup;
        let (eps, seeds, done) = (&mut self.eps[..], &mut self.seeds[..], &mut self.done[..]);
        py.detach(|| {
            if n >= PARALLEL_FROM {
                // One contiguous slice per thread: a task per environment costs more in
                // scheduling than its step takes.
                let chunk = n.div_ceil(rayon::current_num_threads()).max(1);
                eps.par_chunks_mut(chunk)
                    .zip(seeds.par_chunks_mut(chunk))
                    .zip(done.par_chunks_mut(chunk))
                    .zip(acts.par_chunks(chunk))
                    .zip(obs.par_chunks_mut(chunk * d))
                    .zip(out.par_chunks_mut(chunk))
                    .for_each(|(((((e, s), k), a), o), r)| setup.step_all(e, s, k, a, o, r));
            } else {
                setup.step_all(eps, seeds, done, &acts, &mut obs, &mut out);
            }
        });
        let obs = numpy::ndarray::Array2::from_shape_vec((n, d), obs).expect("n × d");
        let col = |f: fn(&StepOut) -> bool| out.iter().map(f).collect::<Vec<bool>>().into_pyarray(py);
        Ok((
            obs.into_pyarray(py),
            out.iter().map(|o| o.reward).collect::<Vec<f64>>().into_pyarray(py),
            vec![false; n].into_pyarray(py),
            col(|o| o.truncated),
            col(|o| o.success),
            col(|o| o.within),
            col(|o| o.reset),
        ))
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.eps.len()
    }

    /// Number of actions.
    #[getter]
    fn num_actions(&self) -> usize {
        self.setup.actions.len()
    }

    /// Lower and upper bounds of each attribute of the observation.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        bounds(&self.setup)
    }

    /// The state space's attribute names.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.setup.space.attributes.iter().map(|a| a.name.clone()).collect()
    }
}

impl VecCore {
    fn observations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let d = self.setup.space.len();
        let mut obs = Vec::with_capacity(self.eps.len() * d);
        for ep in &self.eps {
            obs.extend_from_slice(ep.env.observation());
        }
        numpy::ndarray::Array2::from_shape_vec((self.eps.len(), d), obs)
            .expect("n × d")
            .into_pyarray(py)
    }
}
