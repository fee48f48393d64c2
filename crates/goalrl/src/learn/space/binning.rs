//! How one attribute is discretised: the bins of the learning state (Section 4.4).
//!
//! Four kinds, written in a space file as `binning = { kind = "…", … }`:
//!
//! - `uniform` — `bins` equal bins over `[min, max]`, each represented by its centre. The
//!   paper's "discretized into nine values ranging from −π to π" read as nine equal bins of
//!   2π/9 = 0.70 (the default reading: a stopped wheel falls in the bin `[−0.35, 0.35)`, whose
//!   centre is 0, and full speed π in the top bin, whose centre is 2.79).
//! - `centred` — `values` equally spaced values from `min` to `max`, ends included, each the
//!   centre of its bin (the boundaries lie halfway between neighbours). The other reading of the
//!   same sentence: the nine values −π, −3π/4, …, π, so that a stopped wheel reads exactly 0 and
//!   full speed exactly π; the end bins are half as wide as the others, and for an angle −π and
//!   π are two values of one heading.
//! - `edges` — explicit boundaries `edges = [e0, e1, …, en]`, strictly increasing: `n` bins,
//!   each represented by its midpoint.
//! - `binary` — two bins, `value >= 0.5` is 1, represented by 0 and 1.
//!
//! Every kind sends values outside its range to the end bins, and NaN to bin 0, so that a
//! state vector always has a learning state. Numbers may be written as multiples of π in text
//! (`min = "-pi"`, `max = "3pi/4"`, `edges = ["-pi", 0, "pi"]`), since the paper's ranges are.
//!
//! The kinds are one enum rather than a trait: the index of a state is computed at every step
//! for every attribute, and a `match` over four arms inlines where a trait object would not;
//! the enum is also what the files deserialise into, with no registry.

use serde::{Deserialize, Deserializer, Serialize};
use std::f64::consts::PI;

use crate::error::{Error, Result};

/// How an attribute is discretised; see the module documentation for the four kinds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Binning {
    /// `bins` equal bins over `[min, max]`; values outside fall in the end bins.
    Uniform {
        /// Lower end of the first bin.
        #[serde(deserialize_with = "number")]
        min: f64,
        /// Upper end of the last bin.
        #[serde(deserialize_with = "number")]
        max: f64,
        /// Number of bins.
        bins: u32,
    },
    /// Two bins: `value >= 0.5` is 1.
    Binary,
    /// `values` equally spaced values from `min` to `max` (both included), each the centre of
    /// its bin: the boundaries lie halfway between neighbouring values.
    Centred {
        /// The first value.
        #[serde(deserialize_with = "number")]
        min: f64,
        /// The last value.
        #[serde(deserialize_with = "number")]
        max: f64,
        /// How many values (at least 2).
        values: u32,
    },
    /// Explicit boundaries, strictly increasing: `edges.len() − 1` bins, each represented by
    /// its midpoint. A value on a boundary belongs to the upper bin.
    Edges {
        /// The boundaries, first and last included.
        #[serde(deserialize_with = "numbers")]
        edges: Vec<f64>,
    },
}

impl Binning {
    /// The paper's binning of a wheel speed or θ: nine equal bins over `[-π, π]` (Section 4.4).
    pub const NINE: Binning = Binning::Uniform {
        min: -PI,
        max: PI,
        bins: 9,
    };

    /// Number of bins.
    pub fn bins(&self) -> u32 {
        match self {
            Binning::Uniform { bins, .. } => *bins,
            Binning::Binary => 2,
            Binning::Centred { values, .. } => *values,
            Binning::Edges { edges } => edges.len().saturating_sub(1) as u32,
        }
    }

    /// The bin of a value.
    #[inline]
    pub fn bin(&self, v: f64) -> u32 {
        match self {
            &Binning::Uniform { min, max, bins } => {
                let f = (v - min) / (max - min) * bins as f64;
                // NaN maps to bin 0 (`as` saturates); values at max fall in the last bin.
                (f.max(0.0) as u32).min(bins - 1)
            }
            Binning::Binary => (v >= 0.5) as u32,
            &Binning::Centred { min, max, values } => {
                let f = (v - min) / (max - min) * (values - 1) as f64 + 0.5;
                // Halfway between two values belongs to the upper one, as an edge does above.
                (f.max(0.0) as u32).min(values - 1)
            }
            // The number of inner boundaries at or below v (NaN: none).
            Binning::Edges { edges } => edges[1..edges.len() - 1].partition_point(|&e| e <= v) as u32,
        }
    }

    /// The value that stands for bin `k` in the learning state: the bin's centre (`min + (k +
    /// ½)·width` for uniform bins; the value itself for centred ones; the midpoint of its edges),
    /// and `k` itself (0 or 1) for binary attributes. The centre is the one choice that is
    /// symmetric in the bin and needs no data, where a mean of the experienced values would make
    /// the representative depend on the run.
    #[inline]
    pub fn representative(&self, k: u32) -> f64 {
        match self {
            &Binning::Uniform { min, max, bins } => min + (k as f64 + 0.5) * (max - min) / bins as f64,
            Binning::Binary => k as f64,
            &Binning::Centred { min, max, values } => min + k as f64 * (max - min) / (values - 1) as f64,
            Binning::Edges { edges } => 0.5 * (edges[k as usize] + edges[k as usize + 1]),
        }
    }

