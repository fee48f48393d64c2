//! The small rank statistics the claims are tested with: Mann–Whitney's U (exact, ties
//! included), Kendall's τ-b with its tie-corrected variance (also the Mann–Kendall trend test
//! and a stratified sum of several), and the sign test.
//!
//! Design decision: hand-rolled rather than a dependency. `statrs` (already a dependency, for
//! Welch's t of [`crate::agreement`]) has distributions but no rank tests, and no crate of the
//! tree has them; each statistic here is a few lines of a textbook formula, tested against
//! hand computations (and values of scipy.stats for the same inputs) below. Rank tests suit the
//! claims: they compare goals whose metrics differ by orders of magnitude (a goal met 20,000
//! times beside one met twice), and a goal that is never learned can be ranked last (censored)
//! without a number of steps being invented for it.
//!
//! - [`mann_whitney`]: the exact conditional distribution of the rank sum given the ties,
//!   counted by dynamic programming over the (doubled, hence integer) mid-ranks, for up to
//!   [`EXACT_MAX`] values; above that the normal approximation with the tie correction and a
//!   continuity correction of ½.
//! - [`kendall`]: S, τ-b = S / √((n₀ − n₁)(n₀ − n₂)) and Var(S) with ties (Kendall 1970,
//!   eq. 4.4); [`upper_p`] turns S and its variance into a one-sided p by the normal
//!   approximation with a continuity correction of 1 (as the Mann–Kendall test does).
//! - [`SignTest`]: the exact binomial tail of the signs of paired differences, zeros dropped.

use statrs::distribution::{ContinuousCDF, Normal};

/// Above this many values in all, [`mann_whitney`] uses the normal approximation.
pub const EXACT_MAX: usize = 80;

/// Mann–Whitney's test that the values of `x` tend to be larger than those of `y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MannWhitney {
    /// U of `x`: pairs with x > y, plus half the tied pairs.
    pub u: f64,
    /// One-sided p: the chance of a U this large if both came from one distribution.
    pub p: f64,
    /// Whether `p` is exact (the permutation distribution) or the normal approximation.
    pub exact: bool,
}

/// Mid-ranks (1-based) of `v`: tied values share the mean of their ranks.
pub fn midranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut ranks = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let r = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            ranks[k] = r;
        }
        i = j + 1;
    }
    ranks
}

/// Sizes of the groups of tied values of `v` (groups of one included).
pub fn tie_groups(v: &[f64]) -> Vec<usize> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let j = s[i..].iter().take_while(|&&x| x == s[i]).count();
        out.push(j);
        i += j;
    }
    out
}

/// The binomial coefficient C(n, k) as a float.
pub fn choose(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The smallest one-sided p an exact Mann–Whitney test of `n1` against `n2` values can give
/// (complete separation, no ties): 1 / C(n1 + n2, n1). A test whose smallest p is not below
/// the level cannot support anything, so the claims call it not testable.
pub fn mann_whitney_min_p(n1: usize, n2: usize) -> f64 {
    1.0 / choose(n1 + n2, n1)
}

/// Mann–Whitney's U test that `x` tends to exceed `y` (module docs); `None` when either is
/// empty.
pub fn mann_whitney(x: &[f64], y: &[f64]) -> Option<MannWhitney> {
    let (n1, n2) = (x.len(), y.len());
    if n1 == 0 || n2 == 0 {
        return None;
    }
    let all: Vec<f64> = x.iter().chain(y).copied().collect();
    let ranks = midranks(&all);
    let r1: f64 = ranks[..n1].iter().sum();
    let u = r1 - (n1 * (n1 + 1)) as f64 / 2.0;
    let n = n1 + n2;
    if n <= EXACT_MAX {
        // Doubled mid-ranks are integers; count the n1-subsets by their doubled rank sum.
        let twice: Vec<usize> = ranks.iter().map(|r| (2.0 * r).round() as usize).collect();
        let max: usize = twice.iter().sum();
        let mut ways = vec![vec![0.0f64; max + 1]; n1 + 1];
        ways[0][0] = 1.0;
        for &r in &twice {
            for k in (1..=n1).rev() {
                for s in (r..=max).rev() {
                    ways[k][s] += ways[k - 1][s - r];
                }
            }
        }
        let observed = (2.0 * r1).round() as usize;
        let tail: f64 = ways[n1][observed..].iter().sum();
        return Some(MannWhitney {
            u,
            p: (tail / choose(n, n1)).min(1.0),
            exact: true,
        });
    }
    let ties: f64 = tie_groups(&all).iter().map(|&t| (t * t * t - t) as f64).sum();
    let (n1f, n2f, nf) = (n1 as f64, n2 as f64, n as f64);
    let var = n1f * n2f / 12.0 * ((nf + 1.0) - ties / (nf * (nf - 1.0)));
    let p = if var <= 0.0 {
        1.0
    } else {
        normal_upper((u - n1f * n2f / 2.0 - 0.5) / var.sqrt())
    };
    Some(MannWhitney { u, p, exact: false })
}

/// P(Z ≥ z) for a standard normal Z.
fn normal_upper(z: f64) -> f64 {
    let n = Normal::new(0.0, 1.0).expect("a standard normal");
    1.0 - n.cdf(z)
}

/// Kendall's rank correlation of paired values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kendall {
    /// Pairs: n.
    pub n: usize,
    /// S: concordant minus discordant pairs (ties in either count 0).
    pub s: f64,
    /// τ-b: S over the geometric mean of the untied pairs of each variable; 0 when one
    /// variable is constant.
    pub tau_b: f64,
    /// The variance of S under independence, corrected for ties.
    pub var_s: f64,
}

