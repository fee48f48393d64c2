//! Regions: a coarse clustering of experienced states into parts of the state space, each
//! written as a condition of the rule language ([`crate::learn::reward::compound::Condition`]) and in words —
//! the first step of the paper's Section 6.1 ("a coarse level clustering can be done on the
//! experienced states to form these regions in the state space").
//!
//! ## Method
//!
//! 1. **Attributes.** Regions are formed over what the robot *senses*: by default the IR and
//!    ground sensors of the space ([`RegionParams::attributes`] names others). The wheel
//!    attributes are left out on purpose: a compound rule says *what to do* (its goal) in a
//!    situation (its condition), and a condition that fixed the wheels would decide the action
//!    it is meant to reward. The paper's hand-written rules (Functions 1–3) read the same way:
//!    their conditions name sensors only.
//! 2. **Clustering.** [`Sart`] over those attributes, normalised over the space's ranges, at a
//!    *low* vigilance (default 0.6, against goal generation's 0.85): with nine binary sensors
//!    the similarity of two patterns that differ in one sensor is `1 − √(1/9) ≈ 0.67`, so a
//!    vigilance of 0.6 merges patterns one sensor apart and keeps patterns two apart (0.53)
//!    separate. Every state is then assigned to its nearest final prototype (SART is online, so
//!    the cluster that took a state early may not be its nearest at the end).
//! 3. **Conditions.** For each cluster, a binary attribute on which at least
//!    [`RegionParams::purity`] of the cluster's states agree is *fixed* (`sL == 1`); the others
//!    are left out. A continuous attribute becomes a *range* from its smallest to its largest
//!    value in the cluster, rounded outward to 0.1 (`wR >= 0.3 and wR <= 1.6`), left out when the
//!    range covers 90% or more of the attribute's span. A cluster with nothing fixed is the
//!    condition `true`.
//! 4. **Merging and order.** Clusters with the same condition are one region. Regions with fewer
//!    than [`RegionParams::min_share`] of the steps are dropped (their states fall to the other
//!    regions' rules, or to none). Regions are ordered most specific first (more comparisons),
//!    then larger first, then by condition text, so that a rule list built in this order tries
//!    the narrow situations before the broad ones, as the paper's hand-written rules do.
//!
//! A region's [`share`](Region::share) counts the steps whose state its condition takes *first*
//! in that order — what a rule with that condition would see in the same experience.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::goals::sart::{Sart, SartParams};
use crate::learn::env::Observable;
use crate::learn::reward::compound::Condition;
use crate::learn::space::{Binning, StateSpace};

/// Region finding's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegionParams {
    /// SART's parameters (default: vigilance 0.6, a coarse clustering; see the module docs).
    pub sart: SartParams,
    /// The share of a cluster's states that must agree on a binary attribute for the region's
    /// condition to fix it (default 0.9).
    pub purity: f64,
    /// Regions with a smaller share of the steps are dropped (default 0.01).
    pub min_share: f64,
    /// The attributes regions are formed over, by name; empty (the default) means the space's
    /// IR and ground sensors.
    pub attributes: Vec<String>,
}

/// Region SART's default vigilance: coarse, so that regions are few and readable.
pub const DEFAULT_REGION_VIGILANCE: f64 = 0.6;

impl Default for RegionParams {
    fn default() -> Self {
        Self {
            sart: SartParams {
                vigilance: DEFAULT_REGION_VIGILANCE,
                ..SartParams::default()
            },
            purity: 0.9,
            min_share: 0.01,
            attributes: Vec::new(),
        }
    }
}

impl RegionParams {
    /// Checks the parameters; `origin` names the file or flag in the message.
    pub fn validate(&self, origin: &str, space: &StateSpace) -> Result<()> {
        self.sart.validate(origin)?;
        if !(self.purity.is_finite() && self.purity > 0.5 && self.purity <= 1.0) {
            return Err(Error::invalid(
                origin,
                "regions.purity",
                format!("is {}", self.purity),
                "use a share in (0.5, 1], e.g. 0.9",
            ));
        }
        if !(self.min_share.is_finite() && (0.0..1.0).contains(&self.min_share)) {
            return Err(Error::invalid(
                origin,
                "regions.min_share",
                format!("is {}", self.min_share),
                "use a share in [0, 1), e.g. 0.01",
            ));
        }
        self.attribute_indices(space, origin).map(|_| ())
    }

