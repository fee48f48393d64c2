//! SART: Simplified Adaptive Resonance Theory clustering (Baraldi & Alpaydin, "Simplified ART:
//! a new class of ART algorithms", ICSI TR-98-004, 1998; "Constructive feedforward ART
//! clustering networks", IEEE TNN 13(3), 2002).
//!
//! An online, constructive network: it starts with no prototypes; each input is compared with
//! every prototype through one *symmetric* similarity in `[0, 1]`, which serves both as the
//! activation (choosing the best match) and as the match test, so there is no ART-1 search
//! cycle. If the best match's similarity reaches the **vigilance** — a similarity threshold in
//! `[0, 1]`: higher vigilance, more and finer clusters — the prototype moves toward the input;
//! otherwise the input becomes a new prototype.
//!
//! Options, with the defaults and why:
//! - [`Normalisation::Range`] (default): each attribute is scaled to `[0, 1]` over a given range
//!   (for goal generation, the state space's range: `[-π, π]` for speeds and θ, `[0, 1]` for
//!   binary sensors), so that one similarity threshold means the same on every attribute;
//!   `None` clusters raw values.
//! - [`Similarity::Euclidean`] (default): `1 − ‖x − w‖ / √n` on normalised vectors, which is
//!   the distance the paper's rewards use, turned into a similarity; `Gaussian` and `Manhattan`
//!   are the alternatives Merrick et al. compare.
//! - [`Update::RunningMean`] (default): the prototype is the mean of the inputs it has taken, so
//!   cluster centres are averages — the paper's centres (2.5, 0.4, −0.8, …) read as averages of
//!   measured speeds; `FixedRate(η)` moves it by a fixed fraction.
//!
//! Merrick, Siddique & Rano (2016) do not report their exact settings; the defaults are the
//! project's, documented in `docs/REPRODUCTION.md`.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// How similar an input is to a prototype, in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Similarity {
    /// `1 − ‖x − w‖₂ / √n`.
    #[default]
    Euclidean,
    /// `1 − ‖x − w‖₁ / n`.
    Manhattan,
    /// `exp(−‖x − w‖₂² / (2 width²))`.
    Gaussian {
        /// The kernel's width.
        width: f64,
    },
}

/// How a winning prototype moves toward the input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Update {
    /// `w ← w + (x − w) / (count + 1)`: the running mean.
    #[default]
    RunningMean,
    /// `w ← w + η (x − w)`.
    FixedRate {
        /// η, in (0, 1].
        rate: f64,
    },
}

/// How attributes are scaled before comparing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Normalisation {
    /// Raw values.
    None,
    /// Each attribute scaled to `[0, 1]` over `(min, max)`.
    #[default]
    Range,
}

/// SART's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SartParams {
    /// Vigilance: the similarity a prototype must reach to take an input, in `[0, 1]`; higher
    /// gives more clusters (default 0.85).
    pub vigilance: f64,
    /// How a vector is compared with a cluster.
    pub similarity: Similarity,
    /// How a cluster learns a vector.
    pub update: Update,
    /// How attributes are scaled before comparing.
    pub normalisation: Normalisation,
}

/// The default vigilance (the documented runs use 0.85-0.93).
pub const DEFAULT_VIGILANCE: f64 = 0.85;

impl Default for SartParams {
    fn default() -> Self {
        Self {
            vigilance: DEFAULT_VIGILANCE,
            similarity: Similarity::Euclidean,
            update: Update::RunningMean,
            normalisation: Normalisation::Range,
        }
    }
}

impl SartParams {
    /// Checks the parameters; `origin` names the file or flag for the message.
    pub fn validate(&self, origin: &str) -> Result<()> {
        if !(self.vigilance.is_finite() && (0.0..=1.0).contains(&self.vigilance)) {
            return Err(Error::invalid(
                origin,
                "sart.vigilance",
                format!("is {}", self.vigilance),
                "use a similarity threshold in [0, 1] (higher: more clusters)",
            ));
        }
        if let Similarity::Gaussian { width } = self.similarity {
            if !(width.is_finite() && width > 0.0) {
                return Err(Error::invalid(
                    origin,
                    "sart.similarity.width",
                    format!("is {width}"),
                    "use a width > 0",
                ));
            }
        }
        if let Update::FixedRate { rate } = self.update {
            if !(rate.is_finite() && rate > 0.0 && rate <= 1.0) {
                return Err(Error::invalid(
                    origin,
                    "sart.update.rate",
                    format!("is {rate}"),
                    "use a rate in (0, 1]",
                ));
            }
        }
        Ok(())
    }
}

/// A SART network over vectors of `n` attributes.
#[derive(Debug, Clone)]
pub struct Sart {
    params: SartParams,
    n: usize,
    lo: Vec<f64>,
    scale: Vec<f64>,
    /// Prototypes, normalised, attribute-major: `cols[i][j]` is attribute `i` of prototype `j`,
    /// so that the distances to all prototypes are computed one attribute at a time over
    /// contiguous memory (the compiler vectorises it).
    cols: Vec<Vec<f64>>,
    /// Scratch: the distance of the current input to every prototype.
    dist: Vec<f64>,
    counts: Vec<u64>,
}

