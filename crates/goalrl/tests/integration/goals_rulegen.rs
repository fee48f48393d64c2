//! Tests of `goalrl::goals::rulegen` (`crates/goalrl/src/goals/rulegen.rs`).

use goalrl::goals::generate::GenerateParams;
use goalrl::goals::rulegen::*;
use goalrl::learn::env::ActionSet;
use goalrl::learn::reward::compound::Compound;
use goalrl::learn::reward::RewardParams;
use goalrl::learn::space::StateSpace;
use goalrl_sim::Simulator;
use goalrl_sim::{Arena, EpuckParams};
use proptest::prelude::*;

fn run(arena: &str, steps: u64, seed: u64) -> GeneratedRules {
    let sim = Simulator::new(Arena::preset(arena).unwrap(), EpuckParams::default()).unwrap();
    let p = RuleGenParams {
        goals: GenerateParams {
            steps,
            seed,
            geometry_samples: 2,
            ..GenerateParams::default()
        },
        ..RuleGenParams::default()
    };
    generate(
        &sim,
        &StateSpace::section5(),
        ActionSet::section5(),
        "gen",
        ["gen-states.toml", "gen-events.toml"],
        &p,
    )
    .unwrap()
}

/// Writes the three files and loads the rules the way an experiment does.
fn load_written(g: &GeneratedRules, tag: &str) -> Compound {
    let dir = std::env::temp_dir().join(format!("goalrl-rulegen-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("gen.toml"), g.rules_toml(&["test".into()])).unwrap();
    std::fs::write(dir.join("gen-states.toml"), g.states.to_toml()).unwrap();
    std::fs::write(dir.join("gen-events.toml"), g.events.to_toml()).unwrap();
    let c = Compound::load(dir.join("gen.toml").to_str().unwrap(), &RewardParams::default()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    c
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    /// Whatever the arena and the seed, the generated rules load (the rule checker runs on
    /// load and refuses a rule that cannot fire or cannot reward), and every rule says why.
    #[test]
    fn generated_rules_always_pass_the_rule_checker(a in 0usize..4, seed in 0u64..1000) {
        let arena = ["maze", "obstacles", "circular-track", "small-25cm"][a];
        let g = run(arena, 6_000, seed);
        let report = goalrl::learn::reward::rulecheck::check(&g.compound.rules, g.compound.view().on(), &StateSpace::section5());
        prop_assert!(report.first_problem().is_none(), "{:?}", report.first_problem());
        prop_assert!(report.rules.iter().all(|r| r.fires != Some(false)));
        let loaded = load_written(&g, &format!("{arena}-{seed}"));
        prop_assert_eq!(loaded.rules.len(), g.spec.rules.len());
        prop_assert_eq!(g.choices.len(), g.spec.rules.len());
        let text = g.rules_toml(&[]);
        prop_assert_eq!(text.matches("[[rule]]").count(), g.spec.rules.len());
        prop_assert!(text.matches("\n# R").count() + text.matches("\n# else").count() >= g.spec.rules.len());
    }
}

#[test]
fn the_same_rules_whatever_the_thread_count() {
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let four = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let a = one.install(|| run("obstacles", 8_000, 3));
    let b = four.install(|| run("obstacles", 8_000, 3));
    assert_eq!(a.rules_toml(&[]), b.rules_toml(&[]));
    assert_eq!(a.states.to_toml(), b.states.to_toml());
    assert_eq!(a.events.to_toml(), b.events.to_toml());
}

#[test]
fn a_given_target_is_held_where_it_can_be_and_an_unknown_one_is_refused() {
    let g = run("maze", 10_000, 1);
    let sim = Simulator::new(Arena::preset("maze").unwrap(), EpuckParams::default()).unwrap();
    let p = RuleGenParams {
        goals: GenerateParams {
            steps: 10_000,
            seed: 1,
            geometry_samples: 2,
            ..GenerateParams::default()
        },
        target: Some(g.target.0.clone()),
        ..RuleGenParams::default()
    };
    let with = |p: &RuleGenParams| {
        generate(
            &sim,
            &StateSpace::section5(),
            ActionSet::section5(),
            "gen",
            ["a.toml", "b.toml"],
            p,
        )
    };
    let given = with(&p).unwrap();
    // Naming the target the search found gives the same rules.
    assert_eq!(given.spec.rules, g.spec.rules);
    // The target's own rule, where there is one, is the target.
    assert!(
        g.choices
            .iter()
            .any(|c| c.candidate == g.target.0 && c.relation.is_none()),
        "{:#?}",
        g.choices
    );
    let p = RuleGenParams {
        target: Some("maintain G9999".into()),
        ..p
    };
    let e = with(&p).unwrap_err().to_string();
    assert!(e.contains("target = maintain G9999: is no candidate"), "{e}");
    assert!(!e.contains("--"), "the library names no flag: {e}");
}
