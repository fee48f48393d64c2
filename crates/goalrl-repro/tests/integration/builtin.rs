//! Tests of `goalrl_repro::builtin` (`crates/goalrl-repro/src/builtin.rs`).

#[test]
fn every_built_in_experiment_has_its_id() {
    for (id, _) in goalrl_repro::builtin::EXPERIMENTS {
        let e = goalrl_repro::experiment::Experiment::load(id).unwrap();
        assert_eq!(e.spec.id, id);
    }
}
