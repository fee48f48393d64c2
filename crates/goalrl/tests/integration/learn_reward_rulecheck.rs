//! Tests of `goalrl::learn::reward::rulecheck` (`crates/goalrl/src/learn/reward/rulecheck.rs`).

use goalrl::learn::reward::compound::parse_rules;
use goalrl::learn::reward::compound::{Compound, RULES as BUILTIN_RULES};
use goalrl::learn::reward::rulecheck::*;
use goalrl::learn::reward::RewardOn;
use goalrl::learn::reward::RewardParams;
use goalrl::learn::space::StateSpace;

fn compile(text: &str, params: &RewardParams) -> goalrl::error::Result<Compound> {
    let spec = parse_rules(text, "mine.toml").unwrap();
    Compound::from_spec(&spec, "mine.toml", None, params)
}

/// A rules file over Section 5's space with a catalog of its own, written to a temporary
/// folder (the catalog path must resolve).
fn with_catalog(catalog: &str, rules: &str) -> (tempdir::Dir, String) {
    let d = tempdir::Dir::new();
    std::fs::write(d.path().join("goals.toml"), catalog).unwrap();
    let r = rules.replace("GOALS", &d.path().join("goals.toml").display().to_string());
    (d, r)
}

mod tempdir {
    /// A folder removed on drop.
    pub struct Dir(std::path::PathBuf);
    impl Dir {
        pub fn new() -> Self {
            use std::sync::atomic::{AtomicU32, Ordering};
            static N: AtomicU32 = AtomicU32::new(0);
            let p = std::env::temp_dir().join(format!(
                "goalrl-rulecheck-{}-{}",
                std::process::id(),
                N.fetch_add(1, Ordering::Relaxed)
            ));
            std::fs::create_dir_all(&p).unwrap();
            Dir(p)
        }
        pub fn path(&self) -> &std::path::Path {
            &self.0
        }
    }
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

const CATALOG: &str = "name='mine'\nkind='state'\nspace='section5'\n\
    [[goal]]\nid='forward-clear'\nvalues=[1,1,0,0,0,0,0,0,0,0,0]\n\
    [[goal]]\nid='forward'\nvalues=[1,1,0,0,0,0,0,0,0,0,0]\nfree=['sL','sR','sFL','sFR','sRL','sRR','gL','gC','gR']\n";

#[test]
fn every_built_in_rule_can_fire_and_reward() {
    for on in [RewardOn::LearningState, RewardOn::StateVector] {
        let params = RewardParams {
            on,
            ..Default::default()
        };
        for (name, _) in BUILTIN_RULES {
            let c = Compound::load(name, &params).unwrap();
            let report = check(&c.rules, c.view().on(), &StateSpace::section5());
            for r in &report.rules {
                assert_eq!(r.fires, Some(true), "{name} rule[{}]", r.index);
                assert!(
                    r.unrewardable.is_none(),
                    "{name} rule[{}]: {:?}",
                    r.index,
                    r.unrewardable
                );
            }
        }
    }
}

#[test]
fn a_goal_the_condition_rules_out_is_refused_with_the_attribute_and_the_fix() {
    let rules = "name='x'\nspace='section5'\ngoals=['GOALS']\n\
        [[rule]]\nwhen='sRL == 1 or sRR == 1'\ntype='maintenance'\ngoal='forward-clear'\n";
    let (_d, text) = with_catalog(CATALOG, rules);
    let e = compile(&text, &RewardParams::default()).unwrap_err().to_string();
    assert!(e.contains("mine.toml") && e.contains("rule[0]"), "{e}");
    assert!(e.contains("`sRL`") || e.contains("`sRR`"), "names the attribute: {e}");
    assert!(e.contains("free = ["), "gives the fix: {e}");
    // The same rule with the goal that leaves the sensors free is accepted.
    let ok = text.replace("goal='forward-clear'", "goal='forward'");
    compile(&ok, &RewardParams::default()).unwrap();
}

#[test]
fn a_shadowed_rule_is_refused() {
    let rules = "name='x'\nspace='section5'\ngoals=['GOALS']\n\
        [[rule]]\nwhen='sL == 1'\ntype='maintenance'\ngoal='forward'\n\
        [[rule]]\nwhen='sL == 1 and sR == 1'\ntype='maintenance'\ngoal='forward'\n";
    let (_d, text) = with_catalog(CATALOG, rules);
    let e = compile(&text, &RewardParams::default()).unwrap_err().to_string();
    assert!(e.contains("rule[1]") && e.contains("never fires"), "{e}");
    // In the other order both fire.
    let swapped = "name='x'\nspace='section5'\ngoals=['GOALS']\n\
        [[rule]]\nwhen='sL == 1 and sR == 1'\ntype='maintenance'\ngoal='forward'\n\
        [[rule]]\nwhen='sL == 1'\ntype='maintenance'\ngoal='forward'\n";
    let (_d2, text) = with_catalog(CATALOG, swapped);
    compile(&text, &RewardParams::default()).unwrap();
}

#[test]
fn a_contradictory_condition_is_refused() {
    let rules = "name='x'\nspace='section5'\ngoals=['GOALS']\n\
        [[rule]]\nwhen='sL == 1 and sL == 0'\ntype='maintenance'\ngoal='forward'\n";
    let (_d, text) = with_catalog(CATALOG, rules);
    let e = compile(&text, &RewardParams::default()).unwrap_err().to_string();
    assert!(e.contains("rule[0]"), "{e}");
}

#[test]
fn approach_needs_admitted_states_beyond_rho_and_events_need_a_reachable_change() {
    // Approaching `forward` (wheels only) while both wheels are forward: every admitted
    // state is at distance 0, so it can never approach.
    let rules = "name='x'\nspace='section5'\ngoals=['GOALS']\n\
        [[rule]]\nwhen='wR_dir == 1 and wL_dir == 1'\ntype='approach'\ngoal='forward'\n";
    let (_d, text) = with_catalog(CATALOG, rules);
    let e = compile(&text, &RewardParams::default()).unwrap_err().to_string();
    assert!(e.contains("within 0.00") && e.contains("maintenance"), "{e}");
    // Achieving "left wheel direction drops" while the left wheel is forward is impossible
    // (the change of wL_dir can only be 0 or +1 into the state wL_dir = 1).
    let rules = "name='x'\nspace='section5'\ngoals=['section5-events']\n\
        [[rule]]\nwhen='wL_dir == 1'\ntype='achievement'\ngoal='turn-left'\n";
    let e = compile(rules, &RewardParams::default()).unwrap_err().to_string();
    assert!(e.contains("change of `wL_dir`"), "{e}");
}

#[test]
fn continuous_attributes_are_bounded_on_the_state_vector_and_enumerated_on_the_learning_state() {
    // Section 4's space: maintain G1 (2.5, 2.5, 1.8, 0, …) while wR < -2: wR is at least
    // 4.5 from 2.5, so the rule cannot reward on either reading.
    let c = "name='g'\nkind='state'\nspace='section4'\n[[goal]]\nid='G1'\nvalues=[2.5,2.5,1.8,0,0,0,0,0,0]\n";
    let rules = "name='x'\nspace='section4'\ngoals=['GOALS']\n\
        [[rule]]\nwhen='wR < -2'\ntype='maintenance'\ngoal='G1'\n\
        [[rule]]\nwhen='true'\ntype='maintenance'\ngoal='G1'\n";
    let (_d, text) = with_catalog(c, rules);
    for on in [RewardOn::StateVector, RewardOn::LearningState] {
        let params = RewardParams {
            on,
            ..Default::default()
        };
        let e = compile(&text, &params).unwrap_err().to_string();
        assert!(e.contains("rule[0]") && e.contains("`wR`"), "{on:?}: {e}");
    }
    let ok = text.replace("wR < -2", "wR > 2");
    for on in [RewardOn::StateVector, RewardOn::LearningState] {
        let params = RewardParams {
            on,
            ..Default::default()
        };
        let c = compile(&ok, &params).unwrap();
        let r = check(&c.rules, c.view().on(), &StateSpace::section4());
        assert_eq!(r.rules[0].fires, Some(true));
        assert_eq!(r.rules[1].fires, Some(true), "`true` still takes wR <= 2");
    }
}
