//! The paper's claims and their tests, in the paper's order: Section 3.2 (the reward's size),
//! Section 4.1 (maintenance, opportunity, the small arena), 4.2 (approach), 4.3 (avoidance),
//! 4.4 (achievement, granularity), Section 5.2 (compound rewards) and Section 6 (the
//! conclusions: all valid goals learnt, the state vector's attributes, the order of the goal
//! types). Each test's condition is stated in its `test` text; docs/REPRODUCTION.md ("The
//! paper's claims") gives the reasons for each choice.

use super::run::{
    and, lead_rank, mean, median, p_text, random, reachable, rows, small, steps_to_lead, verdicts, Need, Numbers,
    Outcome, Run, Spec,
};
use super::stats::{kendall, mann_whitney, mann_whitney_min_p, upper_p, SignTest};
use super::Claim;
use crate::agreement::{ALPHA, REL_TOLERANCE};
use crate::prose::num;
use crate::results::{ExperimentResult, RowResult};

const T1: &str = "table1-maintenance";
const T2: &str = "table2-approach";
const T3: &str = "table3-avoidance";
const T4: &str = "table4-achievement";
const SMALL: &str = "small-arena";
const T5: &str = "table5-compound";
/// The granularity sensitivity runs: Tables 4 and 1 with finer wheel-speed and orientation bins.
const FINER4: &str = "granularity-table4-";
const FINER1: &str = "granularity-table1-";

/// Section 4.1's goals met in open space (M1 "high") and those that need a wall (G5, G8 and the
/// corner goal G9).
const OPEN: [&str; 8] = ["G1", "G2", "G3", "G4", "G6", "G7", "G10", "G12"];
const WALL: [&str; 3] = ["G5", "G8", "G9"];

const REPRODUCE: &str = "`goalrl reproduce` runs every experiment these claims need";
const GRANULARITY4: &str = "the granularity sensitivity runs would test it: Table 4 again with finer wheel-speed and \
orientation bins, experiment ids `granularity-table4-<bins>` (e.g. `granularity-table4-17`, `granularity-table4-33`), \
run with `goalrl run` beside `table4-achievement`";
const GRANULARITY1: &str = "the granularity sensitivity runs would test it: Table 1 again with finer wheel-speed and \
orientation bins, experiment ids `granularity-table1-<bins>` (e.g. `granularity-table1-17`), run with `goalrl run` \
beside `table1-maintenance`";

/// Every claim of the paper tested on `exps` ([`super::run::evaluate`] of [`specs`]): what
/// `results.json`'s `claims` holds.
pub fn evaluate(exps: &[ExperimentResult]) -> Vec<Claim> {
    super::run::evaluate(&specs(), exps)
}

/// Every claim, in the paper's order.
pub fn specs() -> Vec<Spec> {
    vec![
        high_reward_claim(),
        maintenance_learned_claim(),
        wall_opportunity_claim(),
        counting_argument_claim(),
        g9_not_learned_claim(),
        g11_unreasonable_claim(),
        small_arena_learnt_claim(),
        small_arena_opportunity_claim(),
        approach_all_claim(),
        irrespective_claim(),
        avoidance_all_claim(),
        avoid_rare_claim(),
        achievement_easy_claim(),
        achievement_few_claim(),
        achievement_never_claim(),
        granularity_claim(),
        wall_following_claim(),
        wall_following_eventually_claim(),
        obstacle_avoidance_claim(),
        track_following_claim(),
        valid_learnt_claim(),
        slower_opportunity_claim(),
        orientation_claim(),
        types_order_claim(),
    ]
}

fn spec(
    id: &'static str,
    section: &'static str,
    quote: &'static str,
    test: String,
    needs: &[Need],
    run: fn(&Run) -> Outcome,
) -> Spec {
    Spec {
        id,
        section,
        quote,
        test,
        needs: needs.to_vec(),
        how: REPRODUCE,
        run,
    }
}

// --- Section 3.2 and 4.1 ---------------------------------------------------------------------

fn high_reward_claim() -> Spec {
    use Need::Id;
    spec(
        "high-reward",
        "Section 3.2",
        "Since the approach and avoidance functions (detailed in section 3.3) reward the approach \
            and the avoidance attempts irrespective of the distance between the current and the \
            goal state, the cumulative reward for the agent is very high.",
        format!(
            "M5 (% of steps rewarded) of the 24 approach and avoidance rows against the 12 \
            maintenance rows of the same goals: one-sided Mann–Whitney U at {ALPHA}; supported \
            when p < {ALPHA}."
        ),
        &[Id(T1), Id(T2), Id(T3)],
        high_reward,
    )
}

fn high_reward(run: &Run) -> Outcome {
    let m5 = |id: &str| -> Result<Vec<f64>, String> { Ok(run.exp(id)?.goals.iter().map(|g| mean(g, "M5")).collect()) };
    let mut pa = m5(T2)?;
    pa.extend(m5(T3)?);
    let pm = m5(T1)?;
    let t = mann_whitney(&pa, &pm).ok_or("no rows")?;
    let mut n = Numbers::default();
    let (a, m) = (
        n.add("median_m5_approach_avoidance", median(&pa)),
        n.add("median_m5_maintenance", median(&pm)),
    );
    n.add("u", t.u);
    n.add("p", t.p);
    let reason = format!(
        "Median M5: approach and avoidance {}%, maintenance {}% (U = {}, {}).",
        num(a),
        small(m),
        num(t.u),
        p_text(t.p)
    );
    n.tested(t.p < ALPHA, reason)
}

/// Of `names` in `e`, those learned against the random policy and those not.
fn split<'a>(e: &ExperimentResult, names: &[&'a str]) -> Result<(Vec<&'a str>, Vec<&'a str>), String> {
    let r = rows(e, names)?;
    let v = verdicts(e, &r)?;
    let (mut yes, mut no) = (Vec::new(), Vec::new());
    for (name, learned) in names.iter().zip(v) {
        if learned {
            yes.push(*name)
        } else {
            no.push(*name)
        }
    }
    Ok((yes, no))
}

