//! The rule checker: can every rule of a compound reward fire, and can it reward?
//!
//! A compound reward (Section 5) is an ordered list of `condition → goal type + goal` rules. Two
//! mistakes make a rule dead weight, and both are silent at run time:
//!
//! - **Unrewardable.** The goal cannot be rewarded in any state the condition admits. E.g.
//!   `sRL == 1 → maintain forward` with a `forward` goal that fixes `sRL = 0`: whenever the rule
//!   is active the distance is at least 1 > ρ = 0.9, so the rule only ever pays φ.
//! - **Shadowed.** Every state the condition admits is taken by an earlier rule (the first rule
//!   that holds gives the reward), so the rule never fires.
//!
//! ## How it decides
//!
//! A condition is a disjunction of conjunctions of comparisons `attribute op number`. Within one
//! conjunction each attribute is constrained on its own, so the admitted states are a product of
//! per-attribute sets: a finite set (binary attributes, and every attribute when rewards are
//! computed on the learning state, whose values are the bin representatives) or an interval
//! (continuous attributes on the state vector; strict and non-strict bounds are not told apart,
//! and `!=` is ignored there, since it removes a single point). The distances of the paper's
//! Equations 4–7 and their options add one term per attribute ([`Distance::term`]), so the least
//! and the greatest distance over a product set are the sums of the per-attribute least and
//! greatest terms. Attributes the goal leaves free count nothing. Then, with ρ the threshold:
//!
//! | type | can reward when |
//! |---|---|
//! | maintenance | least `d(S_t, G)` over the admitted states `< ρ` |
//! | approach, avoidance (and *staying away*) | greatest `d(S_t, G)` over the admitted states `> ρ` (a farther, or a nearer, previous state is always possible) |
//! | avoidance, *moving away* | greatest `d(S_t, G)` over the admitted states `>` least over all states |
//! | achievement | least `d(E_t, G)` `< ρ`, with `S_t` admitted and `S_{t−1}` any state |
//!
//! The one-step physics (how far a wheel speed can move in one step) is not modelled here: the
//! check is that the rule is not impossible by construction, a necessary condition.
//!
//! Shadowing is decided exactly by enumeration: truth values of comparisons change only at the
//! numbers the conditions compare with, so one point per region of every attribute that any
//! condition mentions (finite domains: every value) covers every case. Past
//! [`MAX_ENUMERATION`] points the check is skipped and the report says so.

use super::rule::{Cmp, Condition, Op, Rule};
use crate::learn::reward::{AvoidanceMode, Distance, GoalType, Primitive, RewardOn};
use crate::learn::space::{Binning, StateSpace};

/// Most points the shadowing check enumerates.
pub const MAX_ENUMERATION: u64 = 2_000_000;

/// What the checker found for one rule.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleCheck {
    /// The rule's index in the file (`rule[i]`).
    pub index: usize,
    /// Whether some state reaches this rule (it holds and no earlier rule does); `None` when the
    /// space was too large to enumerate.
    pub fires: Option<bool>,
    /// `None` when the goal can be rewarded; else why not and the fix.
    pub unrewardable: Option<(String, String)>,
    /// The least distance from the goal over the admitted states (events for achievement).
    pub least_distance: f64,
}

/// The checker's findings for a whole rule set.
#[derive(Debug, Clone, PartialEq)]
pub struct RulesReport {
    /// One finding per rule, in the rule set's order.
    pub rules: Vec<RuleCheck>,
}

impl RulesReport {
    /// The first problem as `(rule index, what is wrong, the fix)`.
    pub fn first_problem(&self) -> Option<(usize, String, String)> {
        self.rules.iter().find_map(|r| {
            if r.fires == Some(false) {
                Some((
                    r.index,
                    "never fires: every state its condition admits is taken by an earlier rule".to_string(),
                    "move the rule before the rules that shadow it, or narrow their conditions".to_string(),
                ))
            } else {
                r.unrewardable
                    .as_ref()
                    .map(|(why, fix)| (r.index, why.clone(), fix.clone()))
            }
        })
    }
}

