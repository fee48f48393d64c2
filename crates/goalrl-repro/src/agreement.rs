//! Verdicts: is a goal learned (by the paper's reading, and against a random policy), and how
//! far do our numbers agree with the paper's?
//!
//! Three questions, kept apart because they answer different things:
//!
//! 1. **The paper's reading** ([`learned_by_reading`]): the thresholds the paper uses in words
//!    for each table (Section 4.1: M1 "high" for learned maintenance goals, "very low"
//!    otherwise; Section 4.4: achievement goals "easily achieved" or achieved a few times or
//!    never; Sections 4.2–4.3: every approach and avoidance goal attained). Applied to the
//!    paper's numbers and to ours, it gives the *pattern agreement*: for how many goals both say
//!    the same.
//! 2. **Learned against a baseline** ([`welch`]): the reading in 1 does not show learning — a
//!    random policy passes most of its thresholds. A goal counts as *learned* when the learner's
//!    trials beat the random-policy baseline's (ε = 1, no planning, same arena, start, steps and
//!    reward) by a one-sided Welch's t-test at [`ALPHA`] = 0.05, on the goal type's own metric
//!    ([`judged_metric`]), or for compound rows on the behaviour measure.
//! 3. **Agreement with the paper's numbers** ([`matches()`]): a printed value is matched when ours
//!    is within the larger of [`REL_TOLERANCE`] (25 %) of it and [`SPREADS`] (2) of its printed
//!    spread (sd, or the 95 % CI half-width of Table 4). The share of printed values matched and
//!    the median ratio ours/paper per metric are the *paper-agreement score*.

use crate::experiment::RewardKind;
use goalrl::learn::metrics::Metric;
use goalrl::learn::reward::GoalType;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Significance level of the learned-versus-baseline test (one-sided).
pub const ALPHA: f64 = 0.05;
/// Relative tolerance of a matched number.
pub const REL_TOLERANCE: f64 = 0.25;
/// Tolerance of a matched number in the paper's printed spreads.
pub const SPREADS: f64 = 2.0;

/// The metric a goal type is judged on: maintenance M1 (periods held), achievement M2
/// (achievements), approach and avoidance M5 (% of steps rewarded), compound M2.
pub fn judged_metric(kind: RewardKind) -> Metric {
    match kind {
        RewardKind::Goal(GoalType::Maintenance) => Metric::M1,
        RewardKind::Goal(GoalType::Approach | GoalType::Avoidance) => Metric::M5,
        RewardKind::Goal(GoalType::Achievement) | RewardKind::Compound => Metric::M2,
    }
}

/// Whether a goal counts as learned by the paper's own reading of each table, from a metric's
/// mean (`get`), for a trial of `steps` steps.
pub fn learned_by_reading(kind: RewardKind, steps: u64, get: impl Fn(Metric) -> Option<f64>) -> Option<bool> {
    match kind {
        // Section 4.1: M1 "high" for the learned goals (≥ 37), "very low" (≤ 1) otherwise.
        RewardKind::Goal(GoalType::Maintenance) => get(Metric::M1).map(|m1| m1 >= 5.0),
        // Section 4.4: aG1 and aG5 "easily achieved"; the others a few times or never.
        RewardKind::Goal(GoalType::Achievement) => get(Metric::M2).map(|m2| m2 >= 0.01 * steps as f64),
        // Sections 4.2, 4.3: every goal attained (M5 around a third of the steps).
        RewardKind::Goal(GoalType::Approach | GoalType::Avoidance) => get(Metric::M5).map(|m5| m5 >= 10.0),
        RewardKind::Compound => get(Metric::M2).map(|m2| m2 >= 0.25 * steps as f64),
    }
}

/// The readings' thresholds in words, for reports.
pub const READING: &str = "maintenance M1 ≥ 5 periods; achievement M2 ≥ 1% of the steps; \
approach and avoidance M5 ≥ 10%; compound M2 ≥ 25% of the steps";

/// A one-sided Welch's t-test of the learner against the baseline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Welch {
    /// What was compared (`M1`, …, or a behaviour measure).
    pub metric: String,
    /// The learner's mean of `metric` over its trials.
    pub learner: f64,
    /// The random-policy baseline's mean of `metric` over its trials.
    pub baseline: f64,
    /// Whether larger values are better (false for contacts).
    pub higher_is_better: bool,
    /// The t statistic, signed so that positive favours the learner.
    pub t: f64,
    /// Welch–Satterthwaite degrees of freedom.
    pub df: f64,
    /// One-sided p-value: the chance of a difference this large in the learner's favour if the
    /// two had the same mean.
    pub p: f64,
    /// `p < ALPHA`: the learner is better than the random policy.
    pub better: bool,
}

fn mean_var(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, var)
}