impl Sart {
    /// A network for `ranges.len()` attributes; `ranges[i] = (min, max)` is used by
    /// [`Normalisation::Range`].
    pub fn new(params: SartParams, ranges: &[(f64, f64)]) -> Result<Self> {
        params.validate("sart")?;
        let n = ranges.len();
        let (lo, scale) = match params.normalisation {
            Normalisation::None => (vec![0.0; n], vec![1.0; n]),
            Normalisation::Range => {
                for (i, &(a, b)) in ranges.iter().enumerate() {
                    if !(a.is_finite() && b.is_finite() && b > a) {
                        return Err(Error::invalid(
                            "sart",
                            format!("ranges[{i}]"),
                            format!("is ({a}, {b})"),
                            "give finite ranges with min < max",
                        ));
                    }
                }
                (
                    ranges.iter().map(|r| r.0).collect(),
                    ranges.iter().map(|r| 1.0 / (r.1 - r.0)).collect(),
                )
            }
        };
        Ok(Self {
            params,
            n,
            lo,
            scale,
            cols: vec![Vec::new(); n],
            dist: Vec::new(),
            counts: Vec::new(),
        })
    }

    fn similarity(&self, x: &[f64], j: usize) -> f64 {
        let w: Vec<f64> = self.cols.iter().map(|c| c[j]).collect();
        match self.params.similarity {
            Similarity::Euclidean => {
                let d2: f64 = x.iter().zip(w).map(|(a, b)| (a - b) * (a - b)).sum();
                1.0 - (d2 / self.n as f64).sqrt()
            }
            Similarity::Manhattan => 1.0 - x.iter().zip(w).map(|(a, b)| (a - b).abs()).sum::<f64>() / self.n as f64,
            Similarity::Gaussian { width } => {
                let d2: f64 = x.iter().zip(w).map(|(a, b)| (a - b) * (a - b)).sum();
                (-d2 / (2.0 * width * width)).exp()
            }
        }
    }

    /// The prototype with the smallest sum of `term` over the attributes (the first on ties).
    #[inline]
    fn nearest(&mut self, x: &[f64], term: impl Fn(f64, f64) -> f64) -> Option<usize> {
        let k = self.counts.len();
        self.dist.clear();
        self.dist.resize(k, 0.0);
        for (col, &xi) in self.cols.iter().zip(x) {
            for (d, &w) in self.dist.iter_mut().zip(col) {
                *d += term(xi, w);
            }
        }
        let mut best = (f64::INFINITY, None);
        for (j, &d) in self.dist.iter().enumerate() {
            if d < best.0 {
                best = (d, Some(j));
            }
        }
        best.1
    }

    /// Presents one input; returns the index of the cluster that took it.
    pub fn present(&mut self, raw: &[f64]) -> usize {
        debug_assert_eq!(raw.len(), self.n);
        let mut x = [0.0f64; 64];
        let x = if self.n <= 64 {
            &mut x[..self.n]
        } else {
            return self.present_long(raw);
        };
        for i in 0..self.n {
            x[i] = (raw[i] - self.lo[i]) * self.scale[i];
        }
        self.present_normalised(x)
    }

    fn present_long(&mut self, raw: &[f64]) -> usize {
        let x: Vec<f64> = (0..self.n).map(|i| (raw[i] - self.lo[i]) * self.scale[i]).collect();
        self.present_normalised(&x)
    }

    fn present_normalised(&mut self, x: &[f64]) -> usize {
        let best = match self.params.similarity {
            // Both similarities fall strictly as the squared distance grows, so the best match is
            // the nearest prototype: search on d², with no root or exponential per prototype.
            // Measured with `cargo bench -p goalrl-bench --bench sart` (10⁶ vectors) in
            // docs/PERFORMANCE.md.
            Similarity::Euclidean | Similarity::Gaussian { .. } => self.nearest(x, |a, b| (a - b) * (a - b)),
            Similarity::Manhattan => self.nearest(x, |a, b| (a - b).abs()),
        };
        // The nearest prototype resonates when it is similar enough; otherwise a new one starts.
        let resonant = best.filter(|&j| self.similarity(x, j) >= self.params.vigilance);
        if let Some(j) = resonant {
            self.counts[j] += 1;
            let eta = match self.params.update {
                Update::RunningMean => 1.0 / self.counts[j] as f64,
                Update::FixedRate { rate } => rate,
            };
            for (col, &xi) in self.cols.iter_mut().zip(x) {
                col[j] += eta * (xi - col[j]);
            }
            j
        } else {
            for (col, &xi) in self.cols.iter_mut().zip(x) {
                col.push(xi);
            }
            self.counts.push(1);
            self.counts.len() - 1
        }
    }

    /// Presents every row of `data` (flat, `n` values a row), in order.
    pub fn fit(&mut self, data: &[f64]) {
        for row in data.chunks_exact(self.n) {
            self.present(row);
        }
    }

    /// Number of clusters.
    pub fn len(&self) -> usize {
        self.counts.len()
    }

    /// Whether there are no clusters.
    pub fn is_empty(&self) -> bool {
        self.counts.is_empty()
    }

    /// Cluster sizes.
    pub fn counts(&self) -> &[u64] {
        &self.counts
    }

    /// Cluster centres in the inputs' units.
    pub fn centres(&self) -> Vec<Vec<f64>> {
        (0..self.counts.len())
            .map(|j| {
                (0..self.n)
                    .map(|i| self.cols[i][j] / self.scale[i] + self.lo[i])
                    .collect()
            })
            .collect()
    }
}

// The tests of this module: tests/integration/goals_sart.rs.
