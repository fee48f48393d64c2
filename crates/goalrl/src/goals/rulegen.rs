//! Rule generation: compound rewards the robot writes for itself (the paper's Section 6.1).
//!
//! The paper's compound rewards (Section 5, Functions 1–3) are if-then rules written by hand:
//! in a situation (a condition on the sensors), pursue a primitive goal with a goal type. Section
//! 6.1 asks whether an agent could generate them: find regions of the state space by a coarse
//! clustering of experience, map each region to a primitive goal, and tell complementary goals
//! from conflicting ones. [`generate`] does that from random-policy experience alone:
//!
//! 1. **Experience.** A uniformly random policy drives the robot for `steps` steps
//!    ([`crate::goals::generate::gather`], the same experience as goal generation with the same seed).
//! 2. **Goals.** SART goal generation ([`crate::goals::generate::generate`]): state goals and event
//!    goals, screened. Every valid state goal becomes three candidates (maintain, approach,
//!    avoid), every valid event goal one (achieve): [`crate::goals::relate::candidates`].
//! 3. **Regions.** A coarse SART clustering of the sensed part of the states
//!    ([`crate::goals::regions::find`]), each region a condition of the rule language.
//! 4. **Relations.** Every pair of candidates measured on the experience
//!    ([`crate::goals::relate::relate`]).
//! 5. **The compound goal (target).** The rules serve one goal, the compound goal of Section
//!    6.1's "map the regions (primitive goal) with the goal state (compound goal)". Unless given
//!    ([`RuleGenParams::target`]), it is the maintenance candidate whose rules (step 6) would
//!    cover the most experienced steps — the goal that the most of the experience can be led
//!    to — ties broken by more rewarded steps, then by catalog order.
//! 6. **One rule per region.** In region `R` (the steps whose state `R`'s condition takes first,
//!    as a rule list in region order would see them), a candidate `g` is *eligible* when the
//!    rule checker ([`crate::learn::reward::rulecheck`]) finds it rewardable under `R`'s condition, it is
//!    rewarded on at least [`RuleGenParams::min_in_region`] of `R`'s steps (reachable from the
//!    region), on at most [`RuleGenParams::max_opportunity`] of them (a goal the random policy
//!    already meets nearly always teaches nothing), and its relation to the target is not
//!    conflicting. How much an eligible goal helps toward the target is its lift, how much more
//!    often its reward is followed by the target's within `k` steps than the region's average
//!    step is:
//!
//!    `lift_R(g) = P(target_(t,t+k] | S_t ∈ R, g_t) / P(target_(t,t+k] | S_t ∈ R)`,
//!
//!    and among those that are *complementary from the region* (`lift_R(g) ≥ λ`) it takes the
//!    one of largest opportunity `P(g_t | S_t ∈ R)` (a reachable, complementary goal with the
//!    largest opportunity from that region), ties broken by the larger lift, then by
//!    candidate order. Where the target itself is eligible, the rule is the target (the
//!    compound goal is pursued directly wherever it can be). A region where no candidate
//!    qualifies gets no rule (its steps earn φ).
//! 7. **A catch-all.** Steps that no region takes form a last region `true`, treated alike, when
//!    there are at least `min_in_region` of them.
//! 8. **Check.** The rules are compiled with [`Compound::from_catalogs`], which runs the rule
//!    checker; a rule it reports as never firing is dropped and the set compiled again (a rule
//!    whose region holds experienced steps always fires, so this is a safeguard), so the result
//!    always loads.
//!
//! The result is written in the rules format (`rules/*.toml`) with a comment per rule saying why
//! it was chosen ([`GeneratedRules::rules_toml`]), beside the two generated catalogs its rules
//! name. Everything is a function of the arena, the parameters and the seed: the same bytes
//! whatever the number of threads.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use goalrl_sim::Simulator;

