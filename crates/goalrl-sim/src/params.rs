//! The robot's parameters, each default with its source.
//!
//! Geometry and sensor figures are those of the e-puck model shipped with Webots
//! (`E-puck.proto`, cyberbotics/webots, `projects/robots/gctronic/e-puck/protos`), which the
//! paper's experiments ran on. The motor model and the control period are not in the paper; the
//! defaults are this project's choice and `docs/REPRODUCTION.md` gives the evidence for them.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::geometry::Vec2;

/// One IR proximity sensor: where it sits on the body and where it looks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IrMount {
    /// Position in the robot frame (x forward, y left), metres.
    pub pos: Vec2,
    /// Direction of the ray, radians counter-clockwise from forward.
    pub heading: f64,
}

const fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

/// The eight e-puck IR sensors ps0..ps7 (Webots `E-puck.proto`).
pub const EPUCK_IR_MOUNTS: [IrMount; 8] = [
    IrMount {
        pos: Vec2::new(0.030, -0.010),
        heading: deg(-17.2),
    }, // ps0 front-right
    IrMount {
        pos: Vec2::new(0.022, -0.025),
        heading: deg(-45.9),
    }, // ps1
    IrMount {
        pos: Vec2::new(0.000, -0.031),
        heading: deg(-90.0),
    }, // ps2 right
    IrMount {
        pos: Vec2::new(-0.030, -0.015),
        heading: deg(-151.5),
    }, // ps3 rear-right
    IrMount {
        pos: Vec2::new(-0.030, 0.015),
        heading: deg(151.2),
    }, // ps4 rear-left
    IrMount {
        pos: Vec2::new(0.000, 0.031),
        heading: deg(90.0),
    }, // ps5 left
    IrMount {
        pos: Vec2::new(0.022, 0.025),
        heading: deg(45.8),
    }, // ps6
    IrMount {
        pos: Vec2::new(0.030, 0.010),
        heading: deg(17.1),
    }, // ps7 front-left
];

/// The e-puck IR lookup table of the Webots model: (distance from the sensor in m, raw value).
/// Linear between rows; beyond the last row the reading stays at the last value.
pub const EPUCK_IR_LOOKUP: [(f64, f64); 10] = [
    (0.0, 4095.0),
    (0.005, 2133.0),
    (0.01, 1466.0),
    (0.015, 601.0),
    (0.02, 384.0),
    (0.03, 235.0),
    (0.04, 158.0),
    (0.05, 120.0),
    (0.06, 104.0),
    (0.07, 67.0),
];

/// The three ground sensors gs0 (left), gs1 (centre), gs2 (right), robot frame (Webots model).
pub const EPUCK_GROUND_MOUNTS: [Vec2; 3] = [Vec2::new(0.030, 0.010), Vec2::new(0.030, 0.0), Vec2::new(0.030, -0.010)];

/// How the measured wheel speed follows the commanded (target) speed.
///
/// The action sets a target speed; the wheel's true speed follows it through one of these models
/// during the control period, and the state reports the *measured* speed: wheel-encoder counts
/// over the period divided by its length, i.e. the mean speed over the period. With the
/// instantaneous model and δ = π/2 the measured speed takes only a few values; with a lag, speeds
/// take intermediate values and two wheels can change in one step, as in the paper's goals
/// (Table 1 lists goals with speeds such as 0.2, 1.4 and 2.4 rad/s, not multiples of δ; see
/// docs/REPRODUCTION.md for the choice of model).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum MotorModel {
    /// The wheel takes the target speed at once.
    Instantaneous,
    /// First-order lag: `dω/dt = (target − ω) / tau`, integrated exactly over the period.
    FirstOrder {
        /// Time constant, seconds (> 0).
        tau: f64,
    },
    /// The wheel accelerates toward the target at a constant rate until it reaches it.
    AccelLimited {
        /// Maximum angular acceleration, rad/s² (> 0).
        max_accel: f64,
    },
}

impl Default for MotorModel {
    /// First-order lag with τ = 0.1 s: see `docs/REPRODUCTION.md` ("motor model") for the
    /// evidence (the random-walk experience clusters into wheel-speed goals like the paper's).
    fn default() -> Self {
        MotorModel::FirstOrder { tau: 0.1 }
    }
}

/// Motor and encoder parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotorParams {
    /// Response of the true wheel speed to the target (default: first-order, τ = 0.1 s).
    pub model: MotorModel,
    /// Hardware speed limit, rad/s; targets are clamped to `[-max_speed, max_speed]`
    /// (default 6.28: Webots `E-puck.proto` maxVelocity, e-puck1).
    pub max_speed: f64,
    /// Encoder steps per wheel revolution; `0` disables quantisation of the measured speed
    /// (default 1000: the e-puck's stepper motors, 20 steps × 50:1 gearing, GCtronic docs).
    pub encoder_steps_per_rev: u32,
    /// Standard deviation of zero-mean Gaussian noise added to each wheel's true speed every
    /// period, rad/s, modelling slip (default 0: off).
    pub speed_noise_sd: f64,
}

