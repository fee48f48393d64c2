//! The stepper: motors, kinematics, collisions and sensing over one control period.
//!
//! State is kept apart from stepping (as in rapier's pipeline): a [`RobotState`] is plain,
//! serialisable data; a [`Simulator`] holds only the arena and the parameters and advances a state
//! by one control period. A run is a pure function of the arena, the parameters, the commands
//! and the seed of the generator passed in.
//!
//! One step:
//! 1. **Motors.** Each wheel's true speed follows its target through the [`MotorModel`] over the
//!    period; the encoder integrates the wheel angle and the *measured* speed is the count
//!    difference over the period (the mean speed, quantised to the encoder's resolution).
//! 2. **Kinematics.** The unicycle model is integrated exactly over the period: with constant
//!    wheel speeds the body follows a circular arc (a straight line when the speeds are equal).
//!    The period's mean wheel speeds are used, which is exact for the instantaneous motor and the
//!    odometry a real robot would compute otherwise. The heading's unit vector is rotated by the
//!    period's turn and carried in the state ([`ArcTurn`], [`Heading`]).
//!
//! **Why the step divides nothing and calls no `sin_cos`.** The step is one link in a serial
//! chain (step → state → action → step), so the latency of its operations is the trial's time.
//! Its divisions (the motor's mean, the turn rate, the series' coefficients, the sub-move count)
//! are multiplications by constants computed once (`StepConstants`) or a comparison, and the
//! heading is carried instead of recomputed: `goalrl bench sim` runs about 1.5× as many steps per
//! second as before (AMD EPYC, docs/PERFORMANCE.md). The encoder still divides, because its
//! counts have exact boundaries that commanded speeds hit. The values differ from the divided
//! ones in the last bit at most; the reproduction's Tables 1–4 are byte-identical, while the
//! rows whose rewards read the continuous state vector take other paths (docs/PERFORMANCE.md).
//! 3. **Collisions.** The disc is pushed out of every wall and obstacle it overlaps, along the
//!    contact normal, so it slides along surfaces; pushing straight into a wall leaves it in place
//!    while the wheels (and the encoders) keep turning. Moves longer than a quarter of the radius
//!    are split so the body cannot tunnel through thin walls.
//! 4. **Sensing.** Eight IR rays from their mounts against the shapes near the robot (a distance
//!    cull skips the rest, so an open arena costs almost nothing), the Webots lookup table for the
//!    raw value, a binary reading at the configured range; three ground sensors test the floor.

/// The most sub-moves one step is split into (see [`Simulator::step`]).
pub const MAX_SUB_MOVES: usize = 1_000;

use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::arena::Arena;
use crate::broad::FreeGrid;
use crate::error::SimError;
use crate::geometry::{wrap_angle, Vec2};
use crate::params::{EpuckParams, MotorModel};

/// Left and right wheel indices into [`RobotState::wheels`].
pub const LEFT: usize = 0;
/// Index of the right wheel in [`RobotState::wheels`].
pub const RIGHT: usize = 1;

/// One wheel: its command, its true speed and its encoder.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wheel {
    /// Commanded speed, rad/s (already clamped to the motor limit).
    pub target: f64,
    /// True speed at the end of the last period, rad/s.
    pub speed: f64,
    /// Wheel angle integrated since the start, rad.
    pub angle: f64,
    /// Encoder count at the end of the last period.
    pub counts: i64,
    /// Measured speed over the last period, rad/s: what the state reports.
    pub measured: f64,
}

/// What the sensors read at the current pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Readings {
    /// Distance from each IR sensor ps0..ps7 to the first surface along its ray, m
    /// (`f64::INFINITY` beyond the ray's length; serialised as `f64::MAX`, because JSON has
    /// no infinity).
    #[serde(with = "infinite_as_max")]
    pub ir_distance: [f64; 8],
    /// Raw IR values ps0..ps7 from the lookup table (noise included when enabled).
    pub ir_raw: [f64; 8],
    /// Binary IR readings: bit `i` is ps`i` within the binary range.
    pub ir_binary: u8,
    /// Ground sensors: bit 0 gs0 (left), bit 1 gs1 (centre), bit 2 gs2 (right); 1 = dark.
    pub ground: u8,
}