/// An attribute's possible values as the rewards read them.
#[derive(Debug, Clone, PartialEq)]
enum Dom {
    Finite(Vec<f64>),
    /// `[lo, hi]`; `None` when empty.
    Interval(Option<(f64, f64)>),
}

fn domain(b: &Binning, on: RewardOn) -> Dom {
    match (b, on) {
        (Binning::Binary, _) => Dom::Finite(vec![0.0, 1.0]),
        (_, RewardOn::LearningState) => Dom::Finite(b.representatives()),
        (_, RewardOn::StateVector) => Dom::Interval(Some(b.range())),
    }
}

fn admits(op: Op, x: f64, v: f64) -> bool {
    match op {
        Op::Eq => x == v,
        Op::Ne => x != v,
        Op::Lt => x < v,
        Op::Le => x <= v,
        Op::Gt => x > v,
        Op::Ge => x >= v,
    }
}

/// The domain of attribute `i` narrowed by the comparisons of one conjunction.
fn narrow(dom: &Dom, i: usize, conj: &[Cmp]) -> Dom {
    let cmps = conj.iter().filter(|c| c.attr == i);
    match dom {
        Dom::Finite(v) => {
            let cmps: Vec<_> = cmps.collect();
            Dom::Finite(
                v.iter()
                    .copied()
                    .filter(|&x| cmps.iter().all(|c| admits(c.op, x, c.value)))
                    .collect(),
            )
        }
        Dom::Interval(None) => Dom::Interval(None),
        Dom::Interval(Some((mut lo, mut hi))) => {
            for c in cmps {
                match c.op {
                    Op::Eq => {
                        lo = lo.max(c.value);
                        hi = hi.min(c.value);
                    }
                    Op::Lt | Op::Le => hi = hi.min(c.value),
                    Op::Gt | Op::Ge => lo = lo.max(c.value),
                    Op::Ne => {}
                }
            }
            Dom::Interval((lo <= hi).then_some((lo, hi)))
        }
    }
}

fn is_empty(d: &Dom) -> bool {
    match d {
        Dom::Finite(v) => v.is_empty(),
        Dom::Interval(i) => i.is_none(),
    }
}

/// Least and greatest [`Distance::term`] of `x − g` over `x` in `d` (for events, `d` is a set of
/// differences).
fn term_range(dist: &Distance, i: usize, angle: bool, g: f64, d: &Dom) -> (f64, f64) {
    let t = |x: f64| dist.term(i, x - g, angle);
    match d {
        Dom::Finite(v) => v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(t(x)), hi.max(t(x)))
        }),
        Dom::Interval(None) => (f64::INFINITY, f64::NEG_INFINITY),
        Dom::Interval(Some((lo, hi))) => {
            let tau = 2.0 * std::f64::consts::PI;
            let near = [g, g - tau, g + tau].map(|c| c.clamp(*lo, *hi));
            let far = [
                *lo,
                *hi,
                (g - tau / 2.0).clamp(*lo, *hi),
                (g + tau / 2.0).clamp(*lo, *hi),
            ];
            let least = near.iter().chain(&far).map(|&x| t(x)).fold(f64::INFINITY, f64::min);
            let most = near.iter().chain(&far).map(|&x| t(x)).fold(f64::NEG_INFINITY, f64::max);
            (least, most)
        }
    }
}

/// The set of `cur − prev` with `cur` in `a` and `prev` in `full`.
fn differences(a: &Dom, full: &Dom) -> Dom {
    match (a, full) {
        (Dom::Finite(c), Dom::Finite(p)) => {
            let mut v: Vec<f64> = c.iter().flat_map(|x| p.iter().map(move |y| x - y)).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            Dom::Finite(v)
        }
        (Dom::Interval(Some((alo, ahi))), Dom::Interval(Some((plo, phi)))) => {
            Dom::Interval(Some((alo - phi, ahi - plo)))
        }
        _ => Dom::Interval(None),
    }
}