use crate::error::{Error, Result};
use crate::goals::generate::{gather, GenerateParams};
use crate::goals::regions::{Region, RegionParams};
use crate::goals::relate::{Bits, Candidate, RelateParams, Relation, Verdict};
use crate::learn::env::{ActionSet, EpuckEnv};
use crate::learn::goal::Catalog;
use crate::learn::reward::compound::{Compound, RuleSpec, RulesSpec};
use crate::learn::reward::{GoalType, RewardParams};
use crate::learn::space::StateSpace;

/// Rule generation's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RuleGenParams {
    /// Goal generation: steps of random experience (default 100,000), seed (default 1), SART
    /// vigilance for the goals (default 0.85), screening.
    pub goals: GenerateParams,
    /// Region finding (default: SART vigilance 0.6 over the sensors).
    pub regions: RegionParams,
    /// The relation measures (default: `k` = 8 steps, λ = 1.5, 20 rewarded steps).
    pub relate: RelateParams,
    /// The compound goal, as `maintain G3` (a verb and a goal id), or `None` for the hub of the
    /// relations (see the module docs).
    pub target: Option<String>,
    /// Least rewarded steps of a candidate within a region for it to be reachable there
    /// (default 30).
    pub min_in_region: u64,
    /// Largest share of a region's steps on which a candidate may already be rewarded under the
    /// random policy (default 0.95).
    pub max_opportunity: f64,
    /// ρ, σ, φ and the distance of the rewards (default: the paper's).
    pub reward: RewardParams,
}

impl Default for RuleGenParams {
    fn default() -> Self {
        Self {
            goals: GenerateParams::default(),
            regions: RegionParams::default(),
            relate: RelateParams::default(),
            target: None,
            min_in_region: 30,
            max_opportunity: 0.95,
            reward: RewardParams::default(),
        }
    }
}

/// Why a rule was chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Choice {
    /// The region (its id, `R1`, …, or `else` for the catch-all).
    pub region: String,
    /// The region in words.
    pub region_words: String,
    /// The region's steps (first match).
    pub region_steps: u64,
    /// The region's share of the steps.
    pub region_share: f64,
    /// The chosen candidate, e.g. `maintain G3`.
    pub candidate: String,
    /// Its goal's meaning.
    pub meaning: String,
    /// `P(g_t | S_t ∈ R)`.
    pub opportunity: f64,
    /// `lift_R(g)`.
    pub lift: f64,
    /// The global relation of the candidate to the target (`None` for the target itself).
    pub relation: Option<Verdict>,
    /// Eligible candidates in the region.
    pub eligible: usize,
}

/// A generated rule set, with the catalogs its rules name and the evidence.
#[derive(Debug, Clone)]
pub struct GeneratedRules {
    /// The rules, as a rules file would hold them (`goals` names the catalog files to write
    /// beside it).
    pub spec: RulesSpec,
    /// The generated state goals.
    pub states: Catalog,
    /// The generated event goals.
    pub events: Catalog,
    /// The regions found (without the catch-all).
    pub regions: Vec<Region>,
    /// The compound goal, e.g. `maintain G3`, and its meaning.
    pub target: (String, String),
    /// Why the target: how many candidates lead to it.
    pub target_reason: String,
    /// One per rule, in order.
    pub choices: Vec<Choice>,
    /// Regions without a rule, and why.
    pub skipped: Vec<String>,
    /// The compiled rules (checked).
    pub compound: Compound,
    /// The arena's name.
    pub arena: String,
    /// The parameters.
    pub params: RuleGenParams,
}

/// The experience's states and each candidate's rewarded steps, for rule generation.
struct Evidence {
    states: Vec<f64>,
    cands: Vec<Candidate>,
    bits: Vec<Bits>,
}

/// A region (or the catch-all) as rule generation sees it.
struct Slot {
    when: String,
    rid: String,
    words: String,
    in_r: Bits,
    n_r: u64,
    /// `(candidate, its rewarded steps in the region, their count, opportunity)`.
    eligible: Vec<(usize, Bits, u64, f64)>,
}