/// Serialises infinite distances as `f64::MAX`, so that a state survives a round trip through
/// JSON (no infinity) and TOML (no null) exactly.
mod infinite_as_max {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[f64; 8], s: S) -> Result<S::Ok, S::Error> {
        v.map(|x| if x.is_finite() { x } else { f64::MAX }).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 8], D::Error> {
        Ok(<[f64; 8]>::deserialize(d)?.map(|x| if x >= f64::MAX { f64::INFINITY } else { x }))
    }
}

impl Default for Readings {
    fn default() -> Self {
        Self {
            ir_distance: [f64::INFINITY; 8],
            ir_raw: [0.0; 8],
            ir_binary: 0,
            ground: 0,
        }
    }
}

impl Readings {
    /// Binary reading of IR sensor `ps` (0..8).
    #[inline]
    pub fn ir(&self, ps: usize) -> bool {
        self.ir_binary >> ps & 1 == 1
    }
    /// Ground sensor `gs` (0 left, 1 centre, 2 right) on a dark track.
    #[inline]
    pub fn dark(&self, gs: usize) -> bool {
        self.ground >> gs & 1 == 1
    }
}

/// The robot's full state: plain data, serialisable, restorable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Position x of the robot's centre, metres.
    pub x: f64,
    /// Position y of the robot's centre, metres.
    pub y: f64,
    /// Heading, rad, in `[-π, π]`.
    pub theta: f64,
    /// The wheels, `[LEFT]` and `[RIGHT]`.
    pub wheels: [Wheel; 2],
    /// What the sensors read at this pose.
    pub readings: Readings,
    /// Whether the last step was stopped or deflected by a wall or an obstacle.
    pub blocked: bool,
    /// Number of steps taken.
    pub steps: u64,
    /// The heading's unit vector as the last step left it (see [`Heading`]); serialised, so
    /// that a restored state steps as the original would.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[doc(hidden)] // public for tests/integration/sim.rs only, not part of the API
    pub heading: Option<Heading>,
}

/// The heading's unit vector `(sin θ, cos θ)` carried from one step to the next, valid for the θ
/// it was rotated to (a state without one, e.g. restored from a file written before there was
/// one, computes it).
///
/// Why: the step rotates the heading's unit vector by its turn ([`ArcTurn`]) and needs it again
/// at the start of the next step. Computing it again from θ took one `sin_cos` per step, 12.6 %
/// of `goalrl bench sim` (AMD EPYC, docs/PERFORMANCE.md). The carried vector is the rotated one,
/// within rounding of `(sin θ, cos θ)` (tested over 10⁶ steps); whoever sets `theta` (a user
/// placing the robot, a pose restored without it) invalidates it, because it is used only while
/// `theta` is bit for bit the one it was stored with.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct Heading {
    /// The θ the vector belongs to (NaN: none).
    theta: f64,
    sin: f64,
    cos: f64,
}

/// Bit for bit (so that a state with a NaN heading still equals its copy).
impl PartialEq for Heading {
    fn eq(&self, o: &Self) -> bool {
        [self.theta, self.sin, self.cos].map(f64::to_bits) == [o.theta, o.sin, o.cos].map(f64::to_bits)
    }
}

impl Heading {
    /// The vector of `theta` (`(sin, cos)`), computed or rotated to it.
    #[inline]
    fn new(theta: f64, (sin, cos): (f64, f64)) -> Self {
        Heading { theta, sin, cos }
    }

    /// The heading `theta`, its vector computed once (`theta.sin_cos()`), for placing the robot
    /// at it many times ([`RobotState::place`]) without computing it again.
    pub fn at(theta: f64) -> Self {
        Heading::new(theta, theta.sin_cos())
    }

