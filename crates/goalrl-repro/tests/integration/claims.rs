//! Tests of `goalrl_repro::claims` (`crates/goalrl-repro/src/claims.rs`).

//! The claims' verdicts follow the numbers: results constructed to say one thing, then the
//! other, flip each verdict; missing experiments make a claim not testable, and adding them
//! (the granularity runs) makes it testable.

use goalrl::learn::metrics::Summary;
use goalrl_repro::agreement::Agreement;
use goalrl_repro::claims::paper::evaluate;
use goalrl_repro::claims::run::*;
use goalrl_repro::claims::*;
use goalrl_repro::experiment::Spread;
use goalrl_repro::results::{ExperimentResult, Learned, RowResult, Verdict};
use std::collections::BTreeMap;

/// A row whose every trial has metric values `m` (learner) and `b` (random policy), learned or
/// not against the random policy.
fn row(goal: &str, m: &[(&str, &[f64])], b: &[(&str, &[f64])], learned: bool) -> RowResult {
    let sums = |v: &[(&str, &[f64])]| -> BTreeMap<String, Summary> {
        v.iter().map(|(k, x)| (k.to_string(), Summary::of(x))).collect()
    };
    RowResult {
        goal: goal.into(),
        label: String::new(),
        arena: "open-5m".into(),
        reward: "maintenance".into(),
        values: None,
        metrics: sums(m),
        paper: BTreeMap::new(),
        curve: vec![],
        explain: None,
        catalog_valid: Some(true),
        screening: None,
        states: None,
        baseline: sums(b),
        baseline_curve: vec![],
        learned: Learned {
            paper: None,
            reading: None,
            vs_baseline: None,
            learned: Some(learned),
        },
        behaviour: None,
        rules: vec![],
    }
}

fn exp(id: &str, goals: Vec<RowResult>) -> ExperimentResult {
    ExperimentResult {
        id: id.into(),
        title: String::new(),
        paper: String::new(),
        arena: "open-5m".into(),
        reward: "maintenance".into(),
        trials: 3,
        steps: 1000,
        curve_window: 100,
        metrics_shown: vec![],
        spread: Spread::Sd,
        paper_note: String::new(),
        discussion: String::new(),
        reward_on: "learning-state".into(),
        sensitivity: false,
        seeds_from: None,
        space: Default::default(),
        agreement: Agreement::default(),
        goals,
        table: String::new(),
        figures: vec![],
    }
}

/// Table 1's twelve goals, every one learned except `unlearned`, with M2 values per trial
/// `m2(goal)` for the learner and the random policy alike.
fn table1(unlearned: &[&str], m2: impl Fn(&str) -> f64) -> ExperimentResult {
    let goals = (1..=12)
        .map(|i| {
            let g = format!("G{i}");
            let v = [m2(&g); 3];
            row(
                &g,
                &[("M1", &v), ("M2", &v)],
                &[("M2", &v), ("M5", &v)],
                !unlearned.contains(&g.as_str()),
            )
        })
        .collect();
    exp("table1-maintenance", goals)
}

fn claim<'a>(claims: &'a [Claim], id: &str) -> &'a Claim {
    claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
}

#[test]
fn no_claims_without_the_papers_experiments() {
    assert!(evaluate(&[exp("mine", vec![])]).is_empty());
    assert!(evaluate(&[]).is_empty());
}

#[test]
fn a_claim_is_testable_only_with_the_experiments_it_needs() {
    let c = evaluate(&[table1(&["G5", "G8"], |_| 10.0)]);
    assert_eq!(c.len(), paper::specs().len());
    let m = claim(&c, "maintenance-learned");
    assert_eq!(m.verdict, ClaimVerdict::Supported, "{}", m.reason);
    assert_eq!(m.needs, ["table1-maintenance"]);
    let s = claim(&c, "small-arena-learnt");
    assert_eq!(s.verdict, ClaimVerdict::NotTestable);
    assert!(
        s.reason.contains("`small-arena`") && s.numbers.is_empty(),
        "{}",
        s.reason
    );
    let g = claim(&c, "granularity");
    assert_eq!(g.verdict, ClaimVerdict::NotTestable);
    assert!(
        g.reason.contains("`table4-achievement`, `granularity-table4-<bins>`")
            && g.reason.contains("granularity-table4-17"),
        "{}",
        g.reason
    );
    // Serialised and read back unchanged; the verdicts are kebab-case.
    let json = serde_json::to_string(&c).unwrap();
    assert!(json.contains("\"not-testable\"") && json.contains("\"supported\""));
    assert_eq!(serde_json::from_str::<Vec<Claim>>(&json).unwrap(), c);
}

