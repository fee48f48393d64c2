//! Tests of `goalrl_repro::prose` (`crates/goalrl-repro/src/prose.rs`).

use goalrl_repro::experiment::Spread;
use goalrl_repro::prose::*;

#[test]
fn templates_parse_and_bad_ones_are_refused_with_the_fix() {
    let p = parse("Agrees for {pattern} goals; aG5 {aG5.M2} ({aG5.M2.paper} in the paper), {{x}}.").unwrap();
    assert_eq!(p.len(), 7);
    assert_eq!(p[6], Piece::Text(" in the paper), {x}.".into()));
    assert!(
        matches!(&p[3], Piece::Hole(Placeholder { field: Field::Metric(g, m, s), .. }) if g == "aG5" && m == "M2" && s.is_empty())
    );
    let x = parse("{table4-state-vector:aG5.M2.mean}").unwrap();
    assert!(matches!(&x[1], Piece::Hole(Placeholder { experiment: Some(id), .. }) if id == "table4-state-vector"));
    for bad in [
        "{patern}",
        "{aG5.M9}",
        "{aG5.M2.median}",
        "open {aG5.M2",
        "close }",
        "{.M2}",
    ] {
        let e = parse(bad).unwrap_err();
        assert!(e.contains("placeholder") || e.contains("brace"), "{bad}: {e}");
    }
    assert!(check("{aG5.M2}", &["aG1", "aG5"]).is_ok());
    let e = check("{aG50.M2}", &["aG1", "aG5"]).unwrap_err();
    assert!(e.contains("aG50") && e.contains("aG1, aG5"), "{e}");
    // Another experiment's goals are checked when it is filled, not here.
    assert!(check("{other:G9.M2}", &["aG1"]).is_ok());
}

#[test]
fn numbers_are_written_as_the_tables_write_them() {
    assert_eq!(num(4387.4), "4387");
    assert_eq!(num(34.14), "34.1");
    assert_eq!(num(0.051), "0.05");
    assert_eq!(num(12.0), "12");
    assert_eq!(spread_label(Spread::Ci95), "95 % CI");
}