fn maintenance_learned_claim() -> Spec {
    use Need::Id;
    spec(
        "maintenance-learned",
        "Section 4.1",
        "This measure is high for G1, G2, G3, G4, G6, G7, G10 and G12 indicating that the robot \
            is able to maintain those goals. However, that measure is very low for goal G5 and \
            zero for G8 which shows that the robot is not able to learn to maintain those goal \
            states.",
        "Learned against the random policy (table1-maintenance): supported when all eight of \
            G1–G4, G6, G7, G10, G12 are learned and neither G5 nor G8 is. The paper's reading \
            (M1 ≥ 5) of the eight is shown beside it."
            .into(),
        &[Id(T1)],
        maintenance_learned,
    )
}

fn maintenance_learned(run: &Run) -> Outcome {
    let e = run.exp(T1)?;
    let (yes, no) = split(e, &OPEN)?;
    let (low_yes, _) = split(e, &["G5", "G8"])?;
    let reading = rows(e, &OPEN)?
        .iter()
        .filter(|g| g.learned.reading == Some(true))
        .count();
    let mut n = Numbers::default();
    n.add("learned_of_the_eight", yes.len() as f64);
    n.add("g5_g8_learned", low_yes.len() as f64);
    n.add("high_by_reading_of_the_eight", reading as f64);
    let reason = format!(
        "{} of the eight learned against the random policy{}; of G5 and G8, {} learned. By the \
            paper's reading (M1 ≥ 5), {reading} of the eight are high.",
        yes.len(),
        if no.is_empty() {
            String::new()
        } else {
            format!(" (not {})", and(&no))
        },
        if low_yes.is_empty() {
            "neither is".to_string()
        } else {
            format!("{} is", and(&low_yes))
        }
    );
    n.tested(no.is_empty() && low_yes.is_empty(), reason)
}

fn wall_opportunity_claim() -> Spec {
    use Need::Id;
    spec(
        "wall-opportunity",
        "Section 4.1",
        "This is due to the lack of opportunity, i.e., the robot has to be in a specific \
            situation to be able to learn to maintain those goals. Those goals require the robot \
            to be close to a wall, the likelihood of which is small because of the size of the \
            arena.",
        format!(
            "Opportunity is how often the random policy meets the goal (its M2). The three \
            wall goals (G5, G8, G9) against the eight open-space goals of table1-maintenance: \
            one-sided Mann–Whitney U on the random policy's M2 (less opportunity) and on the \
            learner's M1 (less learning); supported when both p < {ALPHA}."
        ),
        &[Id(T1)],
        wall_opportunity,
    )
}

fn wall_opportunity(run: &Run) -> Outcome {
    let e = run.exp(T1)?;
    let (open, wall) = (rows(e, &OPEN)?, rows(e, &WALL)?);
    reachable(
        mann_whitney_min_p(open.len(), wall.len()),
        "wall goals against open-space goals",
    )?;
    let of = |r: &[&RowResult], f: &dyn Fn(&RowResult) -> f64| -> Vec<f64> { r.iter().map(|g| f(g)).collect() };
    let (ro, rw) = (of(&open, &|g| random(g, "M2")), of(&wall, &|g| random(g, "M2")));
    let (lo, lw) = (of(&open, &|g| mean(g, "M1")), of(&wall, &|g| mean(g, "M1")));
    let opp = mann_whitney(&ro, &rw).ok_or("no rows")?;
    let learn = mann_whitney(&lo, &lw).ok_or("no rows")?;
    let mut n = Numbers::default();
    let (a, b) = (
        n.add("random_m2_open_median", median(&ro)),
        n.add("random_m2_wall_median", median(&rw)),
    );
    n.add("p_random", opp.p);
    let (c, d) = (
        n.add("m1_open_median", median(&lo)),
        n.add("m1_wall_median", median(&lw)),
    );
    n.add("p_learner", learn.p);
    let reason = format!(
        "The random policy meets the wall goals less often (median M2 {} against {} for the \
            open-space goals, {}); the learner holds them less (median M1 {} against {}, {}).",
        num(b),
        num(a),
        p_text(opp.p),
        num(d),
        num(c),
        p_text(learn.p)
    );
    n.tested(opp.p < ALPHA && learn.p < ALPHA, reason)
}

fn counting_argument_claim() -> Spec {
    use Need::Id;
    spec(
        "counting-argument",
        "Section 4.1",
        "The probability of the mobile robot to be in a particular square with the orientation \
            required for G5 or G8 is (81)/(83×83×9×9) = 0.002%. This lack of opportunity is the \
            reason why the robot does not learn G5 and G8 goals.",
        "The count predicts that G5 and G8 are met 81/6561 ≈ 0.012 times as often as an \
            open-space goal ((81)/(83×83×9×9) against (81×81)/(83×83×9×9)). Observed: the random \
            policy's mean M2 over G5 and G8 divided by its median M2 over the eight open-space \
            goals (table1-maintenance); supported when the ratio is below ten times the \
            prediction (the same order of scarcity, or scarcer)."
            .into(),
        &[Id(T1)],
        counting_argument,
    )
}