    /// The angle, rad.
    pub fn theta(&self) -> f64 {
        self.theta
    }

    /// `(sin θ, cos θ)`: the carried vector when it belongs to `theta`, else computed.
    #[inline]
    fn of(carried: Option<Heading>, theta: f64) -> (f64, f64) {
        match carried {
            Some(h) if h.theta.to_bits() == theta.to_bits() => (h.sin, h.cos),
            _ => theta.sin_cos(),
        }
    }
}

/// Constants of [`Simulator::step`] computed once from the parameters, so that the step
/// multiplies where the formulas divide (except where a division's exact boundary matters: the
/// encoder's counts).
#[derive(Debug, Clone, Copy)]
struct StepConstants {
    /// The first-order motor's two factors for one period.
    motor: MotorConstants,
    /// `r / 2`: the body's speed per sum of wheel speeds.
    half_radius: f64,
    /// `r / L`: the body's turn rate per difference of wheel speeds.
    turn_per_speed: f64,
    /// The longest sub-move, a quarter of the body radius.
    quarter_radius: f64,
}

impl StepConstants {
    fn new(p: &EpuckParams) -> Self {
        StepConstants {
            motor: MotorConstants::new(p.motor.model, p.dt),
            half_radius: p.wheel_radius / 2.0,
            turn_per_speed: p.wheel_radius / p.axle_length,
            quarter_radius: 0.25 * p.body_radius,
        }
    }
}

impl RobotState {
    /// The robot's centre `(x, y)`.
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Puts the robot at `(x, y)` facing `heading`, keeping its vector: the same state as setting
    /// `x`, `y` and `theta` by hand, but [`Simulator::sense`] and [`Simulator::step`] then read
    /// the vector instead of computing `sin_cos` again (a map that places the robot at the same
    /// few headings millions of times, `goalrl::goals::opportunity`, spent a tenth of its time
    /// there).
    pub fn place(&mut self, x: f64, y: f64, heading: Heading) {
        self.x = x;
        self.y = y;
        self.theta = heading.theta;
        self.heading = Some(heading);
    }
}

/// Advances robot states in one arena with one set of parameters.
#[derive(Debug, Clone)]
pub struct Simulator {
    arena: Arena,
    params: EpuckParams,
    /// Ray directions in the robot frame (unit vectors).
    ir_dirs: [Vec2; 8],
    /// Distance from the centre within which a shape can be seen by some IR ray.
    sense_reach: f64,
    ray_max: f64,
    /// Raw value reported when nothing is within the ray's length.
    raw_far: f64,
    /// Encoder resolution, rad per count (0: not quantised).
    encoder_res: f64,
    /// The step's constants, computed once (see `StepConstants`).
    k: StepConstants,
    /// Where no collision and no IR reading can happen (the broad phase; `broad`).
    #[doc(hidden)] // public for tests/integration/sim.rs only, not part of the API
    pub grid: FreeGrid,
}

/// Mean and end speed of a wheel over a period of `dt` starting at `w0` with command `u`.
#[doc(hidden)] // public for tests/integration/sim.rs only, not part of the API
pub fn motor_response(model: MotorModel, w0: f64, u: f64, dt: f64) -> (f64, f64) {
    motor_response_with(model, MotorConstants::new(model, dt), w0, u, dt)
}

/// The first-order motor's factors for a period `dt`, computed once so that a step multiplies:
/// `e^(−dt/τ)` and `τ/dt · (1 − e^(−dt/τ))` (both 0 for the other models).
#[derive(Debug, Clone, Copy)]
struct MotorConstants {
    decay: f64,
    mean: f64,
}

impl MotorConstants {
    fn new(model: MotorModel, dt: f64) -> Self {
        match model {
            MotorModel::FirstOrder { tau } => {
                let decay = (-dt / tau).exp();
                MotorConstants {
                    decay,
                    mean: tau / dt * (1.0 - decay),
                }
            }
            _ => MotorConstants { decay: 0.0, mean: 0.0 },
        }
    }
}