impl Slot {
    fn new(which: Option<usize>, when: &str, rid: &str, words: &str, assign: &[Option<usize>], hi: usize) -> Self {
        let in_r = region_bits(assign, which, hi);
        Slot {
            when: when.to_string(),
            rid: rid.to_string(),
            words: words.to_string(),
            n_r: in_r.count(),
            in_r,
            eligible: Vec::new(),
        }
    }
}

/// A region's chosen goal.
#[derive(Debug, Clone, Copy)]
struct Pick {
    g: usize,
    lift: f64,
    opp: f64,
    eligible: usize,
}

/// The steps `1..hi` that `assign` gives to region `which` (`None`: to no region).
fn region_bits(assign: &[Option<usize>], which: Option<usize>, hi: usize) -> Bits {
    let mut b = Bits::new(assign.len());
    for (t, a) in assign.iter().enumerate().take(hi).skip(1) {
        if *a == which {
            b.set(t);
        }
    }
    b
}

/// Generates a rule set for the arena of `sim` (see the module docs). `name` names the rule set
/// (a plain file name) and `catalog_files` are the names its `goals` field gives the two
/// generated catalogs (states, events), as they will be written beside the rules file.
pub fn generate(
    sim: &Simulator,
    space: &StateSpace,
    actions: ActionSet,
    name: &str,
    catalog_files: [&str; 2],
    p: &RuleGenParams,
) -> Result<GeneratedRules> {
    check_params(space, p)?;
    // Steps 1–2: the experience and the goals.
    let (states_cat, events_cat) = crate::goals::generate::generate(sim, space, actions, &p.goals)?;
    let catalogs = [states_cat.clone(), events_cat.clone()];
    let ev = gather_evidence(sim, space, actions, &catalogs, p)?;
    // Steps 4 and 3: the relations and the regions.
    let relations = crate::goals::relate::relate(&ev.bits, &p.relate)?;
    let regions = crate::goals::regions::find(&ev.states, space, &p.regions)?;
    let assign = crate::goals::regions::assign(&regions, &ev.states, space);
    let hi = assign.len().saturating_sub(p.relate.k as usize);
    let mut gen = RuleGen {
        name,
        space,
        catalog_files,
        catalogs: &catalogs,
        p,
        origin: format!("generated rules `{name}`"),
        ev,
        relations,
        slots: region_slots(&regions, &assign, hi, p.min_in_region),
    };
    gen.fill_eligible();
    // Steps 5–7: the target and a rule per region.
    let target = gen.target()?;
    let picks = gen.choose(target);
    let measured = hi.saturating_sub(1).max(1) as f64;
    let target_reason = gen.target_reason(&picks, measured);
    let (mut rules, mut choices, mut skipped) = gen.rules(&picks, target, measured, &sim.arena().name)?;
    // Step 8: the check.
    let compound = gen.compile(&mut rules, &mut choices, &mut skipped)?;
    let t = &gen.ev.cands[target];
    let mut spec = gen.spec_of(rules);
    spec.description = format!(
        "Generated from {} random-policy steps in `{}`: {} regions, each mapped to a goal that leads to the compound goal {} ({})",
        p.goals.steps,
        sim.arena().name,
        regions.len(),
        t.label(),
        t.meaning
    );
    Ok(GeneratedRules {
        spec,
        states: states_cat,
        events: events_cat,
        regions,
        target: (t.label(), t.meaning.clone()),
        target_reason,
        choices,
        skipped,
        compound,
        arena: sim.arena().name.clone(),
        params: p.clone(),
    })
}

/// Checks the parameters that goal generation does not: the regions', the relations' and
/// `max_opportunity`.
fn check_params(space: &StateSpace, p: &RuleGenParams) -> Result<()> {
    p.regions.validate("rules generate", space)?;
    p.relate.validate("rules generate")?;
    if !(p.max_opportunity.is_finite() && p.max_opportunity > 0.0 && p.max_opportunity <= 1.0) {
        return Err(Error::invalid(
            "rules generate",
            "max_opportunity",
            format!("is {}", p.max_opportunity),
            "use a share in (0, 1], e.g. 0.95",
        ));
    }
    Ok(())
}