fn counting_argument(run: &Run) -> Outcome {
    let e = run.exp(T1)?;
    let (open, rare) = (rows(e, &OPEN)?, rows(e, &["G5", "G8"])?);
    let open_m2 = median(&open.iter().map(|g| random(g, "M2")).collect::<Vec<_>>());
    if open_m2 <= 0.0 {
        return Err("the random policy met none of the open-space goals: no ratio".into());
    }
    let rare_m2 = rare.iter().map(|g| random(g, "M2")).sum::<f64>() / rare.len() as f64;
    let predicted = 81.0 / 6561.0;
    let mut n = Numbers::default();
    let ratio = n.add("ratio", rare_m2 / open_m2);
    n.add("predicted_ratio", predicted);
    let rare_pct = n.add(
        "random_m5_g5_g8",
        rare.iter().map(|g| random(g, "M5")).sum::<f64>() / rare.len() as f64,
    );
    let open_pct = n.add(
        "random_m5_open_median",
        median(&open.iter().map(|g| random(g, "M5")).collect::<Vec<_>>()),
    );
    let reason = format!(
        "The random policy is at G5 or G8 on {}% of its steps and at the median open-space goal on \
            {}% (the paper's counts: 0.002% and 0.13%): a ratio of {} against the predicted {}.",
        small(rare_pct),
        small(open_pct),
        small(ratio),
        small(predicted)
    );
    n.tested(ratio < 10.0 * predicted, reason)
}

fn g9_not_learned_claim() -> Spec {
    use Need::Id;
    spec(
        "g9-not-learned",
        "Section 4.1",
        "The measure M1 for goal G9, which is a valid goal, is zero. The mobile robot was not \
            able to achieve that goal because of the lack of opportunity.",
        "G9 as a maintenance goal (table1-maintenance): supported when it is not learned against \
            the random policy."
            .into(),
        &[Id(T1)],
        g9_not_learned,
    )
}

fn g9_not_learned(run: &Run) -> Outcome {
    let e = run.exp(T1)?;
    let g = rows(e, &["G9"])?[0];
    let learned = verdicts(e, &[g])?[0];
    let mut n = Numbers::default();
    let m1 = n.add("m1", mean(g, "M1"));
    let r = n.add("random_m1", random(g, "M1"));
    if let Some(t) = &g.learned.vs_baseline {
        n.add("p", t.p);
    }
    let p = g
        .learned
        .vs_baseline
        .as_ref()
        .map(|t| format!(", {}", p_text(t.p)))
        .unwrap_or_default();
    let reason = format!(
        "G9 is {}learned against the random policy (M1 {} against the random policy's {}{p}).",
        if learned { "" } else { "not " },
        num(m1),
        num(r)
    );
    n.tested(!learned, reason)
}

fn g11_unreasonable_claim() -> Spec {
    use Need::Id;
    spec(
        "g11-unreasonable",
        "Section 4.1",
        "The reason for that is because goal G11 is an unreasonable goal. According to that \
            state, the wall is close to the Right and Front Left sensors but not Front Right. It \
            is hard to imagine a position of the mobile robot that represents that such state.",
        "goalrl's screening of G11 in the 5 m arena (the one-step event bounds and whether the \
            arena's geometry lets the robot read its sensor pattern) and its M2 as a maintenance \
            goal (table1-maintenance): supported when the screening finds it cannot occur and it \
            is never held (M2 = 0 in every trial)."
            .into(),
        &[Id(T1)],
        g11_unreasonable,
    )
}

fn g11_unreasonable(run: &Run) -> Outcome {
    let e = run.exp(T1)?;
    let g = rows(e, &["G11"])?[0];
    let screen = g.screening.as_ref().ok_or("G11 has no screening verdict")?;
    let held = g.metrics.get("M2").is_some_and(|s| s.values.iter().any(|&v| v > 0.0));
    let mut n = Numbers::default();
    n.add("screening_valid", f64::from(u8::from(screen.valid)));
    let m2 = n.add("m2", mean(g, "M2"));
    let why = if screen.valid {
        "the screening finds it can occur".to_string()
    } else {
        format!("the screening finds it cannot occur ({})", screen.reason)
    };
    let reason = format!("G11: {why}; held on {} steps per trial (M2).", num(m2));
    n.tested(!screen.valid && !held, reason)
}

fn small_arena_learnt_claim() -> Spec {
    use Need::Id;
    spec(
        "small-arena-learnt",
        "Section 4.1",
        "In this smaller arena, the mobile robot learnt to attain G5 and G8 goals.",
        "G5 and G8 as maintenance goals in the 0.25 m arena (small-arena): supported when both \
            are learned against the random policy."
            .into(),
        &[Id(SMALL)],
        small_arena_learnt,
    )
}

fn small_arena_learnt(run: &Run) -> Outcome {
    let e = run.exp(SMALL)?;
    let (yes, no) = split(e, &["G5", "G8"])?;
    let r = rows(e, &["G5", "G8"])?;
    let mut n = Numbers::default();
    n.add("learned", yes.len() as f64);
    let (g5, g8) = (n.add("m1_g5", mean(r[0], "M1")), n.add("m1_g8", mean(r[1], "M1")));
    let (r5, r8) = (
        n.add("random_m1_g5", random(r[0], "M1")),
        n.add("random_m1_g8", random(r[1], "M1")),
    );
    let reason = format!(
        "Learned against the random policy: {} (M1 {} and {}, the random policy's {} and {}).",
        match yes.len() {
            0 => "neither G5 nor G8".to_string(),
            2 => "both G5 and G8".to_string(),
            _ => format!("{} only", and(&yes)),
        },
        num(g5),
        num(g8),
        num(r5),
        num(r8)
    );
    n.tested(no.is_empty(), reason)
}

fn small_arena_opportunity_claim() -> Spec {
    use Need::Id;
    spec(
        "small-arena-opportunity",
        "Section 4.1",
        "In that arena, the probability of the mobile robot to find itself in the required \
            situation is increased by the factor of 400 (20×20) to 0.65%, thus increasing its \
            ability to attain G5 and G8 goals.",
        format!(
            "The random policy's M5 (% of steps at the goal) for G5 and G8, their trials \
            pooled, in small-arena against table1-maintenance: one-sided Mann–Whitney U at \
            {ALPHA}, and the ratio of the means; supported when the rise is significant and at \
            least 40-fold (within an order of magnitude of the paper's 400)."
        ),
        &[Id(T1), Id(SMALL)],
        small_arena_opportunity,
    )
}