/// [`motor_response`] with the first-order model's factors precomputed ([`MotorConstants`]).
#[inline]
fn motor_response_with(model: MotorModel, c: MotorConstants, w0: f64, u: f64, dt: f64) -> (f64, f64) {
    match model {
        MotorModel::Instantaneous => (u, u),
        MotorModel::FirstOrder { .. } => {
            // ω(t) = u + (ω0 − u)·e^(−t/τ); the mean over [0, dt] is u + (ω0 − u)·τ/dt·(1 − e^(−dt/τ)).
            let gap = w0 - u;
            (u + gap * c.mean, u + gap * c.decay)
        }
        MotorModel::AccelLimited { max_accel } => {
            let gap = u - w0;
            let t_reach = gap.abs() / max_accel;
            if t_reach >= dt {
                let end = w0 + gap.signum() * max_accel * dt;
                ((w0 + end) / 2.0, end)
            } else {
                let mean = ((w0 + u) / 2.0 * t_reach + u * (dt - t_reach)) / dt;
                (mean, u)
            }
        }
    }
}

/// `x.floor() as i64`, the same value for every `x` (NaN and the saturated ends included),
/// without the call: on x86-64 without SSE4.1 (the default target) `f64::floor` is a library call,
/// measured at 3 % of `goalrl bench sim` (AMD EPYC). Truncation rounds toward zero, so a negative
/// non-integer is one above its floor.
#[inline(always)]
#[doc(hidden)] // public for tests/integration/sim.rs only, not part of the API
pub fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    t.saturating_sub(((t as f64) > x) as i64)
}

/// `x.ceil() as usize` for the sub-move count, by the same reasoning as [`floor_i64`]: the same
/// value for every `x` (negative, NaN and huge ones saturate as `as` does).
#[inline(always)]
#[doc(hidden)] // public for tests/integration/sim.rs only, not part of the API
pub fn ceil_usize(x: f64) -> usize {
    let t = x as usize;
    t.saturating_add(((t as f64) < x) as usize)
}

/// Pose after moving for `dt` with constant wheel speeds: the exact unicycle arc.
///
/// `v = r(ωR + ωL)/2`, `w = r(ωR − ωL)/L`; for `w ≠ 0`
/// `x' = x + v/w (sin(θ + w dt) − sin θ)`, `y' = y − v/w (cos(θ + w dt) − cos θ)`.
///
/// This is the reference form, with two `sin_cos` per call; [`Simulator::step`] computes the
/// same arc with [`ArcTurn`] and one `sin_cos` per step (tested against this to 1e-12 m).
#[inline]
pub fn arc(x: f64, y: f64, theta: f64, v: f64, w: f64, dt: f64) -> (f64, f64, f64) {
    let dth = w * dt;
    if dth.abs() < 1e-9 {
        // Second-order expansion of the arc; exact to rounding for straight motion.
        let mid = theta + 0.5 * dth;
        let (s, c) = mid.sin_cos();
        (x + v * dt * c, y + v * dt * s, theta + dth)
    } else {
        let (s0, c0) = theta.sin_cos();
        let (s1, c1) = (theta + dth).sin_cos();
        let k = v / w;
        (x + k * (s1 - s0), y - k * (c1 - c0), theta + dth)
    }
}