    /// The indices of the attributes regions are formed over.
    pub fn attribute_indices(&self, space: &StateSpace, origin: &str) -> Result<Vec<usize>> {
        if self.attributes.is_empty() {
            let v: Vec<usize> = (0..space.len())
                .filter(|&i| {
                    matches!(
                        Observable::from_name(&space.attributes[i].name),
                        Some(Observable::Ir(_) | Observable::Ground(_))
                    )
                })
                .collect();
            if v.is_empty() {
                return Err(Error::invalid(
                    origin,
                    "regions.attributes",
                    format!("space `{}` has no IR or ground sensor to form regions over", space.name),
                    "name the attributes in `regions.attributes`",
                ));
            }
            return Ok(v);
        }
        self.attributes
            .iter()
            .enumerate()
            .map(|(k, n)| {
                space.position(n).ok_or_else(|| {
                    Error::invalid(
                        origin,
                        format!("regions.attributes[{k}]"),
                        format!(
                            "`{n}` is not an attribute of `{}` ({})",
                            space.name,
                            space.names().join(", ")
                        ),
                        "name attributes of the state space",
                    )
                })
            })
            .collect()
    }
}

/// One region of the state space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// `R1`, `R2`, … in the regions' order.
    pub id: String,
    /// The region as a condition of the rule language (`sL == 1 and sFL == 0`, or `true`).
    pub condition: String,
    /// The region in words ("obstacle on the left; nothing in front").
    pub words: String,
    /// Steps of the experience whose state this region's condition takes first (in order).
    pub steps: u64,
    /// `steps` over all the steps.
    pub share: f64,
    /// The binary attributes the condition fixes: `(attribute, value)`.
    pub fixed: Vec<(usize, f64)>,
    /// The continuous attributes the condition bounds: `(attribute, low, high)`.
    pub ranges: Vec<(usize, f64, f64)>,
}

impl Region {
    /// The region's condition, compiled for `space`.
    pub fn compile(&self, space: &StateSpace) -> Condition {
        Condition::parse(&self.condition, space).expect("region conditions are written from the space's own names")
    }

    /// Comparisons in the condition (its specificity).
    pub fn specificity(&self) -> usize {
        self.fixed.len() + 2 * self.ranges.len()
    }
}

/// Finds the regions of the experienced `states` (flat, `space.len()` values a row).
pub fn find(states: &[f64], space: &StateSpace, p: &RegionParams) -> Result<Vec<Region>> {
    p.validate("regions", space)?;
    let attrs = p.attribute_indices(space, "regions")?;
    let ranges: Vec<(f64, f64)> = attrs.iter().map(|&i| space.attributes[i].binning.range()).collect();
    let total = states.chunks_exact(space.len()).len() as u64;
    // Steps 2–4 of the module docs.
    let sart = cluster(states, space.len(), &attrs, &ranges, p)?;
    let stats = Members::gather(&sart, states, space.len(), &attrs, &ranges);
    let mut out = conditions(&stats, space, &attrs, p.purity);
    order(&mut out);
    drop_small(&mut out, states, space, (p.min_share * total as f64).ceil() as u64);
    for (n, r) in out.iter_mut().enumerate() {
        r.id = format!("R{}", n + 1);
        r.share = r.steps as f64 / total.max(1) as f64;
    }
    Ok(out)
}

/// Step 2's clustering: SART over the attributes `attrs` (of spans `ranges`) of every state,
/// refusing a vigilance that makes more than [`crate::goals::generate::MAX_CLUSTERS`] clusters.
fn cluster(states: &[f64], dim: usize, attrs: &[usize], ranges: &[(f64, f64)], p: &RegionParams) -> Result<Sart> {
    let mut sart = Sart::new(p.sart.clone(), ranges)?;
    let mut x = vec![0.0; attrs.len()];
    for s in states.chunks_exact(dim) {
        for (k, &i) in attrs.iter().enumerate() {
            x[k] = s[i];
        }
        sart.present(&x);
        if sart.len() > crate::goals::generate::MAX_CLUSTERS {
            return Err(Error::parameter_value(
                "region_vigilance",
                p.sart.vigilance,
                format!(
                    "made more than {} regions: not a coarse clustering",
                    crate::goals::generate::MAX_CLUSTERS
                ),
                "lower the region vigilance (default 0.6)",
            ));
        }
    }
    Ok(sart)
}

/// What the states assigned to each cluster hold, per cluster and attribute.
struct Members {
    /// States with the attribute at 1 (≥ 0.5).
    ones: Vec<Vec<u64>>,
    /// The attribute's smallest value.
    lo: Vec<Vec<f64>>,
    /// The attribute's largest value.
    hi: Vec<Vec<f64>>,
    /// States assigned to the cluster.
    size: Vec<u64>,
}

