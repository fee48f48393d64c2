//! Checkers and reference environments, shipped as library code so that users can run them on
//! their own environments and reward functions (as Gymnasium ships `check_env`).

pub mod bench;

use crate::learn::env::Environment;
use crate::learn::reward::RewardFunction;
use crate::learn::space::{Attribute, Binning, StateSpace};

/// Checks that an environment keeps its own contract: actions exist, observations have the
/// space's length and are finite, indices are in range, and two copies stepped with the same
/// actions stay identical (determinism). Returns the first violation.
pub fn check_env<E: Environment + Clone>(env: &E, steps: usize) -> Result<(), String> {
    let n = env.num_actions();
    if n == 0 {
        return Err("the environment has no actions".into());
    }
    let space = env.space().clone();
    let mut a = env.clone();
    let mut b = env.clone();
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    for t in 0..steps {
        x = crate::rng::mix64(x);
        let act = (x % n as u64) as usize;
        a.step(act);
        b.step(act);
        let obs = a.observation();
        if obs.len() != space.len() {
            return Err(format!(
                "step {t}: observation has {} values, the space {}",
                obs.len(),
                space.len()
            ));
        }
        if let Some(i) = obs.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "step {t}: attribute {} ({}) is {}",
                i, space.attributes[i].name, obs[i]
            ));
        }
        if a.state_index() >= space.num_states() {
            return Err(format!(
                "step {t}: state index {} out of range {}",
                a.state_index(),
                space.num_states()
            ));
        }
        if obs.iter().zip(b.observation()).any(|(p, q)| p.to_bits() != q.to_bits()) {
            return Err(format!(
                "step {t}: two copies stepped alike diverged (not deterministic)"
            ));
        }
    }
    Ok(())
}

/// Checks that a reward function is pure (same transition, same outcome) and that its reward is
/// one of two values with success the higher, on the given transitions.
pub fn check_reward<R: RewardFunction + ?Sized>(r: &R, transitions: &[(Vec<f64>, Vec<f64>)]) -> Result<(), String> {
    let mut success_reward = None;
    let mut fail_reward = None;
    for (i, (p, c)) in transitions.iter().enumerate() {
        let o1 = r.evaluate(p, c);
        let o2 = r.evaluate(p, c);
        if o1 != o2 {
            return Err(format!("transition {i}: two evaluations differ"));
        }
        let slot = if o1.success {
            &mut success_reward
        } else {
            &mut fail_reward
        };
        if let Some(v) = *slot {
            if v != o1.reward {
                return Err(format!(
                    "transition {i}: reward {} differs from earlier {}",
                    o1.reward, v
                ));
            }
        }
        *slot = Some(o1.reward);
    }
    if let (Some(s), Some(f)) = (success_reward, fail_reward) {
        if f >= s || f.is_nan() || s.is_nan() {
            return Err(format!("failure reward {f} is not below success reward {s}"));
        }
    }
    Ok(())
}

/// Sutton & Barto's Dyna maze (Figure 8.2): a 9 × 6 grid with walls, start at (0, 2), goal at
/// (8, 0); actions up, down, right, left; reward 1 on reaching the goal, 0 otherwise. The
/// observation is the cell `(x, y)`.
#[derive(Debug, Clone)]
pub struct DynaMaze {
    pos: (i32, i32),
    obs: [f64; 2],
    space: StateSpace,
}

impl DynaMaze {
    /// Columns.
    pub const WIDTH: i32 = 9;
    /// Rows.
    pub const HEIGHT: i32 = 6;
    /// Start cell `(x, y)`.
    pub const START: (i32, i32) = (0, 2);
    /// Goal cell `(x, y)`.
    pub const GOAL: (i32, i32) = (8, 0);
    const WALLS: [(i32, i32); 7] = [(2, 1), (2, 2), (2, 3), (5, 4), (7, 0), (7, 1), (7, 2)];
    /// Steps of the shortest path from start to goal.
    pub const SHORTEST: usize = 14;

    /// The maze with the agent at the start.
    pub fn new() -> Self {
        let attr = |name: &str, n: i32| Attribute {
            name: name.into(),
            binning: Binning::Uniform {
                min: 0.0,
                max: n as f64,
                bins: n as u32,
            },
            angle: false,
        };
        let mut m = Self {
            pos: Self::START,
            obs: [0.0; 2],
            space: StateSpace {
                name: "dyna-maze".into(),
                attributes: vec![attr("x", Self::WIDTH), attr("y", Self::HEIGHT)],
            },
        };
        m.reset();
        m
    }

    /// Puts the agent back at the start.
    pub fn reset(&mut self) {
        self.pos = Self::START;
        self.sync();
    }

    fn sync(&mut self) {
        self.obs = [self.pos.0 as f64 + 0.5, self.pos.1 as f64 + 0.5];
    }

    /// Whether the agent is at the goal.
    pub fn at_goal(&self) -> bool {
        self.pos == Self::GOAL
    }
}

impl Default for DynaMaze {
    fn default() -> Self {
        Self::new()
    }
}

impl Environment for DynaMaze {
    fn num_actions(&self) -> usize {
        4
    }
    fn space(&self) -> &StateSpace {
        &self.space
    }
    fn observation(&self) -> &[f64] {
        &self.obs
    }
    fn step(&mut self, action: usize) {
        let (dx, dy) = [(0, -1), (0, 1), (1, 0), (-1, 0)][action];
        let n = (self.pos.0 + dx, self.pos.1 + dy);
        let inside = (0..Self::WIDTH).contains(&n.0) && (0..Self::HEIGHT).contains(&n.1);
        if inside && !Self::WALLS.contains(&n) {
            self.pos = n;
        }
        self.sync();
    }
    fn reset(&mut self) {
        DynaMaze::reset(self)
    }
}

// The tests of this module: tests/integration/check.rs.