#[test]
fn the_maintenance_verdict_flips_with_the_rows_verdicts() {
    let verdict = |unlearned: &[&str]| {
        let c = evaluate(&[table1(unlearned, |_| 10.0)]);
        claim(&c, "maintenance-learned").clone()
    };
    assert_eq!(verdict(&["G5", "G8"]).verdict, ClaimVerdict::Supported);
    let g3 = verdict(&["G3", "G5", "G8"]);
    assert_eq!(g3.verdict, ClaimVerdict::NotSupported);
    assert!(
        g3.reason.starts_with("7 of the eight") && g3.reason.contains("(not G3)"),
        "{}",
        g3.reason
    );
    assert_eq!(verdict(&["G8"]).verdict, ClaimVerdict::NotSupported, "G5 learned");
    // G9's claim is the other way round: supported when G9 is not learned.
    let c = evaluate(&[table1(&["G9"], |_| 1.0)]);
    assert_eq!(claim(&c, "g9-not-learned").verdict, ClaimVerdict::Supported);
    let c = evaluate(&[table1(&[], |_| 1.0)]);
    assert_eq!(claim(&c, "g9-not-learned").verdict, ClaimVerdict::NotSupported);
}

#[test]
fn the_opportunity_claims_follow_the_random_policys_counts() {
    // Wall goals met 0.1 times, open-space goals 100 times: less opportunity, at a ratio of
    // 0.001 < 10 × 81/6561.
    let wall = |g: &str| {
        if ["G5", "G8", "G9", "G11"].contains(&g) {
            0.1
        } else {
            100.0
        }
    };
    let c = evaluate(&[table1(&["G5", "G8"], wall)]);
    let w = claim(&c, "wall-opportunity");
    assert_eq!(w.verdict, ClaimVerdict::Supported, "{}", w.reason);
    // 3 against 8, completely separated: the exact p is 1 / C(11, 3).
    let p = w.numbers.iter().find(|n| n.name == "p_random").unwrap().value;
    assert!((p - 1.0 / 165.0).abs() < 1e-12, "{p}");
    assert_eq!(claim(&c, "counting-argument").verdict, ClaimVerdict::Supported);
    // Every goal met as often: no lack of opportunity, and a ratio of 1.
    let c = evaluate(&[table1(&["G5", "G8"], |_| 100.0)]);
    assert_eq!(claim(&c, "wall-opportunity").verdict, ClaimVerdict::NotSupported);
    let k = claim(&c, "counting-argument");
    assert_eq!(k.verdict, ClaimVerdict::NotSupported);
    assert_eq!(k.numbers[0].name, "ratio");
    assert_eq!(k.numbers[0].value, 1.0);
}

/// Table 4's rows `names` with M2 per trial `m2` (four trials: three against three cannot reach
/// p < 0.05, 1 / C(6, 3) = 0.05).
fn table4(id: &str, names: &[&str], m2: impl Fn(&str) -> [f64; 4]) -> ExperimentResult {
    let goals = names
        .iter()
        .map(|g| row(g, &[("M2", &m2(g))], &[("M2", &[0.0; 4])], true))
        .collect();
    exp(id, goals)
}