impl Members {
    /// Assigns every state to its nearest final prototype of `sart` (normalised Euclidean
    /// distance) and counts what each cluster's states hold.
    fn gather(sart: &Sart, states: &[f64], dim: usize, attrs: &[usize], ranges: &[(f64, f64)]) -> Self {
        let centres: Vec<Vec<f64>> = sart
            .centres()
            .iter()
            .map(|c| c.iter().zip(ranges).map(|(v, (lo, hi))| (v - lo) / (hi - lo)).collect())
            .collect();
        let k = centres.len();
        let mut m = Members {
            ones: vec![vec![0u64; attrs.len()]; k],
            lo: vec![vec![f64::INFINITY; attrs.len()]; k],
            hi: vec![vec![f64::NEG_INFINITY; attrs.len()]; k],
            size: vec![0u64; k],
        };
        for s in states.chunks_exact(dim) {
            let j = nearest(&centres, s, attrs, ranges);
            m.size[j] += 1;
            for (q, &i) in attrs.iter().enumerate() {
                m.ones[j][q] += (s[i] >= 0.5) as u64;
                m.lo[j][q] = m.lo[j][q].min(s[i]);
                m.hi[j][q] = m.hi[j][q].max(s[i]);
            }
        }
        m
    }
}

/// The index of the centre (normalised) nearest to state `s`'s attributes `attrs` (the first
/// of equals).
fn nearest(centres: &[Vec<f64>], s: &[f64], attrs: &[usize], ranges: &[(f64, f64)]) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (j, c) in centres.iter().enumerate() {
        let d: f64 = attrs
            .iter()
            .zip(c)
            .zip(ranges)
            .map(|((&i, w), (a, b))| {
                let v = (s[i] - a) / (b - a) - w;
                v * v
            })
            .sum();
        if d < best.0 {
            best = (d, j);
        }
    }
    best.1
}

/// Steps 3 and 4's merging: each non-empty cluster's condition, clusters of the same condition
/// one region (their steps summed), in cluster order.
fn conditions(m: &Members, space: &StateSpace, attrs: &[usize], purity: f64) -> Vec<Region> {
    let mut out: Vec<Region> = Vec::new();
    for j in (0..m.size.len()).filter(|&j| m.size[j] > 0) {
        let (fixed, bounded) = cluster_condition(m, j, space, attrs, purity);
        let condition = condition_text(space, &fixed, &bounded);
        if let Some(r) = out.iter_mut().find(|r| r.condition == condition) {
            r.steps += m.size[j];
        } else {
            out.push(Region {
                id: String::new(),
                words: words(space, &fixed, &bounded),
                condition,
                steps: m.size[j],
                share: 0.0,
                fixed,
                ranges: bounded,
            });
        }
    }
    out
}

/// The binary attributes a condition fixes: `(attribute, value)`.
type Fixed = Vec<(usize, f64)>;
/// The continuous attributes a condition bounds: `(attribute, low, high)`.
type Bounded = Vec<(usize, f64, f64)>;

/// Cluster `j`'s condition (step 3): the binary attributes on which `purity` of its states
/// agree, fixed, and the continuous ones bounded to their range rounded outward to 0.1 (left
/// out when that covers 90% of the span).
fn cluster_condition(m: &Members, j: usize, space: &StateSpace, attrs: &[usize], purity: f64) -> (Fixed, Bounded) {
    let mut fixed = Vec::new();
    let mut bounded = Vec::new();
    for (q, &i) in attrs.iter().enumerate() {
        match space.attributes[i].binning {
            Binning::Binary => {
                let f = m.ones[j][q] as f64 / m.size[j] as f64;
                if f >= purity {
                    fixed.push((i, 1.0));
                } else if 1.0 - f >= purity {
                    fixed.push((i, 0.0));
                }
            }
            ref b => {
                let (min, max) = b.range();
                let (a, b) = ((m.lo[j][q] * 10.0).floor() / 10.0, (m.hi[j][q] * 10.0).ceil() / 10.0);
                let (a, b) = (a.max(min), b.min(max));
                if b - a < 0.9 * (max - min) {
                    bounded.push((i, a, b));
                }
            }
        }
    }
    (fixed, bounded)
}

/// Step 4's order: most specific, then largest (by cluster size), then text.
fn order(out: &mut [Region]) {
    out.sort_by(|a, b| {
        b.specificity()
            .cmp(&a.specificity())
            .then(b.steps.cmp(&a.steps))
            .then(a.condition.cmp(&b.condition))
    })
}