fn small_arena_opportunity(run: &Run) -> Outcome {
    let pooled = |id: &str| -> Result<Vec<f64>, String> {
        let e = run.exp(id)?;
        let r = rows(e, &["G5", "G8"])?;
        Ok(r.iter()
            .flat_map(|g| g.baseline.get("M5").map(|s| s.values.clone()).unwrap_or_default())
            .collect())
    };
    let (small_v, big_v) = (pooled(SMALL)?, pooled(T1)?);
    reachable(
        mann_whitney_min_p(small_v.len(), big_v.len()),
        "the random policy's trials",
    )?;
    let t = mann_whitney(&small_v, &big_v).ok_or("the random policy has no trials")?;
    let avg = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let mut n = Numbers::default();
    let (s, b) = (
        n.add("random_m5_small", avg(&small_v)),
        n.add("random_m5_5m", avg(&big_v)),
    );
    let factor = if b > 0.0 { n.add("factor", s / b) } else { f64::INFINITY };
    n.add("p", t.p);
    let reason = format!(
        "The random policy is at G5 or G8 on {}% of its steps in the 0.25 m arena and on {}% in the 5 \
            m arena ({}{}; the paper: 0.65%, 400-fold).",
        small(s),
        small(b),
        if factor.is_finite() {
            format!("{}-fold, ", num(factor))
        } else {
            String::new()
        },
        p_text(t.p)
    );
    n.tested(t.p < ALPHA && s >= 40.0 * b && s > 0.0, reason)
}

// --- Sections 4.2 to 4.4 ---------------------------------------------------------------------

/// Every row of `id` learned against the random policy.
fn all_learned(run: &Run, id: &str) -> Outcome {
    let e = run.exp(id)?;
    let names: Vec<&str> = e.goals.iter().map(|g| g.goal.as_str()).collect();
    let (yes, no) = split(e, &names)?;
    let mut n = Numbers::default();
    n.add("learned", yes.len() as f64);
    n.add("rows", names.len() as f64);
    let reason = format!(
        "{} of {} learned against the random policy{}.",
        yes.len(),
        names.len(),
        if no.is_empty() {
            String::new()
        } else {
            format!(" (not {})", and(&no))
        }
    );
    n.tested(no.is_empty() && !names.is_empty(), reason)
}

fn approach_all_claim() -> Spec {
    use Need::Id;
    spec(
        "approach-all",
        "Section 4.2",
        "Results also show that all the goals, when treated as approach type, are attainable \
            (even the invalid goals) indicating that it is possible to approach the goal states \
            of each of the 12 goals.",
        "Every row of table2-approach, the invalid G11 included: supported when all 12 are \
            learned against the random policy."
            .into(),
        &[Id(T2)],
        approach_all,
    )
}

fn approach_all(run: &Run) -> Outcome {
    all_learned(run, T2)
}

fn avoidance_all_claim() -> Spec {
    use Need::Id;
    spec(
        "avoidance-all",
        "Section 4.3",
        "As it can be seen in the table, the goals, when treated as avoidance goals, are \
            relatively easy to attain.",
        "Every row of table3-avoidance: supported when all 12 are learned against the random policy.".into(),
        &[Id(T3)],
        avoidance_all,
    )
}

fn avoidance_all(run: &Run) -> Outcome {
    all_learned(run, T3)
}

fn irrespective_claim() -> Spec {
    use Need::Id;
    spec(
        "irrespective-of-distance",
        "Section 4.2",
        "This is because the attempt to approach the goal is rewarded irrespective of the \
            distance between the current state and the goal state.",
        format!(
            "If the reward does not depend on how far the goal is, M5 is about the same for \
            every goal: the largest M5 over the smallest among the 12 rows of table2-approach \
            and of table3-avoidance (Section 4.3 says the same of avoidance); supported when \
            both ratios are at most {} (the paper's own ratios are shown beside ours).",
            1.0 + REL_TOLERANCE
        ),
        &[Id(T2), Id(T3)],
        irrespective,
    )
}

fn irrespective(run: &Run) -> Outcome {
    let mut n = Numbers::default();
    let mut ok = true;
    let mut parts = Vec::new();
    for (id, key) in [(T2, "approach"), (T3, "avoidance")] {
        let e = run.exp(id)?;
        let m5: Vec<f64> = e.goals.iter().map(|g| mean(g, "M5")).collect();
        let (lo, hi) = m5
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        let ratio = if lo > 0.0 { hi / lo } else { f64::INFINITY };
        n.add(format!("max_over_min_{key}"), ratio);
        ok &= ratio <= 1.0 + REL_TOLERANCE;
        let paper: Vec<f64> = e
            .goals
            .iter()
            .filter_map(|g| g.paper.get("M5").map(|p| p.mean))
            .collect();
        let paper_ratio = (paper.len() == e.goals.len() && !paper.is_empty())
            .then(|| paper.iter().copied().fold(0.0, f64::max) / paper.iter().copied().fold(f64::INFINITY, f64::min));
        let note = match paper_ratio {
            Some(p) => format!(" (the paper's {})", num(n.add(format!("paper_max_over_min_{key}"), p))),
            None => String::new(),
        };
        let r = if ratio.is_finite() {
            num(ratio)
        } else {
            "unbounded (a goal never rewarded)".into()
        };
        parts.push(format!("{key} M5 from {}% to {}%, ×{r}{note}", num(lo), num(hi)));
    }
    n.tested(ok, format!("{}.", parts.join("; ")))
}