/// Kendall's τ-b of `x` and `y` (equal lengths) with Var(S) corrected for ties (module docs);
/// `None` with fewer than two pairs or unequal lengths.
pub fn kendall(x: &[f64], y: &[f64]) -> Option<Kendall> {
    let n = x.len();
    if n < 2 || y.len() != n {
        return None;
    }
    let sign = |a: f64, b: f64| (a > b) as i64 - (a < b) as i64;
    let mut s = 0i64;
    for i in 0..n {
        for j in i + 1..n {
            s += sign(x[i], x[j]) * sign(y[i], y[j]);
        }
    }
    let (tx, ty) = (tie_groups(x), tie_groups(y));
    let sum = |t: &[usize], f: &dyn Fn(f64) -> f64| t.iter().map(|&t| f(t as f64)).sum::<f64>();
    let pairs = |t: f64| t * (t - 1.0) / 2.0;
    let nf = n as f64;
    let n0 = pairs(nf);
    let (n1, n2) = (sum(&tx, &pairs), sum(&ty, &pairs));
    let denom = ((n0 - n1) * (n0 - n2)).sqrt();
    let v = |t: f64| t * (t - 1.0) * (2.0 * t + 5.0);
    let w = |t: f64| t * (t - 1.0) * (t - 2.0);
    let u = |t: f64| t * (t - 1.0);
    let mut var = (v(nf) - sum(&tx, &v) - sum(&ty, &v)) / 18.0;
    if n > 2 {
        var += sum(&tx, &w) * sum(&ty, &w) / (9.0 * nf * (nf - 1.0) * (nf - 2.0));
    }
    var += sum(&tx, &u) * sum(&ty, &u) / (2.0 * nf * (nf - 1.0));
    Some(Kendall {
        n,
        s: s as f64,
        tau_b: if denom > 0.0 { s as f64 / denom } else { 0.0 },
        var_s: var,
    })
}

/// One-sided p that S (with variance `var_s`) is this large or larger under independence:
/// the normal approximation with a continuity correction of 1; 1 when S has no variance.
pub fn upper_p(s: f64, var_s: f64) -> f64 {
    if var_s <= 0.0 {
        return 1.0;
    }
    let corrected = if s > 0.0 { s - 1.0 } else { s + 1.0 };
    normal_upper(corrected / var_s.sqrt())
}

/// The sign test of paired differences.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SignTest {
    /// Differences above 0.
    pub positive: usize,
    /// Differences below 0.
    pub negative: usize,
}

impl SignTest {
    /// The signs of `diffs` (zeros dropped).
    pub fn of(diffs: &[f64]) -> Self {
        SignTest {
            positive: diffs.iter().filter(|&&d| d > 0.0).count(),
            negative: diffs.iter().filter(|&&d| d < 0.0).count(),
        }
    }

    /// One-sided exact p that as many or more differences are positive if each sign were a
    /// fair coin: P(X ≥ positive), X ~ Binomial(positive + negative, ½); 1 with no nonzero
    /// difference.
    pub fn p(&self) -> f64 {
        let m = self.positive + self.negative;
        if m == 0 {
            return 1.0;
        }
        let tail: f64 = (self.positive..=m).map(|k| choose(m, k)).sum();
        tail / 2f64.powi(m as i32)
    }

    /// The smallest p `m` nonzero differences can give: 2^−m.
    pub fn min_p(m: usize) -> f64 {
        0.5f64.powi(m as i32)
    }
}

// The tests of this module: tests/integration/claims_stats.rs.
