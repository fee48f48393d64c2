//! Metrics M1–M7 (the paper's Section 3), computed online in one pass, and their aggregation.
//!
//! Over the `T` steps of a trial, with "success" meaning the reward was σ and a *period* a
//! maximal run of consecutive successes:
//!
//! - **M1** — number of periods lasting two or more steps. The paper's formula reads "count t
//!   with r_t = 1 and r_{t−1} = 1", which counts *steps*; but its tables satisfy M1 ≤ J = M2/M3
//!   (e.g. Table 1, G1: M2 = 493, M3 = 14, so J ≈ 35, and M1 = 37 ± 8), which only holds when M1
//!   counts *periods*. The project follows the tables (see docs/DEFINITIONS.md). The step count is kept as
//!   [`Metrics::consecutive_steps`].
//! - **M2** — number of success steps (Eq. after Section 3.1's second bullet).
//! - **M3** — `M2 / J`, `J` the number of periods (a success after a non-success, or at t = 1);
//!   0 when `J = 0`.
//! - **M4** — length of the longest period.
//! - **M5** — `100 · M2 / T` (approach, avoidance).
//! - **M6** — `100 · M1 / T` (approach, avoidance).
//! - **M7** — number of steps with `d(S_t, G) < ρ` (avoidance: failures to avoid).

use serde::{Deserialize, Serialize};

/// The metric names, in order.
pub const NAMES: [&str; 7] = ["M1", "M2", "M3", "M4", "M5", "M6", "M7"];

/// One of the paper's seven metrics (Section 3), named as the paper does; defined in the
/// module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Metric {
    /// Periods lasting two or more steps.
    M1,
    /// Success steps.
    M2,
    /// Mean period length, `M2 / J`.
    M3,
    /// Longest period.
    M4,
    /// `100 · M2 / T`.
    M5,
    /// `100 · M1 / T`.
    M6,
    /// Steps within ρ of the goal.
    M7,
}

impl Metric {
    /// All seven, in order.
    pub const ALL: [Metric; 7] = [
        Metric::M1,
        Metric::M2,
        Metric::M3,
        Metric::M4,
        Metric::M5,
        Metric::M6,
        Metric::M7,
    ];

    /// The metric's name, `M1`…`M7`.
    pub fn as_str(self) -> &'static str {
        NAMES[self as usize]
    }

    /// The metric named `name` (`M1`…`M7`).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.as_str() == name)
    }
}

impl std::fmt::Display for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One trial's metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Metrics {
    /// M1: periods of two or more consecutive successes.
    pub m1: f64,
    /// M2: steps rewarded σ.
    pub m2: f64,
    /// M3: mean period length, M2 / J.
    pub m3: f64,
    /// M4: longest period, steps.
    pub m4: f64,
    /// M5: 100 · M2 / T, percent.
    pub m5: f64,
    /// M6: 100 · M1 / T, percent.
    pub m6: f64,
    /// M7: steps with d(S_t, G) < ρ.
    pub m7: f64,
    /// Steps `t` with successes at both `t` and `t − 1` (the paper's literal M1 formula).
    pub consecutive_steps: f64,
    /// Number of periods J.
    pub periods: f64,
}

impl Metrics {
    /// A metric's value.
    pub fn value(&self, m: Metric) -> f64 {
        match m {
            Metric::M1 => self.m1,
            Metric::M2 => self.m2,
            Metric::M3 => self.m3,
            Metric::M4 => self.m4,
            Metric::M5 => self.m5,
            Metric::M6 => self.m6,
            Metric::M7 => self.m7,
        }
    }

    /// A metric's value by name (`M1`…`M7`).
    pub fn get(&self, name: &str) -> Option<f64> {
        Metric::parse(name).map(|m| self.value(m))
    }
}

/// Accumulates the metrics step by step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MetricsAccumulator {
    steps: u64,
    successes: u64,
    periods: u64,
    long_periods: u64,
    consecutive: u64,
    run: u64,
    longest: u64,
    within: u64,
}

impl MetricsAccumulator {
    /// Records one step: whether the reward was σ and whether `d(S_t, G) < ρ`.
    #[inline]
    pub fn push(&mut self, success: bool, within: bool) {
        self.steps += 1;
        if success {
            self.successes += 1;
            self.run += 1;
            match self.run {
                1 => self.periods += 1,
                2 => {
                    self.long_periods += 1;
                    self.consecutive += 1;
                }
                _ => self.consecutive += 1,
            }
            self.longest = self.longest.max(self.run);
        } else {
            self.run = 0;
        }
        self.within += within as u64;
    }

    /// Steps pushed so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The metrics of the steps pushed so far.
    pub fn finish(&self) -> Metrics {
        let t = self.steps.max(1) as f64;
        let m2 = self.successes as f64;
        let m1 = self.long_periods as f64;
        Metrics {
            m1,
            m2,
            m3: if self.periods == 0 {
                0.0
            } else {
                m2 / self.periods as f64
            },
            m4: self.longest as f64,
            m5: 100.0 * m2 / t,
            m6: 100.0 * m1 / t,
            m7: self.within as f64,
            consecutive_steps: self.consecutive as f64,
            periods: self.periods as f64,
        }
    }
}

/// Mean, sample standard deviation and 95% confidence half-width of a set of values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1); 0 for one value.
    pub sd: f64,
    /// Half-width of the 95% confidence interval of the mean, Student's t.
    pub ci95: f64,
    /// The values summarised, in trial order.
    pub values: Vec<f64>,
}

/// Two-sided 97.5% quantiles of Student's t for 1..=30 degrees of freedom (standard tables).
const T975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
    2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
];

/// Student's t quantile for a 95% two-sided interval (normal approximation past 30 d.o.f.).
pub fn t975(dof: usize) -> f64 {
    match dof {
        0 => f64::NAN,
        d if d <= 30 => T975[d - 1],
        d => 1.96 + 2.4 / d as f64,
    }
}

impl Summary {
    /// The summary of `values` (all zero when empty).
    pub fn of(values: &[f64]) -> Summary {
        let n = values.len();
        if n == 0 {
            return Summary {
                mean: 0.0,
                sd: 0.0,
                ci95: 0.0,
                values: vec![],
            };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let ci95 = if n > 1 {
            t975(n - 1) * sd / (n as f64).sqrt()
        } else {
            0.0
        };
        Summary {
            mean,
            sd,
            ci95,
            values: values.to_vec(),
        }
    }
}

// The tests of this module: tests/integration/learn_metrics.rs.
