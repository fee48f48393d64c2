//! The experiment files the project ships: the built-ins and the sensitivity runs beside them.

#[test]
fn every_shipped_experiment_file_compiles() {
    // The built-ins, and the sensitivity runs (which extend them), so neither can rot.
    let exps = goalrl_repro::experiment::Experiment::builtin().unwrap();
    assert_eq!(exps.len(), goalrl_repro::builtin::EXPERIMENTS.len());
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/sensitivity");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let x = goalrl_repro::experiment::Experiment::load(p.to_str().unwrap()).unwrap();
            assert!(
                x.spec.id.contains('-') && !x.spec.discussion.is_empty(),
                "{}",
                p.display()
            );
            n += 1;
        }
    }
    assert!(n >= 4);
}

#[test]
fn every_shipped_sweep_compiles() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/sweeps");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let s = goalrl_repro::sweep::Sweep::load(&p).unwrap();
            assert!(s.points.len() >= 4, "{}", p.display());
            n += 1;
        }
    }
    assert!(n >= 2);
}