/// Welch's one-sided test that `learner` is better than `baseline`; `None` with fewer than two
/// values on either side (a spread is needed). When both sides have no spread, the learner is
/// better exactly when its (constant) value is.
pub fn welch(metric: &str, learner: &[f64], baseline: &[f64], higher_is_better: bool) -> Option<Welch> {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    if learner.len() < 2 || baseline.len() < 2 {
        return None;
    }
    let (ma, va) = mean_var(learner);
    let (mb, vb) = mean_var(baseline);
    let (na, nb) = (learner.len() as f64, baseline.len() as f64);
    let sign = if higher_is_better { 1.0 } else { -1.0 };
    let diff = sign * (ma - mb);
    let se2 = va / na + vb / nb;
    let (t, df, p) = if se2 <= 0.0 {
        let p = if diff > 0.0 { 0.0 } else { 1.0 };
        (
            if diff == 0.0 {
                0.0
            } else {
                diff.signum() * f64::INFINITY
            },
            na + nb - 2.0,
            p,
        )
    } else {
        let t = diff / se2.sqrt();
        let df = se2 * se2 / ((va / na).powi(2) / (na - 1.0) + (vb / nb).powi(2) / (nb - 1.0));
        let dist = StudentsT::new(0.0, 1.0, df).expect("df > 0");
        (t, df, 1.0 - dist.cdf(t))
    };
    Some(Welch {
        metric: metric.to_string(),
        learner: ma,
        baseline: mb,
        higher_is_better,
        t,
        df,
        p,
        better: p < ALPHA,
    })
}

/// Whether `ours` matches a printed `paper` value with printed `spread`.
pub fn matches(paper: f64, spread: Option<f64>, ours: f64) -> bool {
    let tol = (REL_TOLERANCE * paper.abs()).max(SPREADS * spread.unwrap_or(0.0));
    (ours - paper).abs() <= tol
}

/// Whether our mean differs notably from a printed one: by more than twice the combined spread
/// (the paper's ± and ours, of the same kind), more than 10% of the larger value, and at least
/// 2 units (counts, or percentage points). The reports list such differences per goal, each
/// with its explanation; this is a reporting rule, separate from [`matches()`], which scores.
pub fn notable(paper: f64, paper_spread: Option<f64>, ours: f64, ours_spread: f64) -> bool {
    let diff = ours - paper;
    let band = 2.0 * (paper_spread.unwrap_or(0.0).powi(2) + ours_spread.powi(2)).sqrt();
    diff.abs() > band && diff.abs() > 0.1 * paper.abs().max(ours.abs()) && diff.abs() >= 2.0
}

/// `agree` of `of`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Count {
    /// Cases that said yes: goals whose verdicts agree, numbers matched, or goals learned,
    /// depending on what is counted.
    pub agree: usize,
    /// Cases counted in all.
    pub of: usize,
}

impl Count {
    /// Counts one case, and one more yes when `yes`.
    pub fn add(&mut self, yes: bool) {
        self.agree += yes as usize;
        self.of += 1;
    }

    /// `agree / of`, a share in [0, 1]; `None` when nothing was counted.
    pub fn share(&self) -> Option<f64> {
        (self.of > 0).then(|| self.agree as f64 / self.of as f64)
    }

    fn plus(self, o: Count) -> Count {
        Count {
            agree: self.agree + o.agree,
            of: self.of + o.of,
        }
    }
}

/// The paper-agreement score of a table, or of a whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Agreement {
    /// Goals whose learned-or-not verdict, by the paper's reading, is the same for the paper's
    /// numbers and ours.
    pub pattern: Count,
    /// Printed numbers that ours match ([`matches()`]).
    pub numbers: Count,
    /// Per metric, the median of ours/paper over the printed values that are not 0.
    pub median_ratio: BTreeMap<String, f64>,
    /// Goals learned (better than the random baseline, [`welch`]) of those tested.
    pub learned: Count,
    /// The ratios behind `median_ratio` (not serialised).
    #[serde(skip)]
    pub ratios: BTreeMap<String, Vec<f64>>,
}

impl Agreement {
    /// Records one printed value against ours.
    pub fn number(&mut self, metric: &str, paper: f64, spread: Option<f64>, ours: f64) {
        self.numbers.add(matches(paper, spread, ours));
        if paper != 0.0 {
            self.ratios.entry(metric.to_string()).or_default().push(ours / paper);
        }
    }

    /// Fills `median_ratio` from the ratios recorded.
    pub fn finish(mut self) -> Self {
        self.median_ratio = self.ratios.iter().map(|(m, v)| (m.clone(), median(v))).collect();
        self
    }

    /// The sum of several tables' scores (medians over all their values).
    pub fn total<'a>(parts: impl IntoIterator<Item = &'a Agreement>) -> Agreement {
        let mut t = Agreement::default();
        for a in parts {
            t.pattern = t.pattern.plus(a.pattern);
            t.numbers = t.numbers.plus(a.numbers);
            t.learned = t.learned.plus(a.learned);
            for (m, v) in &a.ratios {
                t.ratios.entry(m.clone()).or_default().extend(v);
            }
        }
        t.finish()
    }
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

// The tests of this module: tests/integration/agreement.rs.