fn avoid_rare_claim() -> Spec {
    use Need::Id;
    spec(
        "avoid-rare-goals",
        "Section 4.3",
        "even the goals that are difficult to attain due to lack of opportunity, when treated as \
            maintenance goals (for example, G5, G8, and G9), are easier to avoid when treated as \
            avoidance goals.",
        format!(
            "The paper reads it from M7 (steps at the goal: failures to avoid). G5, G8 and G9 \
            against the eight open-space goals of table3-avoidance: one-sided Mann–Whitney U \
            that their M7 is lower, at {ALPHA}; supported when p < {ALPHA} and all three are \
            learned against the random policy."
        ),
        &[Id(T3)],
        avoid_rare,
    )
}

fn avoid_rare(run: &Run) -> Outcome {
    let e = run.exp(T3)?;
    let (open, rare) = (rows(e, &OPEN)?, rows(e, &WALL)?);
    let (o, r): (Vec<f64>, Vec<f64>) = (
        open.iter().map(|g| mean(g, "M7")).collect(),
        rare.iter().map(|g| mean(g, "M7")).collect(),
    );
    let t = mann_whitney(&o, &r).ok_or("no rows")?;
    let (_, no) = split(e, &WALL)?;
    let mut n = Numbers::default();
    let (a, b) = (
        n.add("m7_g5_g8_g9_median", median(&r)),
        n.add("m7_open_median", median(&o)),
    );
    n.add("p", t.p);
    let reason = format!(
        "Median M7 {} for G5, G8 and G9 against {} for the open-space goals ({}); {}.",
        num(a),
        num(b),
        p_text(t.p),
        if no.is_empty() {
            "all three learned".to_string()
        } else {
            format!("not learned: {}", and(&no))
        }
    );
    n.tested(t.p < ALPHA && no.is_empty(), reason)
}

fn achievement_easy_claim() -> Spec {
    use Need::Id;
    spec(
        "achievement-easy",
        "Section 4.4",
        "While the robot easily achieved goals aG1 and aG5",
        "aG1 and aG5 (table4-achievement): supported when both are learned against the random \
            policy and achieved on at least 1% of the steps (the paper's reading)."
            .into(),
        &[Id(T4)],
        achievement_easy,
    )
}

fn achievement_easy(run: &Run) -> Outcome {
    let e = run.exp(T4)?;
    let (yes, no) = split(e, &["aG1", "aG5"])?;
    let r = rows(e, &["aG1", "aG5"])?;
    let floor = 0.01 * e.steps as f64;
    let mut n = Numbers::default();
    let (a, b) = (n.add("m2_ag1", mean(r[0], "M2")), n.add("m2_ag5", mean(r[1], "M2")));
    let reason = format!(
        "aG1 achieved {} times, aG5 {} times per trial (1% of the steps: {}); {}.",
        num(a),
        num(b),
        num(floor),
        if no.is_empty() {
            "both learned against the random policy".to_string()
        } else {
            format!("not learned: {}", and(&no))
        }
    );
    n.tested(yes.len() == 2 && a >= floor && b >= floor, reason)
}

fn achievement_few_claim() -> Spec {
    use Need::Id;
    spec(
        "achievement-few",
        "Section 4.4",
        "Goals aG2, aG8, aG10, aG11, aG13, and aG17 could be achieved only a few times",
        "The six goals' M2 (table4-achievement): supported when each is achieved (mean M2 > 0) \
            but on fewer than 1% of the steps."
            .into(),
        &[Id(T4)],
        achievement_few,
    )
}

fn achievement_few(run: &Run) -> Outcome {
    let names = ["aG2", "aG8", "aG10", "aG11", "aG13", "aG17"];
    let e = run.exp(T4)?;
    let r = rows(e, &names)?;
    let floor = 0.01 * e.steps as f64;
    let mut n = Numbers::default();
    let mut off = Vec::new();
    for (name, g) in names.iter().zip(&r) {
        let m2 = n.add(format!("m2_{}", name.to_lowercase()), mean(g, "M2"));
        if !(m2 > 0.0 && m2 < floor) {
            off.push(*name);
        }
    }
    let list: Vec<String> = names
        .iter()
        .zip(&r)
        .map(|(k, g)| format!("{k} {}", num(mean(g, "M2"))))
        .collect();
    let reason = format!(
        "M2 per trial: {} (1% of the steps: {}){}.",
        list.join(", "),
        num(floor),
        if off.is_empty() {
            String::new()
        } else {
            format!("; outside (0, 1%): {}", and(&off))
        }
    );
    n.tested(off.is_empty(), reason)
}

fn achievement_never_claim() -> Spec {
    use Need::Id;
    spec(
        "achievement-never",
        "Section 4.4",
        "whereas goals aG4, aG9, aG14, aG16, and aG21 could not be achieved at all. The reason \
            for that is due to the lack of opportunity.",
        "The five goals' M2 (table4-achievement): supported when none is achieved in any trial \
            (M2 = 0 throughout). The random policy's M2 (the opportunity) is shown beside it."
            .into(),
        &[Id(T4)],
        achievement_never,
    )
}

fn achievement_never(run: &Run) -> Outcome {
    let names = ["aG4", "aG9", "aG14", "aG16", "aG21"];
    let e = run.exp(T4)?;
    let r = rows(e, &names)?;
    let mut n = Numbers::default();
    let mut achieved = Vec::new();
    let mut list = Vec::new();
    for (name, g) in names.iter().zip(&r) {
        let m2 = n.add(format!("m2_{}", name.to_lowercase()), mean(g, "M2"));
        let b = n.add(format!("random_m2_{}", name.to_lowercase()), random(g, "M2"));
        if g.metrics.get("M2").is_some_and(|s| s.values.iter().any(|&v| v > 0.0)) {
            achieved.push(*name);
        }
        list.push(format!("{name} {} (random {})", num(m2), num(b)));
    }
    let reason = format!(
        "M2 per trial: {}; achieved in some trial: {}.",
        list.join(", "),
        and(&achieved)
    );
    n.tested(achieved.is_empty(), reason)
}