#[test]
fn the_granularity_claim_becomes_testable_with_a_granularity_run() {
    let five = ["aG2", "aG3", "aG6", "aG7", "aG15"];
    let base = table4("table4-achievement", &five, |_| [0.0; 4]);
    // Not testable without the finer run; the ids of another family do not count.
    let c = evaluate(&[base.clone(), table4("granularity-table1-17", &five, |_| [5.0; 4])]);
    assert_eq!(claim(&c, "granularity").verdict, ClaimVerdict::NotTestable);
    // With finer bins every goal is achieved more: supported, and the finest run is the one used.
    let c = evaluate(&[
        base.clone(),
        table4("granularity-table4-33", &five, |_| [5.0, 6.0, 7.0, 8.0]),
        table4("granularity-table4-17", &five, |_| [0.0; 4]),
    ]);
    let g = claim(&c, "granularity");
    assert_eq!(g.verdict, ClaimVerdict::Supported, "{}", g.reason);
    assert!(
        g.reason.contains("with 33") && g.numbers[0].value == 33.0,
        "{}",
        g.reason
    );
    // One goal no better: not supported.
    let c = evaluate(&[
        base.clone(),
        table4("granularity-table4-17", &five, |g| {
            if g == "aG6" {
                [0.0; 4]
            } else {
                [5.0, 6.0, 7.0, 8.0]
            }
        }),
    ]);
    let g = claim(&c, "granularity");
    assert_eq!(g.verdict, ClaimVerdict::NotSupported, "{}", g.reason);
    assert!(
        g.reason.ends_with("significantly more: aG2, aG3, aG7 and aG15."),
        "{}",
        g.reason
    );
    // Two trials against two cannot reach 5 %: not testable, whatever the numbers.
    let mut two = table4("granularity-table4-17", &five, |_| [5.0; 4]);
    for g in &mut two.goals {
        g.metrics.insert("M2".into(), Summary::of(&[5.0, 6.0]));
    }
    let mut base2 = base;
    for g in &mut base2.goals {
        g.metrics.insert("M2".into(), Summary::of(&[0.0, 0.0]));
    }
    let g = claim(&evaluate(&[base2, two]), "granularity").clone();
    assert_eq!(g.verdict, ClaimVerdict::NotTestable);
    assert!(g.reason.contains("smallest p is 0.167"), "{}", g.reason);
}

/// Sets a row's curves: the learner's and the random policy's reward per window.
fn curves(mut g: RowResult, ours: &[f64], random: &[f64]) -> RowResult {
    g.curve = ours.to_vec();
    g.baseline_curve = random.to_vec();
    g
}

#[test]
fn steps_to_lead_is_where_the_learner_stays_ahead() {
    let g = row("G1", &[], &[], true);
    // Cumulative: ours 1, 1, 4, 8; random 0, 2, 3, 4: ahead from window 2 on (ends at 300).
    let g = curves(g, &[1.0, 0.0, 3.0, 4.0], &[0.0, 2.0, 1.0, 1.0]);
    assert_eq!(steps_to_lead(&g, 100, 400), Some(300));
    assert_eq!(steps_to_lead(&g, 0, 400), Some(300), "the window from the steps");
    // Behind at the end: never.
    let behind = curves(g.clone(), &[1.0, 0.0, 0.0, 0.0], &[0.0, 0.0, 0.0, 2.0]);
    assert_eq!(steps_to_lead(&behind, 100, 400), None);
    // Not learned against the random policy: never, whatever the curve.
    let mut not = g.clone();
    not.learned.learned = Some(false);
    assert_eq!(steps_to_lead(&not, 100, 400), None);
    let e = exp("x", vec![]);
    assert_eq!(lead_rank(&e, &not), 1100.0, "ranked after the trial's 1,000 steps");
}

/// An experiment of 11 learned rows that lead the random policy from window `from` on.
fn typed(id: &str, from: &[usize]) -> ExperimentResult {
    let goals = from
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let mut ours = vec![0.0; 10];
            ours[k] = 1.0;
            curves(row(&format!("G{i}"), &[], &[], true), &ours, &[0.0; 10])
        })
        .collect();
    exp(id, goals)
}