    /// A value as the learning state sees it: its bin's [`representative`](Self::representative).
    #[inline]
    pub fn quantise(&self, v: f64) -> f64 {
        self.representative(self.bin(v))
    }

    /// Width of one bin: the spacing of uniform bins and centred values, the widest bin of
    /// explicit edges, 1 for binary attributes.
    pub fn granularity(&self) -> f64 {
        match self {
            &Binning::Uniform { min, max, bins } => (max - min) / bins as f64,
            Binning::Binary => 1.0,
            &Binning::Centred { min, max, values } => (max - min) / (values - 1) as f64,
            Binning::Edges { edges } => edges.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max),
        }
    }

    /// The range the attribute's values are expected in: `[min, max]` of uniform bins and
    /// centred values, the first and last edge, `[0, 1]` for binary attributes. Goal generation
    /// and the regions of compound rules sample and scale within it.
    pub fn range(&self) -> (f64, f64) {
        match self {
            &Binning::Uniform { min, max, .. } | &Binning::Centred { min, max, .. } => (min, max),
            Binning::Binary => (0.0, 1.0),
            Binning::Edges { edges } => (edges[0], edges[edges.len() - 1]),
        }
    }

    /// Every bin's representative, in order: the values an attribute takes on the learning state.
    pub fn representatives(&self) -> Vec<f64> {
        (0..self.bins()).map(|k| self.representative(k)).collect()
    }

    /// Checks the numbers; `field` names the attribute's binning in errors
    /// (`attributes[0] (wR).binning`).
    pub fn validate(&self, origin: &str, field: &str) -> Result<()> {
        let range = |min: f64, max: f64| {
            if min.is_finite() && max.is_finite() && max > min {
                Ok(())
            } else {
                Err(Error::invalid(
                    origin,
                    field,
                    format!("has range [{min}, {max}]"),
                    "give finite min < max",
                ))
            }
        };
        match self {
            &Binning::Uniform { min, max, bins } => {
                range(min, max)?;
                if bins == 0 {
                    return Err(Error::invalid(
                        origin,
                        format!("{field}.bins"),
                        "is 0",
                        "use at least one bin",
                    ));
                }
            }
            Binning::Binary => {}
            &Binning::Centred { min, max, values } => {
                range(min, max)?;
                if values < 2 {
                    return Err(Error::invalid(
                        origin,
                        format!("{field}.values"),
                        format!("is {values}"),
                        "give at least 2 values (min and max)",
                    ));
                }
            }
            Binning::Edges { edges } => check_edges(edges, origin, field)?,
        }
        if self.bins() > MAX_BINS {
            return Err(Error::invalid(
                origin,
                field,
                format!("has {} bins, more than {MAX_BINS}", self.bins()),
                "use fewer bins (the Q-table grows with their product)",
            ));
        }
        Ok(())
    }
}

/// The most bins one attribute may have: far beyond what a tabular learner can fill in a run
/// (the finest granularity runs use 65), and small enough that a bin count is no memory risk.
pub const MAX_BINS: u32 = 1 << 16;

fn check_edges(edges: &[f64], origin: &str, field: &str) -> Result<()> {
    if edges.len() < 2 {
        return Err(Error::invalid(
            origin,
            format!("{field}.edges"),
            format!("has {} value(s)", edges.len()),
            "give at least two boundaries (one bin)",
        ));
    }
    for (i, w) in edges.windows(2).enumerate() {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(Error::invalid(
                origin,
                format!("{field}.edges[{}]", i + 1),
                format!("is {} after {}", w[1], w[0]),
                "give finite boundaries in strictly increasing order",
            ));
        }
    }
    Ok(())
}

/// A number as a file writes it: a float or integer, or a multiple of π in text: `pi`, `-pi`,
/// `pi/2`, `3pi/4`, `-3*pi/4`, `2pi`, `0.5pi`.
pub fn parse_pi(text: &str) -> Option<f64> {
    let t: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    let t = t.replace('π', "pi");
    let (sign, t) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
    };
    let (num, den) = match t.split_once('/') {
        Some((n, d)) => (n, d.parse::<f64>().ok().filter(|d| *d != 0.0 && d.is_finite())?),
        None => (t, 1.0),
    };
    let factor = num.strip_suffix("pi")?;
    let factor = factor.strip_suffix('*').unwrap_or(factor);
    let k = if factor.is_empty() {
        1.0
    } else {
        factor.parse::<f64>().ok()?
    };
    k.is_finite().then_some(sign * k * PI / den)
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Num {
    Float(f64),
    Text(String),
}

impl Num {
    fn value<E: serde::de::Error>(self) -> std::result::Result<f64, E> {
        match self {
            Num::Float(x) => Ok(x),
            Num::Text(t) => parse_pi(&t).ok_or_else(|| {
                E::custom(format!(
                    "`{t}` is not a number; write a number or a multiple of pi (`pi`, `-pi/2`, `3pi/4`)"
                ))
            }),
        }
    }
}

fn number<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Num::deserialize(d)?.value()
}

fn numbers<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Vec<f64>, D::Error> {
    Vec::<Num>::deserialize(d)?.into_iter().map(Num::value).collect()
}

// The tests of this module: tests/integration/learn_space_binning.rs.