fn granularity_claim() -> Spec {
    use Need::{Family, Id};
    Spec {
        how: GRANULARITY4,
        ..spec(
            "granularity",
            "Section 4.4",
            "Goals aG2, aG3, aG6, aG7, and aG15 could not be achieved due to the granularity of discretization.",
            format!(
                "If the 9 bins hide these events, finer bins reveal them: each goal's M2 in \
                the finest `granularity-table4-<bins>` run against table4-achievement's (9 \
                bins), one-sided Mann–Whitney U over the trials at {ALPHA}; supported when all \
                five are achieved significantly more often with the finer bins."
            ),
            &[Id(T4), Family(FINER4)],
            granularity,
        )
    }
}

fn granularity(run: &Run) -> Outcome {
    let names = ["aG2", "aG3", "aG6", "aG7", "aG15"];
    let base = run.exp(T4)?;
    let (bins, fine) = run.finest(FINER4)?;
    let (rb, rf) = (rows(base, &names)?, rows(fine, &names)?);
    let mut n = Numbers::default();
    n.add("bins", f64::from(bins));
    let mut more = Vec::new();
    let mut list = Vec::new();
    for ((name, b), f) in names.iter().zip(&rb).zip(&rf) {
        let (vb, vf) = (&b.metrics["M2"].values, &f.metrics["M2"].values);
        reachable(mann_whitney_min_p(vf.len(), vb.len()), "trials per row")?;
        let t = mann_whitney(vf, vb).ok_or("no trials")?;
        let key = name.to_lowercase();
        let (x, y) = (
            n.add(format!("m2_{key}_9"), mean(b, "M2")),
            n.add(format!("m2_{key}_finer"), mean(f, "M2")),
        );
        n.add(format!("p_{key}"), t.p);
        if t.p < ALPHA {
            more.push(*name);
        }
        list.push(format!("{name} {} → {} ({})", num(x), num(y), p_text(t.p)));
    }
    let reason = format!(
        "M2 per trial with 9 bins → with {bins} (`{}`): {}; significantly more: {}.",
        fine.id,
        list.join(", "),
        and(&more)
    );
    n.tested(more.len() == names.len(), reason)
}

// --- Sections 5 and 6 ------------------------------------------------------------------------

/// The test of a compound row's behaviour, in words.
fn behaviour_test(row: &str) -> String {
    format!(
        "The `{row}` row of table5-compound on its behaviour measure against the random policy \
        (one-sided Welch's t-test at {ALPHA}, as in its table): supported when better."
    )
}

fn behaviour(run: &Run, row: &str) -> Outcome {
    let e = run.exp(T5)?;
    let g = rows(e, &[row])?[0];
    let b = g
        .behaviour
        .as_ref()
        .ok_or_else(|| format!("{row} has no behaviour measure"))?;
    let t = b
        .test
        .as_ref()
        .ok_or_else(|| format!("{row} has no test against the random policy (one trial)"))?;
    let mut n = Numbers::default();
    let (l, r) = (n.add("learner", t.learner), n.add("random", t.baseline));
    n.add("p", t.p);
    let what = match b.judged_by.as_str() {
        "forward_along_wall_pct" => "moving forward along a wall, % of steps",
        "contacts_per_1000" => "contacts per 1,000 steps",
        "on_track_pct" => "on the track, % of steps",
        other => other,
    };
    let reason = format!(
        "{}: {} against the random policy's {} ({}).",
        what,
        num(l),
        num(r),
        p_text(t.p)
    );
    n.tested(t.better, reason)
}

fn wall_following_claim() -> Spec {
    use Need::Id;
    spec(
        "wall-following",
        "Section 5.2",
        "Once it is near the wall (either to the left or the right), it learns to follow the wall on that side.",
        behaviour_test("wall-following") + " The measure: % of steps moving forward with a wall on one side only.",
        &[Id(T5)],
        wall_following,
    )
}

fn wall_following(run: &Run) -> Outcome {
    behaviour(run, "wall-following")
}

fn obstacle_avoidance_claim() -> Spec {
    use Need::Id;
    spec(
        "obstacle-avoidance",
        "Section 5.2",
        "Figure 8(a) shows the trajectory for one of the trials of the mobile robot learning to \
            avoid obstacles using the compound goal-based reward function (Function 2).",
        behaviour_test("obstacle-avoidance") + " The measure: contacts per 1,000 steps (lower is better).",
        &[Id(T5)],
        obstacle_avoidance,
    )
}

fn obstacle_avoidance(run: &Run) -> Outcome {
    behaviour(run, "obstacle-avoidance")
}

fn track_following_claim() -> Spec {
    use Need::Id;
    spec(
        "track-following",
        "Section 5.2",
        "Figure 8(b) shows the trajectory for one of the trials of the mobile robot learning to \
            follow a track using the compound goal-based reward function (Function 3).",
        behaviour_test("track-following") + " The measure: % of steps with a ground sensor on the track.",
        &[Id(T5)],
        track_following,
    )
}

fn track_following(run: &Run) -> Outcome {
    behaviour(run, "track-following")
}

fn wall_following_eventually_claim() -> Spec {
    use Need::Id;
    spec(
        "wall-following-eventually",
        "Section 5.2",
        "When it reaches the edge of the wall, it is not able to follow it around for the initial \
            two or three attempts however eventually learns to follow the wall around and \
            continues to follow the wall",
        format!(
            "A rising learning curve: the Mann–Kendall trend test (Kendall's τ between window \
            and reward, one-sided, normal approximation) on the wall-following row's reward per \
            curve window, mean over trials; supported when τ > 0 at p < {ALPHA}."
        ),
        &[Id(T5)],
        wall_following_eventually,
    )
}