#[test]
fn the_order_of_the_goal_types_follows_their_steps_to_lead() {
    let fast = [0usize; 11];
    let mid = [4usize; 11];
    let slow = [8usize; 11];
    let run = |a: &[usize], v: &[usize], m: &[usize], h: &[usize]| {
        let c = evaluate(&[
            typed("table2-approach", a),
            typed("table3-avoidance", v),
            typed("table1-maintenance", m),
            typed("table4-achievement", h),
        ]);
        claim(&c, "types-order").clone()
    };
    let yes = run(&fast, &fast, &mid, &slow);
    assert_eq!(yes.verdict, ClaimVerdict::Supported, "{}", yes.reason);
    assert!(
        yes.numbers.iter().any(|n| n.name == "tau_b" && n.value > 0.8),
        "{:?}",
        yes.numbers
    );
    // Avoidance as slow as achievement: the order fails on avoidance against maintenance.
    let no = run(&fast, &slow, &mid, &slow);
    assert_eq!(no.verdict, ClaimVerdict::NotSupported, "{}", no.reason);
    let p = no
        .numbers
        .iter()
        .find(|n| n.name == "p_avoidance_vs_maintenance")
        .unwrap()
        .value;
    assert!(p > 0.5, "{p}");
    // The order reversed: τ-b negative.
    let rev = run(&slow, &slow, &mid, &fast);
    assert!(rev.numbers.iter().any(|n| n.name == "tau_b" && n.value < 0.0));
    assert_eq!(rev.verdict, ClaimVerdict::NotSupported);
}

#[test]
fn a_compound_claim_follows_its_behaviour_test_and_its_curve() {
    use goalrl_repro::agreement::welch;
    use goalrl_repro::results::BehaviourResult;
    let t5 = |better: bool, curve: &[f64]| {
        let (a, b) = ([5.0, 6.0, 7.0, 8.0], [1.0, 2.0, 3.0]);
        let test = if better {
            welch("x", &a, &b, true)
        } else {
            welch("x", &b, &a, true)
        };
        let mut g = curves(row("wall-following", &[], &[], better), curve, curve);
        g.behaviour = Some(BehaviourResult {
            judged_by: "forward_along_wall_pct".into(),
            learner: BTreeMap::new(),
            baseline: BTreeMap::new(),
            test,
        });
        evaluate(&[exp("table5-compound", vec![g])])
    };
    let rising: Vec<f64> = (0..10).map(f64::from).collect();
    let c = t5(true, &rising);
    assert_eq!(claim(&c, "wall-following").verdict, ClaimVerdict::Supported);
    assert_eq!(claim(&c, "wall-following-eventually").verdict, ClaimVerdict::Supported);
    // The other rows of Table 5 are not in these results.
    assert_eq!(claim(&c, "track-following").verdict, ClaimVerdict::NotTestable);
    let falling: Vec<f64> = rising.iter().rev().copied().collect();
    let c = t5(false, &falling);
    assert_eq!(claim(&c, "wall-following").verdict, ClaimVerdict::NotSupported);
    assert_eq!(
        claim(&c, "wall-following-eventually").verdict,
        ClaimVerdict::NotSupported
    );
    // Three windows cannot show a trend at 5 %.
    let c = t5(true, &[0.0, 1.0, 2.0]);
    assert_eq!(
        claim(&c, "wall-following-eventually").verdict,
        ClaimVerdict::NotTestable
    );
}

#[test]
fn g11_is_unreasonable_when_screened_out_and_never_held() {
    let with = |valid: bool, m2: f64| {
        let mut t = table1(&[], |g| if g == "G11" { m2 } else { 1.0 });
        let g = t.goals.iter_mut().find(|g| g.goal == "G11").unwrap();
        g.screening = Some(Verdict {
            valid,
            reason: if valid {
                String::new()
            } else {
                "no pose reads it".into()
            },
        });
        claim(&evaluate(&[t]), "g11-unreasonable").verdict
    };
    assert_eq!(with(false, 0.0), ClaimVerdict::Supported);
    assert_eq!(with(true, 0.0), ClaimVerdict::NotSupported);
    assert_eq!(with(false, 2.0), ClaimVerdict::NotSupported);
}

#[test]
fn the_helpers_write_what_the_reasons_need() {
    assert_eq!(and(&["a", "b", "c"]), "a, b and c");
    assert_eq!(and(&[]), "none");
    assert_eq!(p_text(0.0004), "p < 0.001");
    assert_eq!(p_text(0.0123), "p = 0.012");
    assert_eq!(small(0.00642), "0.0064");
    assert_eq!(small(12.34), "12.3");
    assert_eq!(small(81.0 / 6561.0), "0.012");
    assert_eq!(small(0.71), "0.71");
    assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
    assert_eq!(
        tally(&evaluate(&[table1(&["G5", "G8"], |_| 1.0)]))
            .iter()
            .sum::<usize>(),
        paper::specs().len()
    );
}
