//! Environments: the small trait the learner needs, and the e-puck environment.
//!
//! The learner sees an environment through [`Environment`]: a discrete action set, a state space
//! and the current state vector. Rewards are *not* part of the environment — they are computed
//! from the goal and the transition (the paper's Equations 4–7, Section 3) — so the same environment serves every goal type,
//! and the agent works on any discrete-action problem (a gridworld in the tests).
//!
//! [`EpuckEnv`] drives the simulator. Its state vector is built attribute by attribute from the
//! robot through [`Observable`], chosen by attribute name, so a user can define a state space of
//! their own from the same observables.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use goalrl_sim::{RobotState, Simulator, LEFT, RIGHT};

use crate::error::{Error, Result};
use crate::learn::space::StateSpace;
use crate::names::{Kind, Named};
use crate::rng::Rng;

/// The built-in action sets, by name: Section 4's wheel increments and Section 5's steering.
pub const ACTION_SETS: [Named<ActionSet>; 2] = [("section4", ActionSet::section4), ("section5", ActionSet::section5)];

/// A discrete-action environment with a named state space.
pub trait Environment {
    /// Number of actions; actions are `0..num_actions()`.
    fn num_actions(&self) -> usize;
    /// The state space the observation lives in.
    fn space(&self) -> &StateSpace;
    /// The current state vector.
    fn observation(&self) -> &[f64];
    /// Applies an action and advances one step.
    fn step(&mut self, action: usize);
    /// Puts the environment back in its start state, as when it was made (its random stream
    /// too, so that a reset environment replays the same steps for the same actions).
    fn reset(&mut self);
    /// The discrete index of the current state (defaults to the space's mixed-radix index).
    #[inline]
    fn state_index(&self) -> u64 {
        self.space().index(self.observation())
    }
}

pub use crate::learn::space::Observable;

impl Observable {
    /// Reads this observable from the robot.
    #[inline]
    pub fn read(&self, r: &RobotState) -> f64 {
        match *self {
            Observable::WheelSpeed(w) => r.wheels[w].measured,
            Observable::WheelDir(w) => (r.wheels[w].measured >= 0.0) as u8 as f64,
            Observable::Theta => r.theta,
            Observable::Ir(i) => r.readings.ir(i) as u8 as f64,
            Observable::Ground(g) => r.readings.dark(g) as u8 as f64,
            Observable::Position(0) => r.x,
            Observable::Position(_) => r.y,
        }
    }
}

/// The action sets of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ActionSet {
    /// Section 4: `1` left +δ, `2` right +δ, `3` left −δ, `4` right −δ, `5` no change (here
    /// numbered 0..5). Targets are clamped to `[-limit, limit]` (the paper: δ = π/2, limit π).
    WheelIncrements {
        /// δ, rad/s.
        delta: f64,
        /// Largest target speed, rad/s.
        limit: f64,
    },
    /// Section 5: `1` turn left, `2` move forward, `3` turn right (here 0..3). Turning spins in
    /// place: the inner wheel at −`turn`, the outer at +`turn`; forward drives both at `forward`.
    Steering {
        /// Speed of both wheels driving forward, rad/s.
        forward: f64,
        /// Wheel speed when turning in place, rad/s.
        turn: f64,
    },
}

impl ActionSet {
    /// Section 4's set with δ = π/2 and the range `[-π, π]`.
    pub fn section4() -> Self {
        ActionSet::WheelIncrements {
            delta: PI / 2.0,
            limit: PI,
        }
    }

    /// Section 5's set. The paper gives no speeds; the project drives forward at π rad/s (the top
    /// of Section 4's range) and turns at ±π/2 rad/s (one δ): a 90° turn takes ~20 steps of 64 ms.
    pub fn section5() -> Self {
        ActionSet::Steering {
            forward: PI,
            turn: PI / 2.0,
        }
    }

    /// A set by name ([`ACTION_SETS`]: `section4`, `section5`).
    pub fn preset(name: &str) -> Result<Self> {
        crate::names::make(&ACTION_SETS, Kind::ActionSet, "actions", name, "")
    }