/// One sub-move's turn `φ = w·h`, precomputed for the arc from a heading given as its unit vector
/// `(cos θ, sin θ)`: `sin φ / φ`, `(cos φ − 1) / φ`, and `sin φ`, `cos φ − 1` to rotate the heading.
///
/// Why: the exact arc needs `sin` and `cos` of the heading before and after the move. A profile of
/// the reproduction put `sincos` at 13 % of its time (three per step: two in the arc, one for the
/// sensors). The heading's unit vector is rotated instead, and the functions of the small turn
/// (|φ| ≤ 0.31 rad in a 64 ms step at full speed) come from their Taylor series, which
/// converge to rounding (the first omitted term below 1e-16 for |φ| ≤ 0.5), with the series'
/// coefficients as constants (no division at all) and need no division by `w`, so straight
/// motion is no special case. Larger turns (long control periods) use `sin_cos`. The rotated
/// vector is carried to the next step in the state ([`Heading`]), so a step needs no `sin_cos`
/// at all and still depends only on the state it starts from (a resumed run is the same run).
#[derive(Debug, Clone, Copy)]
pub struct ArcTurn {
    sinc: f64,
    cosc: f64,
    sin: f64,
    cosm1: f64,
}

impl ArcTurn {
    /// The turn `phi` (rad).
    #[inline]
    pub fn new(phi: f64) -> Self {
        let a = phi.abs();
        if a <= 0.5 {
            let x2 = phi * phi;
            let x4 = x2 * x2;
            // sin x / x = Σ (−1)^k x^2k / (2k+1)!, k = 0..6; (1 − cos x) / x² = Σ (−1)^k x^2k /
            // (2k+2)!, k = 0..6: the coefficients as constants (no division), summed in powers
            // of x⁴ so that the two chains are short.
            const S: [f64; 7] = [
                1.0,
                -1.0 / 6.0,
                1.0 / 120.0,
                -1.0 / 5_040.0,
                1.0 / 362_880.0,
                -1.0 / 39_916_800.0,
                1.0 / 6_227_020_800.0,
            ];
            const V: [f64; 7] = [
                1.0 / 2.0,
                -1.0 / 24.0,
                1.0 / 720.0,
                -1.0 / 40_320.0,
                1.0 / 3_628_800.0,
                -1.0 / 479_001_600.0,
                1.0 / 87_178_291_200.0,
            ];
            let series =
                |c: &[f64; 7]| (c[0] + c[1] * x2) + x4 * ((c[2] + c[3] * x2) + x4 * ((c[4] + c[5] * x2) + x4 * c[6]));
            let sinc = series(&S);
            let vers = series(&V);
            ArcTurn {
                sinc,
                cosc: -vers * phi,
                sin: sinc * phi,
                cosm1: -vers * x2,
            }
        } else {
            let (s, c) = phi.sin_cos();
            ArcTurn {
                sinc: s / phi,
                cosc: (c - 1.0) / phi,
                sin: s,
                cosm1: c - 1.0,
            }
        }
    }

    /// The arc of length `l = v·h` from `(x, y)` with heading `(c, s)`: the new position and
    /// heading. `x' = x + l (c·sinc φ + s·cosc φ)`, `y' = y + l (s·sinc φ − c·cosc φ)` — the exact
    /// arc of [`arc`], rewritten without `v / w`.
    #[inline]
    pub fn apply(&self, x: f64, y: f64, c: f64, s: f64, l: f64) -> (f64, f64, f64, f64) {
        let nx = x + l * (c * self.sinc + s * self.cosc);
        let ny = y + l * (s * self.sinc - c * self.cosc);
        let nc = c + (c * self.cosm1 - s * self.sin);
        let ns = s + (s * self.cosm1 + c * self.sin);
        (nx, ny, nc, ns)
    }
}

impl Simulator {
    /// A simulator for `arena` with checked `params`.
    pub fn new(arena: Arena, params: EpuckParams) -> Result<Self, SimError> {
        params.check().map_err(|(field, problem)| SimError::Invalid {
            origin: "robot parameters".into(),
            field,
            problem,
            fix: "see EpuckParams' documentation for the valid range".into(),
        })?;
        let ir_dirs = params.ir.mounts.map(|m| Vec2::new(m.heading.cos(), m.heading.sin()));
        let ray_max = params.ir.max_range();
        let mount_r = params.ir.mounts.iter().map(|m| m.pos.norm()).fold(0.0, f64::max);
        let raw_far = params.ir.raw_value(f64::INFINITY);
        let encoder_res = if params.motor.encoder_steps_per_rev > 0 {
            std::f64::consts::TAU / params.motor.encoder_steps_per_rev as f64
        } else {
            0.0
        };
        let grid = FreeGrid::new(&arena, params.body_radius, mount_r + ray_max);
        let k = StepConstants::new(&params);
        Ok(Self {
            k,
            grid,
            arena,
            sense_reach: mount_r + ray_max,
            ray_max,
            raw_far,
            encoder_res,
            ir_dirs,
            params,
        })
    }

