//! The paper's claims, each tested on the run's results: the qualitative conclusions of its
//! Sections 3–6 quoted verbatim, each with a test computed from `results.json`'s rows, the
//! numbers it gave and a verdict — supported, not supported, or not testable here.
//!
//! Design decisions:
//!
//! - **Generated, never written by hand.** [`paper::evaluate`] reads only the run's
//!   [`ExperimentResult`](crate::results::ExperimentResult)s, so a verdict is true of the run it sits in: a `--quick` run may
//!   give other verdicts than the paper's budget, and says so by its own numbers.
//! - **Looked up by experiment id.** Each claim names the experiments it needs ([`run::Need`]): the
//!   built-in ids (`table1-maintenance`, …) or a family of ids by prefix (the granularity
//!   sensitivity runs, `granularity-table4-<bins>` and `granularity-table1-<bins>`: Tables 4 and
//!   1 again with finer wheel-speed and orientation bins). A claim is tested only when all of
//!   them are in the results; otherwise it is *not testable here*, and the reason names what
//!   would test it. When no claim's experiments are in a run (a sweep, one's own experiments),
//!   there are no claims at all.
//! - **A test that cannot reach the level is no test.** When the sizes of a run cannot give
//!   p < [`ALPHA`](crate::agreement::ALPHA) (two trials per row against two, four learning-curve windows …), the claim is
//!   not testable here rather than "not supported".
//! - **"Learned" is the project's verdict** ([`crate::agreement`]): better than the random
//!   policy by a one-sided Welch test on the goal type's metric (the behaviour measure for
//!   compound rows). The paper's reading of its tables is shown beside it where the claim is
//!   the paper's reading.
//! - **Learning speed** is [`run::steps_to_lead`]: the end of the learning-curve window from which
//!   the learner's cumulative reward stays ahead of the random policy's to the end of the trial
//!   (for a learned row). Rows not learned are ranked after every learned one (censored), which
//!   the rank statistics of [`stats`] allow without inventing a number of steps.
//! - **Opportunity** is how often the random policy — an untrained robot wandering the same
//!   arena — meets the goal (its M2, or M5 as a share of the steps): the quantity the paper's
//!   counting argument of Section 4.1 estimates.
//!
//! Quotes are the paper's words; its math is written out in plain text (`G^5` as `G5`,
//! `$(81)/(83 \times 83 \times 9 \times 9)$` as `(81)/(83×83×9×9)`). The list of claims and the
//! test of each are in [`paper`], the machinery they share (looking experiments up, the
//! verdict, the helpers) in [`run`]; docs/REPRODUCTION.md ("The paper's claims") explains each.

pub mod paper;
pub mod run;
pub mod stats;

use serde::{Deserialize, Serialize};

/// A claim's verdict on this run's results.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClaimVerdict {
    /// The test's condition holds on this run's numbers.
    Supported,
    /// The test's condition fails on this run's numbers.
    NotSupported,
    /// The experiments the test needs are not in this run, or its sizes cannot reach the level.
    NotTestable,
}

impl ClaimVerdict {
    /// The verdict in words, for the reports.
    pub fn words(self) -> &'static str {
        match self {
            ClaimVerdict::Supported => "supported",
            ClaimVerdict::NotSupported => "not supported",
            ClaimVerdict::NotTestable => "not testable here",
        }
    }
}

/// A named number a claim's test computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Number {
    /// What it is, e.g. `tau_b` or `p_learner`.
    pub name: String,
    /// Its value (always finite).
    pub value: f64,
}

/// One of the paper's claims, tested on this run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// A short stable id, e.g. `types-order`.
    pub id: String,
    /// Where the paper says it, e.g. "Section 4.1".
    pub section: String,
    /// The paper's words. (The words may be left out of a file read back, as the golden test's
    /// files leave them: they follow from the id.)
    #[serde(default)]
    pub quote: String,
    /// The test: the statistic and the condition for "supported".
    #[serde(default)]
    pub test: String,
    /// The experiments the test needs (ids, or `prefix<bins>` for a family).
    pub needs: Vec<String>,
    /// The numbers the test computed (none when not testable).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub numbers: Vec<Number>,
    /// Supported, not supported, or not testable here.
    pub verdict: ClaimVerdict,
    /// The verdict's grounds in a sentence or two: this run's numbers, or what is missing.
    #[serde(default)]
    pub reason: String,
}

/// Counts of a list of claims by verdict: supported, not supported, not testable.
pub fn tally(claims: &[Claim]) -> [usize; 3] {
    let n = |v: ClaimVerdict| claims.iter().filter(|c| c.verdict == v).count();
    [
        n(ClaimVerdict::Supported),
        n(ClaimVerdict::NotSupported),
        n(ClaimVerdict::NotTestable),
    ]
}

// The tests of this module: tests/integration/claims.rs.
