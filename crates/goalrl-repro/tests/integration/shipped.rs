//! The experiment files the project ships: the built-ins and the sensitivity runs beside them.

#[test]
fn every_shipped_experiment_file_compiles() {
    // The built-ins, and the sensitivity runs (which extend them), so neither can rot: the files
    // of `experiments/sensitivity/` and of its folders of runs (`control-period-32ms/`, …), not
    // the arenas and catalogs they name. Their ids are distinct, so that
    // `goalrl run experiments/sensitivity/*.toml experiments/sensitivity/*/*.toml` can run them
    // together.
    let exps = goalrl_repro::experiment::Experiment::builtin().unwrap();
    assert_eq!(exps.len(), goalrl_repro::builtin::EXPERIMENTS.len());
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/sensitivity");
    let tomls = |d: &std::path::Path| {
        let mut v: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        v.sort();
        v
    };
    let mut files = tomls(&dir);
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if p.is_dir() && name != "arenas" && name != "catalogs" {
            files.extend(tomls(&p));
        }
    }
    let mut ids = std::collections::BTreeMap::new();
    for p in &files {
        let x = goalrl_repro::experiment::Experiment::load(p.to_str().unwrap()).unwrap();
        assert!(
            x.spec.id.contains('-') && !x.spec.discussion.is_empty() && x.spec.sensitivity,
            "{}",
            p.display()
        );
        if let Some(other) = ids.insert(x.spec.id.clone(), p.clone()) {
            panic!("{} and {} share the id `{}`", other.display(), p.display(), x.spec.id);
        }
    }
    assert!(files.len() >= 20, "{}", files.len());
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