fn wall_following_eventually(run: &Run) -> Outcome {
    let e = run.exp(T5)?;
    let g = rows(e, &["wall-following"])?[0];
    let y = &g.curve;
    if y.len() < 4 {
        return Err(format!(
            "the learning curve has {} windows; a trend test needs at least 4",
            y.len()
        ));
    }
    let x: Vec<f64> = (0..y.len()).map(|i| i as f64).collect();
    let k = kendall(&x, y).ok_or("no curve")?;
    let p = upper_p(k.s, k.var_s);
    let mut n = Numbers::default();
    let tau = n.add("tau_b", k.tau_b);
    n.add("p", p);
    let (first, last) = (n.add("first_window", y[0]), n.add("last_window", y[y.len() - 1]));
    let reason = format!(
        "Reward per window from {} (first) to {} (last) over {} windows: τ = {} ({}).",
        num(first),
        num(last),
        y.len(),
        num(tau),
        p_text(p)
    );
    n.tested(k.tau_b > 0.0 && p < ALPHA, reason)
}

/// The goal-type experiments of Section 6's claims: (type, experiment, claimed ease rank).
const TYPES: [(&str, &str, f64); 4] = [
    ("approach", T2, 3.0),
    ("avoidance", T3, 3.0),
    ("maintenance", T1, 2.0),
    ("achievement", T4, 1.0),
];

fn valid(g: &RowResult) -> bool {
    g.catalog_valid != Some(false)
}

fn valid_learnt_claim() -> Spec {
    use Need::Id;
    spec(
        "valid-goals-learnt",
        "Section 6",
        "The measurements show that using the proposed reward functions; all the valid goals will be learnt",
        "Every goal the catalog marks valid, with every goal type it was run as (Tables 1–4, and \
            G5 and G8 again in the 0.25 m arena): learned against the random policy in at least \
            one of its experiments; supported when all are."
            .into(),
        &[Id(T1), Id(T2), Id(T3), Id(T4), Id(SMALL)],
        valid_learnt,
    )
}

fn valid_learnt(run: &Run) -> Outcome {
    let mut n = Numbers::default();
    let (mut total, mut missed) = (0usize, Vec::new());
    for (ty, id, _) in TYPES {
        let e = run.exp(id)?;
        let also = if id == T1 { Some(run.exp(SMALL)?) } else { None };
        for g in e.goals.iter().filter(|g| valid(g)) {
            let again = also.and_then(|s| s.goals.iter().find(|x| x.goal == g.goal));
            let verdicts: Vec<Option<bool>> = std::iter::once(g.learned.learned)
                .chain(again.map(|x| x.learned.learned))
                .collect();
            if verdicts.iter().all(Option::is_none) {
                return Err(format!("`{id}` has no test against the random policy for {}", g.goal));
            }
            total += 1;
            if !verdicts.contains(&Some(true)) {
                missed.push(format!("{} ({ty})", g.goal));
            }
        }
    }
    n.add("valid", total as f64);
    n.add("learnt", (total - missed.len()) as f64);
    let list: Vec<&str> = missed.iter().map(String::as_str).collect();
    let reason = format!(
        "{} of {} valid goal–type pairs learned against the random policy; not learned: {}.",
        total - missed.len(),
        total,
        and(&list)
    );
    n.tested(missed.is_empty(), reason)
}

fn slower_opportunity_claim() -> Spec {
    use Need::Id;
    spec(
        "slower-for-lack-of-opportunity",
        "Section 6",
        "some slower than the others due to the lack of opportunity.",
        format!(
            "Learning speed: steps until the learner's cumulative reward leads the random \
            policy's for good (rows not learned ranked last). Opportunity: the random policy's \
            M5. Kendall's τ between them within table1-maintenance and within table4-achievement \
            (valid goals), the two S summed with their variances (a stratified test, normal \
            approximation); supported when τ < 0 (less opportunity, slower) at one-sided p < \
            {ALPHA}."
        ),
        &[Id(T1), Id(T4)],
        slower_opportunity,
    )
}

fn slower_opportunity(run: &Run) -> Outcome {
    let mut n = Numbers::default();
    let (mut s, mut var) = (0.0, 0.0);
    let mut parts = Vec::new();
    for id in [T1, T4] {
        let e = run.exp(id)?;
        let g: Vec<&RowResult> = e.goals.iter().filter(|g| valid(g)).collect();
        let opportunity: Vec<f64> = g.iter().map(|g| random(g, "M5")).collect();
        let lead: Vec<f64> = g.iter().map(|g| lead_rank(e, g)).collect();
        let k = kendall(&opportunity, &lead).ok_or_else(|| format!("`{id}` has too few valid goals"))?;
        s += k.s;
        var += k.var_s;
        parts.push(format!(
            "{} {} over {} goals",
            id,
            num(n.add(format!("tau_b_{id}"), k.tau_b)),
            k.n
        ));
    }
    let p = upper_p(-s, var);
    n.add("s", s);
    n.add("p", p);
    let reason = format!(
        "τ between the random policy's M5 and steps to lead: {} (stratified S = {}, {}).",
        parts.join(", "),
        num(s),
        p_text(p)
    );
    n.tested(s < 0.0 && p < ALPHA, reason)
}

fn orientation_claim() -> Spec {
    use Need::{Family, Id};
    Spec {
        how: GRANULARITY1,
        ..spec(
            "orientation-limits-opportunity",
            "Section 6",
            "The results also highlight the importance of attributes used in the design of the \
                state vector as it can severely limit the learning opportunity, for example, \
                usage of orientation attribute in the state vector.",
            format!(
                "With finer orientation (and wheel-speed) bins the same goals should be met \
                and learned less: over the valid goals of table1-maintenance and the finest \
                `granularity-table1-<bins>` run, sign tests (exact, one-sided) that the random \
                policy's M2 (opportunity) and the learner's M1 fall with the finer bins; \
                supported when both p < {ALPHA}."
            ),
            &[Id(T1), Family(FINER1)],
            orientation,
        )
    }
}

