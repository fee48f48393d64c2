//! Tests of `goalrl_repro::outputs` (`crates/goalrl-repro/src/outputs.rs`).

use goalrl_repro::experiment::Experiment;
use goalrl_repro::outputs::*;

const T5: &str = "extends = \"table5-compound\"\nid = \"ID\"\n";

fn t5(id: &str, origin: &str) -> Experiment {
    Experiment::from_toml(&T5.replace("ID", id), origin, None).unwrap()
}

#[test]
fn two_experiments_extending_one_base_write_different_files() {
    let (a, b) = (t5("t5-a", "a.toml"), t5("t5-b", "b.toml"));
    check(&[a.clone(), b.clone()]).unwrap();
    let fa = files(&a);
    assert!(fa.contains(&"figures/t5-a/fig7.svg".to_string()), "{fa:?}");
    assert!(fa.contains(&"figures/t5-a/curves.png".to_string()), "{fa:?}");
    assert_eq!(fa[0], "tables/t5-a.csv");
    assert!(files(&b).iter().all(|f| !fa.contains(f)));
    // The paper's figures keep their numbers as file names.
    let t1 = Experiment::load("table1-maintenance").unwrap();
    let f = &figures(&t1)[0];
    assert_eq!(
        (f.id.as_str(), f.svg.as_str()),
        ("fig2a", "figures/table1-maintenance/fig2a.svg")
    );
    assert_eq!(f.row.as_deref(), Some("G1"));
    let curves = figures(&t1).pop().unwrap();
    assert_eq!((curves.id.as_str(), curves.row.as_ref()), (CURVES, None));
}

#[test]
fn a_clash_names_both_experiments_and_the_fix() {
    let err = check(&[t5("mine", "a.toml"), t5("Mine", "b.toml")])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("a.toml (id `mine`)") && err.contains("b.toml (id `Mine`)") && err.contains("tables/Mine.csv"),
        "{err}"
    );
    assert!(err.contains("another `id`") && err.contains("case"), "{err}");
    let err = check(&[t5("x", "a.toml"), t5("x", "a.toml")]).unwrap_err().to_string();
    assert!(err.contains("once"), "{err}");
    // An experiment built in code, past the load-time checks, is refused too.
    let mut e = t5("x", "a.toml");
    e.spec.figures[1].id = "FIG7".into();
    let err = check(&[e]).unwrap_err().to_string();
    assert!(
        err.contains("figures/x/FIG7.svg") && err.contains("every figure"),
        "{err}"
    );
}

#[test]
fn file_names_are_plain() {
    for ok in ["fig2a", "table1-maintenance", "fig4c-G8", "v1.2", "a_b", "géo"] {
        assert!(is_file_name(ok), "{ok}");
    }
    for bad in ["", ".", "..", ".hidden", "x.", "a/b", "a\\b", "a b", "a:b", "a*"] {
        assert!(!is_file_name(bad), "{bad}");
    }
}