/// `(attribute, least term, greatest term)` for each attribute a goal constrains.
type Terms = Vec<(usize, f64, f64)>;

/// Per-attribute least and greatest terms of one primitive over one conjunction's admitted
/// states, or `None` when the conjunction admits no state.
fn terms(p: &Primitive, doms: &[Dom], conj: &[Cmp]) -> Option<Terms> {
    let narrowed: Vec<Dom> = doms.iter().enumerate().map(|(i, d)| narrow(d, i, conj)).collect();
    if narrowed.iter().any(is_empty) {
        return None;
    }
    let dist = &p.params.distance;
    Some(
        p.active()
            .iter()
            .map(|&i| {
                let set = if p.ty == GoalType::Achievement {
                    differences(&narrowed[i], &doms[i])
                } else {
                    narrowed[i].clone()
                };
                let (lo, hi) = term_range(dist, i, p.is_angle(i), p.goal[i], &set);
                (i, lo, hi)
            })
            .collect(),
    )
}

fn describe_set(d: &Dom) -> String {
    match d {
        Dom::Finite(v) if v.len() == 1 => format!("fixed at {}", v[0]),
        Dom::Finite(v) => format!(
            "one of {}",
            v.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(", ")
        ),
        Dom::Interval(Some((lo, hi))) => format!("in [{lo:.2}, {hi:.2}]"),
        Dom::Interval(None) => "empty".into(),
    }
}

/// Whether one rule's goal can be rewarded in the states its condition admits.
fn rewardable(
    p: &Primitive,
    cond: &Condition,
    doms: &[Dom],
    space: &StateSpace,
    goal_id: &str,
) -> (f64, Option<(String, String)>) {
    let dist = &p.params.distance;
    let rho = p.params.rho;
    // (conjunction, its per-attribute terms) for the conjunctions that admit some state.
    let per_conj: Vec<(&[Cmp], Terms)> = cond
        .any
        .iter()
        .filter_map(|c| Some((c.as_slice(), terms(p, doms, c)?)))
        .collect();
    if per_conj.is_empty() {
        return (
            f64::INFINITY,
            Some((
                "its condition admits no state (it contradicts itself)".into(),
                "fix the condition, e.g. `sL == 1 and sL == 0` can never hold".into(),
            )),
        );
    }
    let least = |t: &[(usize, f64, f64)]| dist.combine(t.iter().map(|x| x.1).sum());
    let most = |t: &[(usize, f64, f64)]| dist.combine(t.iter().map(|x| x.2).sum());
    let best_least = per_conj.iter().map(|(_, t)| least(t)).fold(f64::INFINITY, f64::min);
    let best_most = per_conj.iter().map(|(_, t)| most(t)).fold(f64::NEG_INFINITY, f64::max);
    let ty = p.ty.as_str();
    let near = matches!(p.ty, GoalType::Maintenance | GoalType::Achievement);
    let ok = match (p.ty, p.avoidance) {
        (GoalType::Maintenance | GoalType::Achievement, _) => best_least < rho,
        (GoalType::Avoidance, AvoidanceMode::MovingAway) => {
            // Least distance over every state: the previous state can be any.
            let all = terms(p, doms, &[]).unwrap_or_default();
            best_most > least(&all)
        }
        _ => best_most > rho,
    };
    if ok {
        return (best_least, None);
    }
    if near {
        // The attribute that contributes most in the conjunction that comes closest.
        let (conj, t) = per_conj
            .iter()
            .min_by(|a, b| least(&a.1).total_cmp(&least(&b.1)))
            .expect("non-empty");
        let &(i, lo, _) = t
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a goal constrains an attribute");
        let name = &space.attributes[i].name;
        let subject = if p.ty == GoalType::Achievement {
            format!("the change of `{name}`")
        } else {
            format!("`{name}`")
        };
        let set = narrow(&doms[i], i, conj);
        let why = format!(
            "its {ty} goal `{goal_id}` cannot be rewarded while the condition holds: {subject} (the condition \
             leaves `{name}` {}) never comes within reach of the goal's {}, so the distance is at least \
             {best_least:.2} ≥ ρ = {rho} (`{name}` alone adds {lo:.2})",
            describe_set(&set),
            p.goal[i]
        );
        let fix = format!(
            "leave `{name}` free in goal `{goal_id}` (`free = [\"{name}\"]` in its catalog) if the goal does not mean it, \
             or pair the condition with a goal it allows"
        );
        (best_least, Some((why, fix)))
    } else {
        let why = format!(
            "its {ty} goal `{goal_id}` cannot be rewarded while the condition holds: every state the condition admits \
             is within {best_most:.2} of it, not farther than ρ = {rho}"
        );
        let fix = "use a maintenance rule for this goal, or a goal the condition keeps farther away".to_string();
        (best_least, Some((why, fix)))
    }
}