/// Drops small regions, counting steps by first match, until every region left has at least
/// `min` steps (and one): dropping one moves its states to later regions.
fn drop_small(out: &mut Vec<Region>, states: &[f64], space: &StateSpace, min: u64) {
    loop {
        recount(out, states, space);
        match out.iter().rposition(|r| r.steps < min.max(1)) {
            Some(i) => {
                out.remove(i);
            }
            None => break,
        }
    }
}

/// Recounts each region's steps as the first region (in order) whose condition holds.
fn recount(regions: &mut [Region], states: &[f64], space: &StateSpace) {
    let conds: Vec<Condition> = regions.iter().map(|r| r.compile(space)).collect();
    let mut n = vec![0u64; regions.len()];
    for s in states.chunks_exact(space.len()) {
        if let Some(i) = conds.iter().position(|c| c.holds(s)) {
            n[i] += 1;
        }
    }
    for (r, n) in regions.iter_mut().zip(n) {
        r.steps = n;
    }
}

/// For each step, the index of the first region whose condition holds (`None`: no region).
pub fn assign(regions: &[Region], states: &[f64], space: &StateSpace) -> Vec<Option<usize>> {
    let conds: Vec<Condition> = regions.iter().map(|r| r.compile(space)).collect();
    states
        .chunks_exact(space.len())
        .map(|s| conds.iter().position(|c| c.holds(s)))
        .collect()
}

fn num(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    if r == 0.0 {
        "0".into()
    } else {
        format!("{r}")
    }
}

fn condition_text(space: &StateSpace, fixed: &[(usize, f64)], ranges: &[(usize, f64, f64)]) -> String {
    let mut parts: Vec<String> = fixed
        .iter()
        .map(|&(i, v)| format!("{} == {}", space.attributes[i].name, num(v)))
        .collect();
    for &(i, a, b) in ranges {
        let n = &space.attributes[i].name;
        parts.push(format!("{n} >= {} and {n} <= {}", num(a), num(b)));
    }
    if parts.is_empty() {
        "true".into()
    } else {
        parts.join(" and ")
    }
}

/// Where a sensor is, in words.
fn place(name: &str) -> Option<&'static str> {
    Some(match name {
        "sL" => "on the left",
        "sR" => "on the right",
        "sFL" => "in front on the left",
        "sFR" => "in front on the right",
        "sRL" => "behind on the left",
        "sRR" => "behind on the right",
        "gL" => "left",
        "gC" => "centre",
        "gR" => "right",
        _ => return None,
    })
}

fn join(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [a] => a.to_string(),
        [init @ .., last] => format!("{}, {last}", init.join(", ")),
    }
}

/// A region in words, from the sensors its condition fixes.
fn words(space: &StateSpace, fixed: &[(usize, f64)], ranges: &[(usize, f64, f64)]) -> String {
    let mut seen = Vec::new();
    let mut clear = Vec::new();
    let mut dark = Vec::new();
    let mut light = Vec::new();
    let mut other = Vec::new();
    for &(i, v) in fixed {
        let name = space.attributes[i].name.as_str();
        let obs = Observable::from_name(name);
        let p = place(name).unwrap_or(name);
        match (obs, v >= 0.5) {
            (Some(Observable::Ir(_)), true) => seen.push(p),
            (Some(Observable::Ir(_)), false) => clear.push(p),
            (Some(Observable::Ground(_)), true) => dark.push(p),
            (Some(Observable::Ground(_)), false) => light.push(p),
            _ => other.push(format!("{name} = {}", num(v))),
        }
    }
    let ir = space
        .attributes
        .iter()
        .filter(|a| matches!(Observable::from_name(&a.name), Some(Observable::Ir(_))))
        .count();
    let mut parts = Vec::new();
    if !seen.is_empty() {
        parts.push(format!("obstacle {}", join(&seen)));
    }
    if !clear.is_empty() {
        if clear.len() == ir && ir > 0 {
            parts.push("no obstacle nearby".to_string());
        } else {
            parts.push(format!("nothing {}", join(&clear)));
        }
    }
    if !dark.is_empty() {
        parts.push(format!(
            "dark floor under the {} ground sensor{}",
            join(&dark),
            if dark.len() > 1 { "s" } else { "" }
        ));
    }
    if !light.is_empty() {
        parts.push(format!(
            "light floor under the {} ground sensor{}",
            join(&light),
            if light.len() > 1 { "s" } else { "" }
        ));
    }
    parts.extend(other);
    for &(i, a, b) in ranges {
        parts.push(format!("{} in [{}, {}]", space.attributes[i].name, num(a), num(b)));
    }
    if parts.is_empty() {
        "anywhere".into()
    } else {
        parts.join("; ")
    }
}

// The tests of this module: tests/integration/goals_regions.rs.