/// Step 1 and the candidates of step 2: the random-policy experience (the same as goal
/// generation's, with the same seed) and each candidate's rewarded steps on it.
fn gather_evidence(
    sim: &Simulator,
    space: &StateSpace,
    actions: ActionSet,
    catalogs: &[Catalog; 2],
    p: &RuleGenParams,
) -> Result<Evidence> {
    let mut env = EpuckEnv::new(sim.clone(), space.clone(), actions, p.goals.seed)?;
    let exp = gather(&mut env, p.goals.steps, p.goals.seed);
    let cands = crate::goals::relate::candidates(catalogs, &p.reward)?;
    if cands.is_empty() {
        return Err(Error::parameter(
            "steps",
            "goal generation found no valid goal",
            "gather more experience (more steps) or change the vigilance",
        ));
    }
    let bits = crate::goals::relate::rewarded(&cands, &exp.states, space);
    Ok(Evidence {
        states: exp.states,
        cands,
        bits,
    })
}

/// The regions as slots, and a catch-all for the steps none takes (step 7) when there are at
/// least `min_in_region` of them.
fn region_slots(regions: &[Region], assign: &[Option<usize>], hi: usize, min_in_region: u64) -> Vec<Slot> {
    let mut slots: Vec<Slot> = regions
        .iter()
        .enumerate()
        .map(|(i, r)| Slot::new(Some(i), &r.condition, &r.id, &r.words, assign, hi))
        .collect();
    let uncovered = assign.iter().take(hi).skip(1).filter(|a| a.is_none()).count() as u64;
    if uncovered >= min_in_region && regions.last().is_none_or(|r| r.condition != "true") {
        slots.push(Slot::new(None, "true", "else", "no region above", assign, hi));
    }
    slots
}

/// The rules, why each was chosen, and the regions without a rule.
type RuleList = (Vec<RuleSpec>, Vec<Choice>, Vec<String>);

/// Rule generation once the experience is measured: the evidence, the relations, the slots,
/// and what a rules file of the set needs (its name, space and catalogs).
struct RuleGen<'a> {
    name: &'a str,
    space: &'a StateSpace,
    catalog_files: [&'a str; 2],
    catalogs: &'a [Catalog; 2],
    p: &'a RuleGenParams,
    /// Where compile errors say the rules come from.
    origin: String,
    ev: Evidence,
    /// Every pair of candidates, in the order (0,1), (0,2), …
    relations: Vec<Relation>,
    slots: Vec<Slot>,
}