    /// The arena the robot moves in.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// The robot's parameters.
    pub fn params(&self) -> &EpuckParams {
        &self.params
    }

    /// The robot at the arena's start pose, wheels stopped, sensors read.
    pub fn initial_state(&self) -> RobotState {
        let (x, y, theta) = self.arena.start;
        let mut s = RobotState {
            x,
            y,
            theta: wrap_angle(theta),
            wheels: [Wheel::default(); 2],
            readings: Readings::default(),
            blocked: false,
            steps: 0,
            heading: None,
        };
        s.heading = Some(Heading::at(s.theta));
        self.sense_noiseless(&mut s);
        s
    }

    /// Advances `state` by one control period with wheel commands (rad/s, clamped to the motor
    /// limit). `rng` is drawn from only when noise is enabled.
    pub fn step<R: Rng + ?Sized>(&self, state: &mut RobotState, left: f64, right: f64, rng: &mut R) {
        let p = &self.params;
        let k = &self.k;
        let dt = p.dt;
        let ground_speed = self.motors(state, left, right, rng);
        let v = k.half_radius * (ground_speed[RIGHT] + ground_speed[LEFT]);
        let w = k.turn_per_speed * (ground_speed[RIGHT] - ground_speed[LEFT]);

        // Split long moves so that no sub-move exceeds a quarter of the body radius. Checked
        // parameters keep a step under 100 radii (400 sub-moves, `EpuckParams::check`); the cap
        // keeps a wild noise sample from splitting one step into billions.
        let dist = (v * dt).abs();
        // One sub-move unless the path is longer than a quarter radius: `dist ≤ q` is exactly
        // `⌈dist / q⌉ ≤ 1` (division rounds monotonically and q / q = 1), so the usual step
        // skips the division and every step gets the count the division gives.
        let n_sub = if dist <= k.quarter_radius {
            1
        } else {
            ceil_usize(dist / k.quarter_radius).clamp(1, MAX_SUB_MOVES)
        };
        let h = if n_sub == 1 { dt } else { dt / n_sub as f64 };
        let mut blocked = false;
        let (mut x, mut y) = (state.x, state.y);
        // The heading's unit vector: carried from the last step when θ is the one it was
        // rotated to (no sin_cos), else computed from θ (see `Heading`); rotated per sub-move.
        let (mut s, mut c) = Heading::of(state.heading, state.theta);
        let turn = ArcTurn::new(w * h);
        for _ in 0..n_sub {
            let (nx, ny, nc, ns) = turn.apply(x, y, c, s, v * h);
            let to = Vec2::new(nx, ny);
            // The broad phase (`broad`): where the grid proves no overlap, `resolve` returns `to`.
            let (q, hit) = if self.grid.body_free(to) {
                (to, false)
            } else {
                self.resolve(Vec2::new(x, y), to)
            };
            blocked |= hit;
            x = q.x;
            y = q.y;
            (c, s) = (nc, ns);
        }
        state.x = x;
        state.y = y;
        state.theta = wrap_angle(state.theta + w * h * n_sub as f64);
        state.heading = Some(Heading::new(state.theta, (s, c)));
        state.blocked = blocked;
        state.steps += 1;
        self.read_sensors(state, (s, c), Some(rng));
    }