impl Default for MotorParams {
    fn default() -> Self {
        Self {
            model: MotorModel::default(),
            // 6.28 as written in the proto, not 2π.
            #[allow(clippy::approx_constant)]
            max_speed: 6.28,
            encoder_steps_per_rev: 1000,
            speed_noise_sd: 0.0,
        }
    }
}

/// IR proximity sensor parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IrParams {
    /// Sensor mounts ps0..ps7 (default: Webots `E-puck.proto`).
    pub mounts: [IrMount; 8],
    /// Distance → raw value table (default: Webots `E-puck.proto`).
    pub lookup: Vec<(f64, f64)>,
    /// The binary reading is 1 when an obstacle is closer than this to the sensor, metres
    /// (default 0.06: the paper's "sensor range of e-puck 0.06m", Section 4.1).
    pub binary_range: f64,
    /// Standard deviation of Gaussian noise on the raw value, as a fraction of it
    /// (default 0: off; Webots' table has a noise column, the paper does not mention noise).
    pub noise_rel_sd: f64,
}

impl Default for IrParams {
    fn default() -> Self {
        Self {
            mounts: EPUCK_IR_MOUNTS,
            lookup: EPUCK_IR_LOOKUP.to_vec(),
            binary_range: 0.06,
            noise_rel_sd: 0.0,
        }
    }
}

impl IrParams {
    /// The furthest a ray needs to look: the end of the table or the binary range.
    pub fn max_range(&self) -> f64 {
        let table = self.lookup.last().map_or(0.0, |r| r.0);
        table.max(self.binary_range)
    }

    /// Raw value at a distance, by linear interpolation in the lookup table (checked: distances
    /// strictly increasing); the first value at or before the table's first distance, the last
    /// beyond its end (NaN too).
    ///
    /// The entry that ends the distance's interval is found by counting the entries before it,
    /// a compare and an add per entry, rather than by a loop that stops there: which entry that
    /// is changes from ray to ray, so the loop's exit was a mispredicted branch. Measured with
    /// `goalrl bench learn` (AMD EPYC, docs/PERFORMANCE.md): 7 % of the step without planning
    /// before. The same interpolation, so the same value bit for bit (tested against the loop).
    #[inline]
    pub fn raw_value(&self, dist: f64) -> f64 {
        let t = &self.lookup;
        if dist.is_nan() {
            return t[t.len() - 1].1;
        }
        let j = t.iter().map(|r| (r.0 < dist) as usize).sum::<usize>();
        if j == 0 {
            return t[0].1;
        }
        if j == t.len() {
            return t[j - 1].1;
        }
        let ((d0, v0), (d1, v1)) = (t[j - 1], t[j]);
        v0 + (v1 - v0) * (dist - d0) / (d1 - d0)
    }
}

/// All the e-puck's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EpuckParams {
    /// Body radius, m (default 0.037: Webots `E-puck.proto`).
    pub body_radius: f64,
    /// Wheel radius, m (default 0.020: Webots `E-puck.proto`; GCtronic's documentation says
    /// 0.0205).
    pub wheel_radius: f64,
    /// Distance between the wheels, m (default 0.052: Webots `E-puck.proto`).
    pub axle_length: f64,
    /// Control period: one agent step, seconds (default 0.064: two of the 32 ms basic time steps
    /// of Webots' e-puck worlds, the `TIME_STEP 64` of Webots' e-puck example controllers; see
    /// `docs/REPRODUCTION.md`).
    pub dt: f64,
    /// How the wheels follow their target speeds.
    pub motor: MotorParams,
    /// The IR proximity sensors.
    pub ir: IrParams,
    /// Ground sensor positions gs0 (left), gs1 (centre), gs2 (right) in the robot frame
    /// (default: Webots `E-puck.proto` ground sensors module).
    pub ground_mounts: [Vec2; 3],
}

impl Default for EpuckParams {
    fn default() -> Self {
        Self {
            body_radius: 0.037,
            wheel_radius: 0.020,
            axle_length: 0.052,
            dt: 0.064,
            motor: MotorParams::default(),
            ir: IrParams::default(),
            ground_mounts: EPUCK_GROUND_MOUNTS,
        }
    }
}

impl EpuckParams {
    /// The largest turn rate the body can reach with wheels at ±`wheel_speed`, rad/s.
    pub fn max_turn_rate(&self, wheel_speed: f64) -> f64 {
        2.0 * self.wheel_radius * wheel_speed / self.axle_length
    }

