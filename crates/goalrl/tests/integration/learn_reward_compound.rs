//! Tests of `goalrl::learn::reward::compound` (`crates/goalrl/src/learn/reward/compound.rs`).

use goalrl::learn::reward::compound::*;
use goalrl::learn::reward::{RewardFunction, RewardParams};
use goalrl::learn::space::StateSpace;

#[test]
fn conditions_parse_and_bind_and_tighter_than_or() {
    let s = StateSpace::section5();
    let c = Condition::parse("sL == 1 and sFL == 0 or sR >= 1", &s).unwrap();
    let mut v = vec![0.0; 11];
    assert!(!c.holds(&v));
    v[2] = 1.0; // sL
    assert!(c.holds(&v));
    v[4] = 1.0; // sFL
    assert!(!c.holds(&v));
    v[3] = 1.0; // sR
    assert!(c.holds(&v));
    assert!(Condition::parse("true", &s).unwrap().holds(&v));
    assert!(Condition::parse("sL && sR", &s).is_err());
    let e = Condition::parse("sX == 1", &s).unwrap_err();
    assert!(e.contains("sX") && e.contains("sFL"), "{e}");
}

#[test]
fn the_papers_rule_sets_compile_and_the_first_matching_rule_wins() {
    let p = RewardParams::default();
    for name in goalrl::names::keys(&RULES) {
        let c = Compound::load(name, &p).unwrap();
        assert!(!c.rules.is_empty());
        // Every state has a rule: the last one is the catch-all.
        assert!(c.rule_for(&[1.0; 11]).is_some() || name == "track-following");
    }
    let wf = Compound::load("wall-following", &p).unwrap();
    let free = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let i = wf.rule_for(&free).unwrap();
    assert_eq!(wf.rules[i].goal_id, "forward");
    let o = wf.evaluate(&free, &free);
    assert!(o.success && o.reward == 1.0);
}

#[test]
fn a_rule_naming_a_missing_goal_is_refused() {
    let t = "name='x'\nspace='section5'\ngoals=['section5-goals']\n[[rule]]\nwhen='true'\ntype='maintenance'\ngoal='nope'\n";
    let spec = parse_rules(t, "r.toml").unwrap();
    let e = Compound::from_spec(&spec, "r.toml", None, &RewardParams::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("r.toml") && e.contains("rule[0].goal") && e.contains("nope"),
        "{e}"
    );
    let t = "name='x'\nspace='section5'\ngoals=['section5-goals']\n[[rule]]\nwhen='true'\ntype='achievement'\ngoal='forward'\n";
    let spec = parse_rules(t, "r.toml").unwrap();
    let e = Compound::from_spec(&spec, "r.toml", None, &RewardParams::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("event goals"), "{e}");
}