    /// Step 1, the motors: each wheel's target (clamped), true speed and encoder over the period;
    /// the mean speeds that move the body (with the slip noise, when enabled).
    #[inline(always)]
    fn motors<R: Rng + ?Sized>(&self, state: &mut RobotState, left: f64, right: f64, rng: &mut R) -> [f64; 2] {
        let p = &self.params;
        let k = &self.k;
        let dt = p.dt;
        let max = p.motor.max_speed;
        let mut ground_speed = [0.0; 2];
        for (i, cmd) in [left, right].into_iter().enumerate() {
            let w = &mut state.wheels[i];
            w.target = if cmd.is_nan() { 0.0 } else { cmd.clamp(-max, max) };
            let (mean, end) = motor_response_with(p.motor.model, k.motor, w.speed, w.target, dt);
            w.speed = end;
            w.angle += mean * dt;
            if self.encoder_res > 0.0 {
                // Divided, not multiplied by an inverse: a wheel commanded to a simple fraction
                // of π lands exactly on a count (π/2 rad/s for 64 ms: 16 counts of 2π/1000),
                // and `angle · (1/res)` rounds that to 15.999….
                let counts = floor_i64(w.angle / self.encoder_res);
                w.measured = (counts - w.counts) as f64 * self.encoder_res / dt;
                w.counts = counts;
            } else {
                w.measured = mean;
            }
            ground_speed[i] = mean;
        }
        if p.motor.speed_noise_sd > 0.0 {
            let n = Normal::new(0.0, p.motor.speed_noise_sd).expect("checked sd");
            for g in &mut ground_speed {
                *g += n.sample(rng);
            }
        }
        ground_speed
    }

    /// Pushes a disc moved from `from` (free) to `to` out of all geometry; returns the free
    /// position and whether any contact occurred.
    fn resolve(&self, from: Vec2, to: Vec2) -> (Vec2, bool) {
        let rad = self.params.body_radius;
        let a = &self.arena;
        let mut p = to;
        let mut hit = false;
        for _ in 0..6 {
            let mut moved = false;
            for s in &a.segments {
                let c = s.closest_point(p);
                let d = p - c;
                let d2 = d.norm2();
                if d2 < rad * rad {
                    let dn = d2.sqrt();
                    if dn < 1e-12 {
                        return (from, true);
                    }
                    p = c + d * (rad / dn);
                    moved = true;
                }
            }
            for c in &a.cylinders {
                let d = p - c.c;
                let min = rad + c.r;
                let d2 = d.norm2();
                if d2 < min * min {
                    let dn = d2.sqrt();
                    if dn < 1e-12 {
                        return (from, true);
                    }
                    p = c.c + d * (min / dn);
                    moved = true;
                }
            }
            for e in &a.enclosures {
                let d = p - e.c;
                let max = e.r - rad;
                if d.norm2() > max * max {
                    p = e.c + d * (max / d.norm());
                    moved = true;
                }
            }
            if !moved {
                return (p, hit);
            }
            hit = true;
        }
        // Still overlapping after the iterations (a gap narrower than the body): stay put.
        if self.overlaps(p) {
            (from, true)
        } else {
            (p, true)
        }
    }

    /// Whether the body at `p` overlaps any geometry (with a tolerance for rounding).
    pub fn overlaps(&self, p: Vec2) -> bool {
        let rad = self.params.body_radius - 1e-9;
        self.arena.clearance(p).is_some_and(|c| c < rad)
    }

    #[doc(hidden)] // public for tests/integration/sim.rs only, not part of the API
    pub fn sense_noiseless(&self, state: &mut RobotState) {
        // As `sense` reads the heading: the carried vector when it is this θ's.
        self.read_sensors(
            state,
            Heading::of(state.heading, state.theta),
            None::<&mut crate::SimRng>,
        );
    }

    /// Reads all sensors at the current pose (noise drawn from `rng` when enabled).
    pub fn sense<R: Rng + ?Sized>(&self, state: &mut RobotState, rng: &mut R) {
        // The heading the last step read its sensors with, when it carried one for this θ.
        self.read_sensors(state, Heading::of(state.heading, state.theta), Some(rng));
    }