    /// Number of actions.
    pub fn len(&self) -> usize {
        match self {
            ActionSet::WheelIncrements { .. } => 5,
            ActionSet::Steering { .. } => 3,
        }
    }

    /// Always false: every action set has actions.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// New wheel targets `(left, right)` after `action` from the current targets.
    #[inline]
    pub fn apply(&self, action: usize, targets: [f64; 2]) -> [f64; 2] {
        match *self {
            ActionSet::WheelIncrements { delta, limit } => {
                let [mut l, mut r] = targets;
                match action {
                    0 => l += delta,
                    1 => r += delta,
                    2 => l -= delta,
                    3 => r -= delta,
                    _ => {}
                }
                [l.clamp(-limit, limit), r.clamp(-limit, limit)]
            }
            ActionSet::Steering { forward, turn } => match action {
                0 => [-turn, turn],
                1 => [forward, forward],
                _ => [turn, -turn],
            },
        }
    }

    /// The largest change of one wheel's target in one step.
    pub fn max_target_change(&self) -> f64 {
        match *self {
            ActionSet::WheelIncrements { delta, .. } => delta,
            ActionSet::Steering { forward, turn } => (forward + turn).max(2.0 * turn),
        }
    }

    /// Human names of the actions.
    pub fn names(&self) -> Vec<&'static str> {
        match self {
            ActionSet::WheelIncrements { .. } => vec!["left+", "right+", "left-", "right-", "none"],
            ActionSet::Steering { .. } => vec!["turn-left", "forward", "turn-right"],
        }
    }

    /// Checks that the speeds are finite and positive; `origin` names the file for the message.
    pub fn validate(&self, origin: &str) -> Result<()> {
        let ok = match *self {
            ActionSet::WheelIncrements { delta, limit } => {
                delta.is_finite() && delta > 0.0 && limit.is_finite() && limit > 0.0
            }
            ActionSet::Steering { forward, turn } => forward.is_finite() && turn.is_finite() && turn > 0.0,
        };
        if ok {
            Ok(())
        } else {
            Err(Error::invalid(
                origin,
                "actions",
                format!("{self:?} has a non-finite or non-positive speed"),
                "give finite, positive speeds in rad/s",
            ))
        }
    }
}

/// Speeds that replace a preset action set's (an experiment's `[action_speeds]`), for sensitivity
/// runs: the paper fixes Section 4's δ = π/2 but reports no speeds for Section 5's actions.
/// Every field is optional and `None` keeps the preset's value, so an empty table is the preset
/// itself ([`ActionSpeeds::is_empty`]). `delta` and `limit` belong to Section 4's
/// [`ActionSet::WheelIncrements`], `forward` and `turn` to Section 5's [`ActionSet::Steering`];
/// a field of the other kind is refused ([`ActionSet::with_speeds`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ActionSpeeds {
    /// Section 4: δ, the change of one wheel's target per action, rad/s (the paper: π/2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta: Option<f64>,
    /// Section 4: the largest target speed, rad/s (the paper: π).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<f64>,
    /// Section 5: both wheels' speed driving forward, rad/s (the project's default: π).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forward: Option<f64>,
    /// Section 5: the wheels' speed turning in place, rad/s (the project's default: π/2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn: Option<f64>,
}