    /// Checks every field; returns the first problem as `(field, message)`.
    pub fn check(&self) -> Result<(), (String, String)> {
        self.check_ranges()?;
        self.check_step()?;
        self.check_mounts()?;
        self.check_lookup()
    }

    /// Each number in its range: sizes, times and speeds > 0, noise ≥ 0, a lookup table of at
    /// least two rows.
    fn check_ranges(&self) -> Result<(), (String, String)> {
        positive("body_radius", self.body_radius)?;
        positive("wheel_radius", self.wheel_radius)?;
        positive("axle_length", self.axle_length)?;
        positive("dt", self.dt)?;
        positive("motor.max_speed", self.motor.max_speed)?;
        non_negative("motor.speed_noise_sd", self.motor.speed_noise_sd)?;
        match self.motor.model {
            MotorModel::Instantaneous => {}
            MotorModel::FirstOrder { tau } => positive("motor.model.tau", tau)?,
            MotorModel::AccelLimited { max_accel } => positive("motor.model.max_accel", max_accel)?,
        }
        positive("ir.binary_range", self.ir.binary_range)?;
        non_negative("ir.noise_rel_sd", self.ir.noise_rel_sd)?;
        if self.ir.lookup.len() < 2 {
            return Err(("ir.lookup".into(), "needs at least two rows".into()));
        }
        Ok(())
    }

    /// A step is a step of a robot: it moves the body at most 100 body radii, and the speed
    /// noise is at most ten times the top speed.
    fn check_step(&self) -> Result<(), (String, String)> {
        // (All factors are checked finite and positive above; an overflowing product is inf.)
        // A step moves the body at most max_speed × wheel_radius × dt (plus noise); beyond 100
        // body radii a step is no longer a step of a robot (the e-puck moves 0.004 m, a tenth of
        // its radius), and collision handling would split it into thousands of sub-moves.
        let reach = self.motor.max_speed * self.wheel_radius * self.dt;
        if reach > 100.0 * self.body_radius {
            return Err((
                "wheel_radius".into(),
                format!(
                    "with motor.max_speed {} rad/s and dt {} s moves the robot {reach:e} m a step, more than \
                     100 body radii ({} m)",
                    self.motor.max_speed,
                    self.dt,
                    100.0 * self.body_radius
                ),
            ));
        }
        if self.motor.speed_noise_sd > 10.0 * self.motor.max_speed {
            return Err((
                "motor.speed_noise_sd".into(),
                format!(
                    "is {}, more than ten times motor.max_speed ({})",
                    self.motor.speed_noise_sd, self.motor.max_speed
                ),
            ));
        }
        Ok(())
    }

    /// Every IR and ground sensor on the body, and every IR heading finite.
    fn check_mounts(&self) -> Result<(), (String, String)> {
        for (i, m) in self.ir.mounts.iter().enumerate() {
            self.on_body(format!("ir.mounts[{i}].pos"), m.pos)?;
            if !m.heading.is_finite() {
                return Err((
                    format!("ir.mounts[{i}].heading"),
                    format!("must be a finite angle, got {}", m.heading),
                ));
            }
        }
        for (i, g) in self.ground_mounts.iter().enumerate() {
            self.on_body(format!("ground_mounts[{i}]"), *g)?;
        }
        Ok(())
    }

    /// Sensors sit on the body: a mount far off it (1e9 m) or NaN would cast rays from
    /// nowhere and defeat the distance cull. Within 10 body radii of the centre.
    fn on_body(&self, name: String, p: Vec2) -> Result<(), (String, String)> {
        let r = 10.0 * self.body_radius;
        if p.x.is_finite() && p.y.is_finite() && p.norm() <= r {
            Ok(())
        } else {
            Err((
                name,
                format!(
                    "is ({}, {}): a sensor must sit within {r} m (10 body radii) of the centre",
                    p.x, p.y
                ),
            ))
        }
    }

    /// The IR lookup table's distances finite and strictly increasing, its values finite.
    fn check_lookup(&self) -> Result<(), (String, String)> {
        for w in self.ir.lookup.windows(2) {
            let increasing = w[0].0 < w[1].0 && w[0].0.is_finite() && w[1].0.is_finite();
            if !increasing || !w[1].1.is_finite() || !w[0].1.is_finite() {
                return Err((
                    "ir.lookup".into(),
                    "distances must be finite and strictly increasing".into(),
                ));
            }
        }
        Ok(())
    }
}

/// Field `name`'s value `v` is a finite number > 0.
fn positive(name: &str, v: f64) -> Result<(), (String, String)> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((name.to_string(), format!("must be a finite number > 0, got {v}")))
    }
}

/// Field `name`'s value `v` is a finite number ≥ 0.
fn non_negative(name: &str, v: f64) -> Result<(), (String, String)> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err((name.to_string(), format!("must be a finite number >= 0, got {v}")))
    }
}

// The tests of this module: tests/integration/params.rs.