    /// Reads the sensors with the heading's `(sin θ, cos θ)` given (the step has it already).
    ///
    /// One piece: the simulator's hot path (every step casts all eight rays), read top to bottom
    /// as four stages (cull the shapes within reach, cast each ray against them, add the IR
    /// noise, read the ground sensors) that share the cull lists and the borrowed readings;
    /// split, they would only pass those around, and the inner ray loop must stay as it is.
    fn read_sensors<R: Rng + ?Sized>(&self, state: &mut RobotState, (s, c): (f64, f64), rng: Option<&mut R>) {
        let a = &self.arena;
        let p = state.position();
        let reach2 = self.sense_reach * self.sense_reach;
        let rmax = self.ray_max;

        // Cull: only shapes within reach of some ray are tested (fixed-size lists, no allocation).
        let mut near_seg = [0u16; 64];
        let mut n_seg = 0;
        let mut all_seg = false;
        // The broad phase: where the grid proves nothing is within reach, the cull finds nothing.
        let free = self.grid.sense_free(p);
        let segments = if free { &a.segments[..0] } else { &a.segments[..] };
        for (i, sg) in segments.iter().enumerate() {
            if sg.dist2(p) <= reach2 {
                if n_seg == near_seg.len() {
                    all_seg = true;
                    break;
                }
                near_seg[n_seg] = i as u16;
                n_seg += 1;
            }
        }
        let near_cyl = !free
            && a.cylinders.iter().any(|cy| {
                let lim = self.sense_reach + cy.r;
                (p - cy.c).norm2() <= lim * lim
            });
        let near_enc = !free
            && a.enclosures.iter().any(|e| {
                let lim = (e.r - self.sense_reach).max(0.0);
                (p - e.c).norm2() >= lim * lim
            });

        let r = &mut state.readings;
        r.ir_binary = 0;
        let any = n_seg > 0 || all_seg || near_cyl || near_enc;
        if !any {
            r.ir_distance = [f64::INFINITY; 8];
            r.ir_raw = [self.raw_far; 8];
        }
        for i in (0..8).filter(|_| any) {
            let m = &self.params.ir.mounts[i];
            let o = p + m.pos.rotate(c, s);
            let dir = self.ir_dirs[i].rotate(c, s);
            let mut best = f64::INFINITY;
            if all_seg {
                for sg in &a.segments {
                    if let Some(t) = sg.ray(o, dir, rmax) {
                        best = best.min(t);
                    }
                }
            } else {
                for &k in &near_seg[..n_seg] {
                    if let Some(t) = a.segments[k as usize].ray(o, dir, rmax) {
                        best = best.min(t);
                    }
                }
            }
            if near_cyl {
                for cy in &a.cylinders {
                    if let Some(t) = cy.ray_outside(o, dir, rmax) {
                        best = best.min(t);
                    }
                }
            }
            if near_enc {
                for e in &a.enclosures {
                    if let Some(t) = e.ray_inside(o, dir, rmax) {
                        best = best.min(t);
                    }
                }
            }
            r.ir_distance[i] = best;
            r.ir_raw[i] = if best.is_finite() {
                self.params.ir.raw_value(best)
            } else {
                self.raw_far
            };
            if best < self.params.ir.binary_range {
                r.ir_binary |= 1 << i;
            }
        }
        if let Some(rng) = rng {
            if self.params.ir.noise_rel_sd > 0.0 {
                let n = Normal::new(0.0, self.params.ir.noise_rel_sd).expect("checked sd");
                for v in &mut r.ir_raw {
                    *v = (*v * (1.0 + n.sample(rng))).max(0.0);
                }
            }
        }

        r.ground = 0;
        if !a.tracks.is_empty() {
            for (i, g) in self.params.ground_mounts.iter().enumerate() {
                if a.is_dark(p + g.rotate(c, s)) {
                    r.ground |= 1 << i;
                }
            }
        }
    }
}

// The tests of this module: tests/integration/sim.rs.