fn orientation(run: &Run) -> Outcome {
    let base = run.exp(T1)?;
    let (bins, fine) = run.finest(FINER1)?;
    let pairs: Vec<(&RowResult, &RowResult)> = base
        .goals
        .iter()
        .filter(|g| valid(g))
        .filter_map(|g| Some((g, fine.goals.iter().find(|f| f.goal == g.goal)?)))
        .collect();
    let diff = |f: &dyn Fn(&RowResult) -> f64| -> Vec<f64> { pairs.iter().map(|(b, x)| f(b) - f(x)).collect() };
    let (opp, learn) = (
        SignTest::of(&diff(&|g| random(g, "M2"))),
        SignTest::of(&diff(&|g| mean(g, "M1"))),
    );
    reachable(
        SignTest::min_p(opp.positive + opp.negative),
        "goals whose opportunity changed",
    )?;
    reachable(
        SignTest::min_p(learn.positive + learn.negative),
        "goals whose M1 changed",
    )?;
    let mut n = Numbers::default();
    n.add("bins", f64::from(bins));
    n.add("opportunity_fell", opp.positive as f64);
    n.add("opportunity_rose", opp.negative as f64);
    let p_opp = n.add("p_opportunity", opp.p());
    n.add("m1_fell", learn.positive as f64);
    n.add("m1_rose", learn.negative as f64);
    let p_learn = n.add("p_m1", learn.p());
    let reason = format!(
        "With {bins} bins (`{}`) against 9: the random policy's M2 fell for {} goals and rose for {} \
            ({}); the learner's M1 fell for {} and rose for {} ({}).",
        fine.id,
        opp.positive,
        opp.negative,
        p_text(p_opp),
        learn.positive,
        learn.negative,
        p_text(p_learn)
    );
    n.tested(p_opp < ALPHA && p_learn < ALPHA, reason)
}

fn types_order_claim() -> Spec {
    use Need::Id;
    spec(
        "types-order",
        "Section 6",
        "We also show that the maintenance goals are easier to learn than the achievement goals. \
            Approach and avoidance goals are even easier due to their inherent nature.",
        format!(
            "Ease: steps until the learner's cumulative reward leads the random policy's for \
            good (rows not learned ranked last), over the valid goals of Tables 1–4. Kendall's \
            τ-b between the claimed order (approach = avoidance > maintenance > achievement) and \
            the observed ease, and one-sided Mann–Whitney U tests of approach against \
            maintenance, avoidance against maintenance and maintenance against achievement; \
            supported when τ-b > 0 and all four p < {ALPHA}."
        ),
        &[Id(T1), Id(T2), Id(T3), Id(T4)],
        types_order,
    )
}

fn types_order(run: &Run) -> Outcome {
    let mut n = Numbers::default();
    let (mut claimed, mut ease) = (Vec::new(), Vec::new());
    let mut by_type: Vec<Vec<f64>> = Vec::new();
    let mut parts = Vec::new();
    for (ty, id, rank) in TYPES {
        let e = run.exp(id)?;
        let g: Vec<&RowResult> = e.goals.iter().filter(|g| valid(g)).collect();
        let lead: Vec<f64> = g.iter().map(|g| lead_rank(e, g)).collect();
        let learned: Vec<f64> = g
            .iter()
            .filter_map(|g| steps_to_lead(g, e.curve_window, e.steps))
            .map(|s| s as f64)
            .collect();
        let l = n.add(format!("learned_{ty}"), learned.len() as f64);
        let med = if learned.is_empty() {
            None
        } else {
            Some(n.add(format!("median_steps_to_lead_{ty}"), median(&learned)))
        };
        parts.push(format!(
            "{ty} {} of {} learned{}",
            num(l),
            g.len(),
            med.map(|m| format!(", median {} steps to lead", thousands(m)))
                .unwrap_or_default()
        ));
        claimed.extend(std::iter::repeat_n(rank, lead.len()));
        ease.extend(lead.iter().map(|s| -s));
        by_type.push(lead);
    }
    let k = kendall(&claimed, &ease).ok_or("too few goals")?;
    let p_tau = upper_p(k.s, k.var_s);
    let tau = n.add("tau_b", k.tau_b);
    n.add("p_tau", p_tau);
    // Slower is larger: maintenance's steps against approach's, avoidance's; achievement's against maintenance's.
    let mw = |slow: &[f64], fast: &[f64]| mann_whitney(slow, fast).map_or(1.0, |t| t.p);
    let ps = [
        n.add("p_approach_vs_maintenance", mw(&by_type[2], &by_type[0])),
        n.add("p_avoidance_vs_maintenance", mw(&by_type[2], &by_type[1])),
        n.add("p_maintenance_vs_achievement", mw(&by_type[3], &by_type[2])),
    ];
    let reason = format!(
        "{}. τ-b = {} ({}); faster than maintenance: approach {}, avoidance {}; maintenance faster \
            than achievement {}.",
        parts.join("; "),
        num(tau),
        p_text(p_tau),
        p_text(ps[0]),
        p_text(ps[1]),
        p_text(ps[2])
    );
    n.tested(k.tau_b > 0.0 && p_tau < ALPHA && ps.iter().all(|&p| p < ALPHA), reason)
}

/// A whole number of steps with thousands separators (`12,000`).
fn thousands(v: f64) -> String {
    let s = format!("{:.0}", v.round());
    let (sign, digits) = s.strip_prefix('-').map_or(("", s.as_str()), |d| ("-", d));
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    format!("{sign}{out}")
}
