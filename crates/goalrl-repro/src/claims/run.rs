//! The machinery the claims share: the run's experiments looked up by id ([`Run`], [`Need`]),
//! a claim's specification and its verdict ([`Spec`], [`evaluate`]), learning speed
//! ([`steps_to_lead`]), and the helpers that gather a test's numbers and write its reason.
//!
//! Design decision: a test is a plain function from the run to an [`Outcome`] — its numbers,
//! whether its condition holds and the reason in words, or why it cannot be tested — so that
//! each of [`super::paper`]'s tests reads as the statement of its claim, and the verdict's rules
//! (missing experiments, sizes that cannot reach the level) are applied here once.

use crate::agreement::ALPHA;
use crate::claims::{Claim, ClaimVerdict, Number};
use crate::results::{ExperimentResult, RowResult};

/// An experiment a claim needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Need {
    /// The experiment with this id.
    Id(&'static str),
    /// At least one experiment whose id is this prefix followed by a number of bins (the
    /// finest is used).
    Family(&'static str),
}

impl Need {
    fn name(self) -> String {
        match self {
            Need::Id(id) => id.to_string(),
            Need::Family(p) => format!("{p}<bins>"),
        }
    }
}

/// What a claim's test found: its numbers, whether its condition holds, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Tested {
    /// The numbers, in the order the reason uses them.
    pub numbers: Vec<Number>,
    /// Whether the test's condition holds.
    pub supported: bool,
    /// The numbers in words.
    pub reason: String,
}

/// A test's outcome: what it found, or why it could not be run on these results.
pub type Outcome = std::result::Result<Tested, String>;

/// The run's experiments, looked up by id.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    exps: &'a [ExperimentResult],
}

impl<'a> Run<'a> {
    /// The run of these experiments.
    pub fn new(exps: &'a [ExperimentResult]) -> Self {
        Run { exps }
    }

    /// The experiment with id `id`, or why it cannot be tested.
    pub fn exp(&self, id: &str) -> std::result::Result<&'a ExperimentResult, String> {
        self.exps
            .iter()
            .find(|e| e.id == id)
            .ok_or_else(|| format!("`{id}` is not in this run"))
    }

    /// The experiments `prefix<bins>`, by their number of bins, coarsest first.
    pub fn family(&self, prefix: &str) -> Vec<(u32, &'a ExperimentResult)> {
        let mut v: Vec<(u32, &ExperimentResult)> = self
            .exps
            .iter()
            .filter_map(|e| Some((e.id.strip_prefix(prefix)?.parse().ok()?, e)))
            .collect();
        v.sort_by_key(|(bins, _)| *bins);
        v
    }

    /// The finest of the family `prefix<bins>`.
    pub fn finest(&self, prefix: &str) -> std::result::Result<(u32, &'a ExperimentResult), String> {
        self.family(prefix)
            .last()
            .copied()
            .ok_or_else(|| format!("no `{prefix}<bins>` experiment is in this run"))
    }

    fn has(&self, n: Need) -> bool {
        match n {
            Need::Id(id) => self.exp(id).is_ok(),
            Need::Family(p) => !self.family(p).is_empty(),
        }
    }
}

/// One claim: the paper's words, the test in words, what it needs, and the test itself.
pub struct Spec {
    /// [`Claim::id`].
    pub id: &'static str,
    /// [`Claim::section`].
    pub section: &'static str,
    /// [`Claim::quote`].
    pub quote: &'static str,
    /// [`Claim::test`].
    pub test: String,
    /// The experiments the test needs.
    pub needs: Vec<Need>,
    /// How to get the missing experiments, for the not-testable reason.
    pub how: &'static str,
    /// The test.
    pub run: fn(&Run) -> Outcome,
}

impl Spec {
    /// The claim's verdict on `run`.
    pub fn evaluate(&self, run: &Run) -> Claim {
        let missing: Vec<String> = self.needs.iter().filter(|n| !run.has(**n)).map(|n| n.name()).collect();
        let outcome = if missing.is_empty() {
            (self.run)(run)
        } else {
            Err(format!("Not in this run: `{}`; {}.", missing.join("`, `"), self.how))
        };
        let (numbers, verdict, reason) = match outcome {
            Ok(t) => {
                debug_assert!(t.numbers.iter().all(|n| n.value.is_finite()), "{:?}", t.numbers);
                let v = if t.supported {
                    ClaimVerdict::Supported
                } else {
                    ClaimVerdict::NotSupported
                };
                (t.numbers, v, t.reason)
            }
            Err(why) => (Vec::new(), ClaimVerdict::NotTestable, why),
        };
        Claim {
            id: self.id.to_string(),
            section: self.section.to_string(),
            quote: self.quote.to_string(),
            test: self.test.clone(),
            needs: self.needs.iter().map(|n| n.name()).collect(),
            numbers,
            verdict,
            reason,
        }
    }
}