impl ActionSpeeds {
    /// Whether no speed is given (the preset unchanged).
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

impl ActionSet {
    /// This set with the speeds `s` gives in place of its own, checked: each given speed finite
    /// and > 0 and of this set's kind. `origin` names the file for the message; the fields are
    /// `action_speeds.<name>`.
    pub fn with_speeds(&self, s: &ActionSpeeds, origin: &str) -> Result<Self> {
        let s4 = [("delta", s.delta), ("limit", s.limit)];
        let s5 = [("forward", s.forward), ("turn", s.turn)];
        let (kind, mine, other) = match self {
            ActionSet::WheelIncrements { .. } => ("section4's wheel increments (delta, limit)", s4, s5),
            ActionSet::Steering { .. } => ("section5's steering (forward, turn)", s5, s4),
        };
        if let Some((name, _)) = other.iter().find(|(_, v)| v.is_some()) {
            return Err(Error::invalid(
                origin,
                format!("action_speeds.{name}"),
                format!("is not a speed of the experiment's action set, {kind}"),
                "give only the speeds of the experiment's `actions`, or remove the field",
            ));
        }
        for (name, v) in mine {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::invalid(
                        origin,
                        format!("action_speeds.{name}"),
                        format!("must be a finite number > 0, got {v}"),
                        "give a speed in rad/s, e.g. 1.5708 (π/2)",
                    ));
                }
            }
        }
        Ok(match *self {
            ActionSet::WheelIncrements { delta, limit } => ActionSet::WheelIncrements {
                delta: s.delta.unwrap_or(delta),
                limit: s.limit.unwrap_or(limit),
            },
            ActionSet::Steering { forward, turn } => ActionSet::Steering {
                forward: s.forward.unwrap_or(forward),
                turn: s.turn.unwrap_or(turn),
            },
        })
    }
}

/// The e-puck in an arena, seen through a state space, driven by an action set.
#[derive(Debug, Clone)]
pub struct EpuckEnv {
    sim: Simulator,
    robot: RobotState,
    space: StateSpace,
    observables: Vec<Observable>,
    actions: ActionSet,
    targets: [f64; 2],
    obs: Vec<f64>,
    seed: u64,
    rng: Rng,
}

impl EpuckEnv {
    /// An environment at the arena's start pose. `seed` drives the simulator's noise (if any).
    pub fn new(sim: Simulator, space: StateSpace, actions: ActionSet, seed: u64) -> Result<Self> {
        let observables = space
            .attributes
            .iter()
            .enumerate()
            .map(|(i, a)| {
                a.observable().ok_or_else(|| {
                    Error::invalid(
                        &space.name,
                        format!("attributes[{i}].name"),
                        format!("`{}` is not something the e-puck observes", a.name),
                        format!("use one of: {}", Observable::NAMES),
                    )
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let robot = sim.initial_state();
        let mut env = Self {
            obs: vec![0.0; space.len()],
            sim,
            robot,
            space,
            observables,
            actions,
            targets: [0.0; 2],
            seed,
            rng: crate::rng::rng(seed),
        };
        env.observe();
        Ok(env)
    }

    fn observe(&mut self) {
        for (o, obs) in self.obs.iter_mut().zip(&self.observables) {
            *o = obs.read(&self.robot);
        }
    }

    /// The robot as it is now.
    pub fn robot(&self) -> &RobotState {
        &self.robot
    }

    /// The simulator the robot lives in.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The action set.
    pub fn actions(&self) -> &ActionSet {
        &self.actions
    }

    /// Current wheel targets `(left, right)`.
    pub fn targets(&self) -> [f64; 2] {
        self.targets
    }

    /// Puts the robot in a given state (e.g. carried over from the previous trial). The wheel
    /// targets follow the state's.
    pub fn set_robot(&mut self, robot: RobotState) {
        self.targets = [robot.wheels[LEFT].target, robot.wheels[RIGHT].target];
        self.robot = robot;
        self.observe();
    }
}

impl Environment for EpuckEnv {
    fn num_actions(&self) -> usize {
        self.actions.len()
    }
    fn space(&self) -> &StateSpace {
        &self.space
    }
    fn observation(&self) -> &[f64] {
        &self.obs
    }
    #[inline]
    fn step(&mut self, action: usize) {
        self.targets = self.actions.apply(action, self.targets);
        self.sim
            .step(&mut self.robot, self.targets[LEFT], self.targets[RIGHT], &mut self.rng);
        self.observe();
    }
    fn reset(&mut self) {
        self.robot = self.sim.initial_state();
        self.targets = [0.0; 2];
        self.rng = crate::rng::rng(self.seed);
        self.observe();
    }
}

// The tests of this module: tests/integration/learn_env.rs.