/// Candidate values of attribute `i` for the shadowing enumeration.
fn candidates(dom: &Dom, i: usize, conds: &[&Condition]) -> Vec<f64> {
    match dom {
        Dom::Finite(v) => v.clone(),
        Dom::Interval(None) => vec![],
        Dom::Interval(Some((lo, hi))) => {
            let mut c: Vec<f64> = vec![*lo, *hi];
            for cond in conds {
                for conj in &cond.any {
                    c.extend(
                        conj.iter()
                            .filter(|x| x.attr == i && x.value >= *lo && x.value <= *hi)
                            .map(|x| x.value),
                    );
                }
            }
            c.sort_by(f64::total_cmp);
            c.dedup();
            let mids: Vec<f64> = c.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
            c.extend(mids);
            c.sort_by(f64::total_cmp);
            c
        }
    }
}

/// Checks every rule of a compound reward (`rules`, in order, whose conditions read the state
/// as `on` says), written in `space`.
pub fn check(rules: &[Rule], on: RewardOn, space: &StateSpace) -> RulesReport {
    let doms: Vec<Dom> = space.attributes.iter().map(|a| domain(&a.binning, on)).collect();
    let conds: Vec<&Condition> = rules.iter().map(|r| &r.condition).collect();
    // Attributes some condition mentions; the others do not change any truth value.
    let mut mentioned: Vec<usize> = conds
        .iter()
        .flat_map(|c| c.any.iter().flatten().map(|x| x.attr))
        .collect();
    mentioned.sort_unstable();
    mentioned.dedup();
    let cand: Vec<Vec<f64>> = mentioned.iter().map(|&i| candidates(&doms[i], i, &conds)).collect();
    let total = cand.iter().fold(1u64, |n, v| n.saturating_mul(v.len() as u64));
    let fires: Vec<Option<bool>> = if total <= MAX_ENUMERATION {
        let mut fires = vec![false; rules.len()];
        let mut point = vec![0.0; space.len()];
        let mut digits = vec![0usize; mentioned.len()];
        for _ in 0..total {
            for (k, &i) in mentioned.iter().enumerate() {
                point[i] = cand[k][digits[k]];
            }
            if let Some(j) = conds.iter().position(|cond| cond.holds(&point)) {
                fires[j] = true;
            }
            // Next point (mixed radix).
            for k in 0..digits.len() {
                digits[k] += 1;
                if digits[k] < cand[k].len() {
                    break;
                }
                digits[k] = 0;
            }
        }
        fires.into_iter().map(Some).collect()
    } else {
        vec![None; rules.len()]
    };
    let checks = rules
        .iter()
        .enumerate()
        .map(|(index, r)| {
            let (least_distance, unrewardable) = rewardable(&r.reward, &r.condition, &doms, space, &r.goal_id);
            RuleCheck {
                index,
                fires: fires[index],
                unrewardable,
                least_distance,
            }
        })
        .collect();
    RulesReport { rules: checks }
}

// The tests of this module: tests/integration/learn_reward_rulecheck.rs.