impl RuleGen<'_> {
    /// The relation of candidates `a` and `b` (either order).
    fn rel(&self, a: usize, b: usize) -> &Relation {
        let (lo, hi) = (a.min(b), a.max(b));
        let n = self.ev.cands.len();
        // Index of (lo, hi) in the order (0,1), (0,2), …
        let idx = lo * n - lo * (lo + 1) / 2 + (hi - lo - 1);
        let r = &self.relations[idx];
        debug_assert!(r.a == lo && r.b == hi);
        r
    }

    /// A rules file of the set holding `rules`.
    fn spec_of(&self, rules: Vec<RuleSpec>) -> RulesSpec {
        RulesSpec {
            name: self.name.to_string(),
            description: String::new(),
            space: self.space.name.clone(),
            goals: self.catalog_files.iter().map(|s| s.to_string()).collect(),
            rules,
        }
    }

    /// Whether the rule checker finds candidate `c` rewardable under the condition `when`.
    fn rewardable(&self, when: &str, c: &Candidate) -> bool {
        let spec = self.spec_of(vec![RuleSpec {
            when: when.to_string(),
            ty: c.ty,
            goal: c.goal.clone(),
            paper: String::new(),
        }]);
        Compound::from_catalogs(&spec, &self.origin, self.catalogs, &self.p.reward).is_ok()
    }

    /// Eligibility that does not depend on the target, for every slot: rewardable under the
    /// condition (the rule checker), reachable (rewarded on ≥ min_in_region of the region's
    /// steps), not already met nearly always.
    fn fill_eligible(&mut self) {
        let eligible: Vec<_> = self.slots.iter().map(|sl| self.eligible_in(sl)).collect();
        for (sl, e) in self.slots.iter_mut().zip(eligible) {
            sl.eligible = e;
        }
    }

    /// The candidates eligible in `sl` regardless of the target (see [`Self::fill_eligible`]).
    fn eligible_in(&self, sl: &Slot) -> Vec<(usize, Bits, u64, f64)> {
        let p = self.p;
        let n_r = sl.n_r;
        self.ev
            .cands
            .par_iter()
            .enumerate()
            .filter_map(|(g, c)| {
                let with = sl.in_r.and(&self.ev.bits[g]);
                let n_g = with.count();
                let opp = n_g as f64 / n_r.max(1) as f64;
                (n_g >= p.min_in_region && opp <= p.max_opportunity && self.rewardable(&sl.when, c))
                    .then_some((g, with, n_g, opp))
            })
            .collect()
    }

    /// For a target `t`: per slot, the complementary (lift ≥ λ) eligible candidate of largest
    /// opportunity, not conflicting with the target (step 6).
    fn choose(&self, t: usize) -> Vec<Option<Pick>> {
        let soon = self.ev.bits[t].within(self.p.relate.k as usize);
        self.slots.iter().map(|sl| self.choose_in(sl, t, &soon)).collect()
    }

    /// Step 6 in one slot: `soon` are the steps the target's reward follows within `k`.
    fn choose_in(&self, sl: &Slot, t: usize, soon: &Bits) -> Option<Pick> {
        let lam = self.p.relate.lift;
        let base = sl.in_r.and_count(soon) as f64 / sl.n_r.max(1) as f64;
        if base == 0.0 {
            return None;
        }
        let mut n_elig = 0;
        let mut best: Option<Pick> = None;
        let target_here = sl.eligible.iter().any(|e| e.0 == t);
        for (g, with, n_g, opp) in &sl.eligible {
            if *g != t && self.rel(*g, t).verdict == Verdict::Conflicting {
                continue;
            }
            n_elig += 1;
            // lift_R(g) = P(target_(t,t+k] | S_t ∈ R, g_t) / P(target_(t,t+k] | S_t ∈ R)
            let lift = with.and_count(soon) as f64 / *n_g as f64 / base;
            // Where the compound goal itself can be held, the rule holds it.
            if target_here {
                if *g == t {
                    best = Some(Pick {
                        g: t,
                        lift,
                        opp: *opp,
                        eligible: 0,
                    });
                }
                continue;
            }
            if lift < lam {
                continue;
            }
            if best
                .as_ref()
                .is_none_or(|b| *opp > b.opp || (*opp == b.opp && lift > b.lift))
            {
                best = Some(Pick {
                    g: *g,
                    lift,
                    opp: *opp,
                    eligible: 0,
                });
            }
        }
        best.map(|b| Pick { eligible: n_elig, ..b })
    }

    /// The experienced steps in the slots that `picks` give a rule.
    fn covered(&self, picks: &[Option<Pick>]) -> u64 {
        picks
            .iter()
            .zip(&self.slots)
            .filter(|(c, _)| c.is_some())
            .map(|(_, s)| s.n_r)
            .sum()
    }

    /// Step 5, the target: the one given, or the maintenance candidate whose rules would cover
    /// the most steps (ties: more rewarded steps, then catalog order).
    fn target(&self) -> Result<usize> {
        let cands = &self.ev.cands;
        Ok(match &self.p.target {
            Some(label) => cands.iter().position(|c| c.label() == *label).ok_or_else(|| {
                Error::parameter_value(
                    "target",
                    label,
                    "is no candidate of the generated goals",
                    format!(
                        "give a verb and a goal id, e.g. `maintain {}` (see the generated catalogs)",
                        cands.first().map_or("G1", |c| c.goal.as_str())
                    ),
                )
            })?,
            None => {
                let scored: Vec<(usize, u64, u64)> = (0..cands.len())
                    .into_par_iter()
                    .filter(|&t| cands[t].ty == GoalType::Maintenance)
                    .map(|t| (t, self.covered(&self.choose(t)), self.ev.bits[t].count()))
                    .collect();
                scored
                    .iter()
                    .max_by(|x, y| x.1.cmp(&y.1).then(x.2.cmp(&y.2)).then(y.0.cmp(&x.0)))
                    .map(|x| x.0)
                    .ok_or_else(|| {
                        Error::parameter(
                            "steps",
                            "goal generation found no valid state goal to serve as the compound goal",
                            "gather more experience (more steps) or change the vigilance",
                        )
                    })?
            }
        })
    }

    /// Why the target, in words: from how many slots a goal leads to it, covering what share of
    /// the `measured` steps.
    fn target_reason(&self, picks: &[Option<Pick>], measured: f64) -> String {
        format!(
            "from {} of the {} regions (with the catch-all) a complementary goal leads to it, covering {:.1}% of the steps{}",
            picks.iter().filter(|c| c.is_some()).count(),
            self.slots.len(),
            100.0 * self.covered(picks) as f64 / measured,
            if self.p.target.is_some() {
                "; chosen as the target"
            } else {
                "; the most of any maintenance goal"
            }
        )
    }

    /// The rules of `picks` with why each was chosen, and the slots without a rule (the
    /// skipped, with why); refused when there is no rule at all (`arena` names the arena).
    fn rules(&self, picks: &[Option<Pick>], target: usize, measured: f64, arena: &str) -> Result<RuleList> {
        let mut rules = Vec::new();
        let mut choices = Vec::new();
        let mut skipped = Vec::new();
        for (sl, pick) in self.slots.iter().zip(picks) {
            let share = sl.n_r as f64 / measured;
            match pick {
                Some(pk) => {
                    let c = &self.ev.cands[pk.g];
                    rules.push(RuleSpec {
                        when: sl.when.clone(),
                        ty: c.ty,
                        goal: c.goal.clone(),
                        paper: format!("{}: {} -> {} ({})", sl.rid, sl.words, c.label(), c.meaning),
                    });
                    choices.push(Choice {
                        region: sl.rid.clone(),
                        region_words: sl.words.clone(),
                        region_steps: sl.n_r,
                        region_share: share,
                        candidate: c.label(),
                        meaning: c.meaning.clone(),
                        opportunity: pk.opp,
                        lift: pk.lift,
                        relation: (pk.g != target).then(|| self.rel(pk.g, target).verdict),
                        eligible: pk.eligible,
                    });
                }
                None => skipped.push(format!(
                    "{} ({}; {:.1}% of the steps): no eligible goal leads to the target (lift ≥ {})",
                    sl.rid,
                    sl.words,
                    100.0 * share,
                    self.p.relate.lift
                )),
            }
        }
        if rules.is_empty() {
            return Err(Error::parameter_value(
                "steps",
                self.p.goals.steps,
                format!(
                    "no region of the experience in `{}` has a goal that leads to the compound goal {}, so there is no rule to write",
                    arena,
                    self.ev.cands[target].label()
                ),
                "gather more experience (more steps), or give another compound goal (the target)",
            ));
        }
        Ok((rules, choices, skipped))
    }

    /// Step 8: compiles and checks the rules, dropping those the checker says never fire (a
    /// safeguard: see the module docs) with their choices, and saying so in `skipped`.
    fn compile(
        &self,
        rules: &mut Vec<RuleSpec>,
        choices: &mut Vec<Choice>,
        skipped: &mut Vec<String>,
    ) -> Result<Compound> {
        let (catalogs, reward) = (self.catalogs, &self.p.reward);
        loop {
            let spec = self.spec_of(rules.clone());
            match Compound::from_catalogs(&spec, &self.origin, catalogs, reward) {
                Ok(c) => return Ok(c),
                Err(e) => {
                    // The culprit: the last rule of the shortest prefix that fails.
                    let bad = (1..=rules.len())
                        .find(|&m| {
                            Compound::from_catalogs(&self.spec_of(rules[..m].to_vec()), &self.origin, catalogs, reward)
                                .is_err()
                        })
                        .map(|m| m - 1);
                    match bad {
                        Some(i) if rules.len() > 1 => {
                            skipped.push(format!("{}: dropped, {e}", choices[i].region));
                            rules.remove(i);
                            choices.remove(i);
                        }
                        _ => return Err(e),
                    }
                }
            }
        }
    }
}