/// Every claim of `specs` tested on `exps`; none when no claim has all its experiments in the
/// run ([`crate::claims`]' docs). [`super::paper::evaluate`] passes the paper's claims.
pub fn evaluate(specs: &[Spec], exps: &[ExperimentResult]) -> Vec<Claim> {
    let run = Run::new(exps);
    if !specs.iter().any(|s| s.needs.iter().all(|n| run.has(*n))) {
        return Vec::new();
    }
    specs.iter().map(|s| s.evaluate(&run)).collect()
}

/// Steps until the learner's cumulative reward leads the random policy's for good: the end of
/// the first learning-curve window from which the learner's reward summed from the start
/// exceeds the random policy's at every later window. `None` when the row is not learned
/// ([`crate::results::Learned::learned`]) or not ahead at the end. `window` is the curve's
/// window (0: the trial split evenly over the windows).
pub fn steps_to_lead(g: &RowResult, window: u64, steps: u64) -> Option<u64> {
    if g.learned.learned != Some(true) {
        return None;
    }
    let n = g.curve.len().min(g.baseline_curve.len());
    if n == 0 {
        return None;
    }
    let window = if window == 0 { steps.div_ceil(n as u64) } else { window };
    let (mut ours, mut random, mut from) = (0.0, 0.0, None);
    for (i, (a, b)) in g.curve.iter().zip(&g.baseline_curve).enumerate() {
        ours += a;
        random += b;
        from = if ours > random { from.or(Some(i)) } else { None };
    }
    from.map(|k| ((k as u64 + 1) * window).min(steps))
}

/// [`steps_to_lead`] as a rank value: rows never ahead come after every learned row (the
/// trial's steps plus one window).
pub fn lead_rank(e: &ExperimentResult, g: &RowResult) -> f64 {
    let window = if e.curve_window == 0 {
        e.steps.div_ceil(g.curve.len().max(1) as u64)
    } else {
        e.curve_window
    };
    steps_to_lead(g, e.curve_window, e.steps).unwrap_or(e.steps + window) as f64
}

/// A claim's numbers as they are gathered.
#[derive(Debug, Default)]
pub struct Numbers(pub Vec<Number>);

impl Numbers {
    /// Records `value` as `name` and returns it; a value that is not finite is not recorded.
    pub fn add(&mut self, name: impl Into<String>, value: f64) -> f64 {
        if value.is_finite() {
            self.0.push(Number {
                name: name.into(),
                value,
            });
        }
        value
    }

    /// The verdict: these numbers, `supported`, and the reason.
    pub fn tested(self, supported: bool, reason: String) -> Outcome {
        Ok(Tested {
            numbers: self.0,
            supported,
            reason,
        })
    }
}

/// The rows `names` of `e`, or which one is missing.
pub fn rows<'a>(e: &'a ExperimentResult, names: &[&str]) -> std::result::Result<Vec<&'a RowResult>, String> {
    names
        .iter()
        .map(|n| {
            e.goals
                .iter()
                .find(|g| g.goal == *n)
                .ok_or_else(|| format!("`{}` has no row {n}", e.id))
        })
        .collect()
}

/// The learned-against-random verdict of every row, or why there is none.
pub fn verdicts(e: &ExperimentResult, rows: &[&RowResult]) -> std::result::Result<Vec<bool>, String> {
    rows.iter()
        .map(|g| {
            g.learned.learned.ok_or_else(|| {
                format!(
                    "`{}` has no test against the random policy for {} (one trial per row, or no baseline)",
                    e.id, g.goal
                )
            })
        })
        .collect()
}

/// A metric's mean over the learner's trials (0 when absent).
pub fn mean(g: &RowResult, m: &str) -> f64 {
    g.metrics.get(m).map_or(0.0, |s| s.mean)
}

/// A metric's mean over the random policy's trials (0 when absent).
pub fn random(g: &RowResult, m: &str) -> f64 {
    g.baseline.get(m).map_or(0.0, |s| s.mean)
}

/// The median of `v` (0 when empty).
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => 0.0,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

/// A p-value in words: `p = 0.012`, or `p < 0.001`.
pub fn p_text(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".to_string()
    } else {
        format!("p = {p:.3}")
    }
}

/// A value with two significant digits when below 1 (small percentages and ratios), else as
/// the tables write numbers ([`crate::prose::num`]).
pub fn small(v: f64) -> String {
    if v == 0.0 || v.abs() >= 1.0 {
        return crate::prose::num(v);
    }
    let d = (-v.abs().log10()).ceil() as usize + 1;
    format!("{v:.d$}")
}

/// Names joined for a sentence: `a`, `a and b`, `a, b and c`.
pub fn and(names: &[&str]) -> String {
    match names {
        [] => "none".to_string(),
        [a] => a.to_string(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Whether a test of this smallest attainable p can support anything at [`ALPHA`]; the
/// not-testable reason otherwise.
pub fn reachable(min_p: f64, what: &str) -> std::result::Result<(), String> {
    if min_p < ALPHA {
        Ok(())
    } else {
        Err(format!(
            "{what}: at these sizes the test's smallest p is {}, not below {ALPHA}",
            p_text(min_p).trim_start_matches("p = ")
        ))
    }
}