fn quoted(s: &str) -> String {
    toml::Value::from(s).to_string()
}

fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

impl GeneratedRules {
    /// The rules file: `header` lines first (as comments, e.g. the command line), then how the
    /// rules were made, then the rules, each with a comment saying why it was chosen.
    pub fn rules_toml(&self, header: &[String]) -> String {
        let mut s = String::new();
        for h in header {
            s.push_str(&format!("# {h}\n"));
        }
        let p = &self.params;
        s.push_str(&format!(
            "#\n# Compound rules generated from experience (the paper's Section 6.1; docs/EXTENSIONS.md):\n\
             # {} uniformly random steps in `{}` (seed {}); goals by SART (vigilance {}); regions by a coarse\n\
             # SART over the sensors (vigilance {}, purity {}); relations over k = {} steps, lift {}.\n\
             # Compound goal (target): {} ({}): {}.\n\
             # Each rule: the target where it can be held; elsewhere, of the goals after whose reward the\n\
             # target comes sooner (lift = P(target within k | region, goal rewarded) / P(target within k | region)\n\
             # at least {}), the one rewarded most often in the region.\n",
            p.goals.steps,
            self.arena,
            p.goals.seed,
            p.goals.sart.vigilance,
            p.regions.sart.vigilance,
            p.regions.purity,
            p.relate.k,
            p.relate.lift,
            self.target.0,
            self.target.1,
            self.target_reason,
            p.relate.lift
        ));
        for k in &self.skipped {
            s.push_str(&format!("# No rule: {k}\n"));
        }
        s.push_str(&format!(
            "name = {}\ndescription = {}\nspace = {}\ngoals = [{}]\n",
            quoted(&self.spec.name),
            quoted(&self.spec.description),
            quoted(&self.spec.space),
            self.spec.goals.iter().map(|g| quoted(g)).collect::<Vec<_>>().join(", ")
        ));
        for (r, c) in self.spec.rules.iter().zip(&self.choices) {
            s.push_str(&format!(
                "\n# {} ({}; {} of the steps): {} ({}): rewarded on {} of the region's random steps; the target follows\n\
                 # within {} steps {:.2}x as often as from the region's average step; {} eligible candidates{}.\n",
                c.region,
                c.region_words,
                pct(c.region_share),
                c.candidate,
                c.meaning,
                pct(c.opportunity),
                p.relate.k,
                c.lift,
                c.eligible,
                match c.relation {
                    Some(v) => format!("; relation to the target: {}", v.as_str()),
                    None => "; it is the target itself".to_string(),
                }
            ));
            s.push_str(&format!(
                "[[rule]]\nwhen = {}\ntype = {}\ngoal = {}\npaper = {}\n",
                quoted(&r.when),
                quoted(r.ty.as_str()),
                quoted(&r.goal),
                quoted(&r.paper)
            ));
        }
        s
    }
}

// The tests of this module: tests/integration/goals_rulegen.rs.
