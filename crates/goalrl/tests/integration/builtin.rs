//! Tests of `goalrl::builtin` (`crates/goalrl/src/builtin.rs`).

use goalrl::builtin::*;
use goalrl::learn::env::ActionSet;

#[test]
fn every_built_in_loads() {
    use goalrl::learn::space::StateSpace;
    for (name, text) in SPACES {
        let s = StateSpace::preset(name).unwrap();
        assert_eq!(s.name, name);
        // The file writes back to an equal space.
        assert_eq!(StateSpace::from_toml(&s.to_toml(), name).unwrap(), s);
        assert!(text.contains(&format!("name = \"{name}\"")));
    }
    assert_eq!(StateSpace::section4(), StateSpace::preset("section4").unwrap());
    assert_eq!(StateSpace::section4_lr(), StateSpace::preset("section4-lr").unwrap());
    assert_eq!(StateSpace::section5(), StateSpace::preset("section5").unwrap());
    for (name, make) in ACTION_SETS {
        assert_eq!(ActionSet::preset(name).unwrap(), make());
    }
    for name in names(Kind::Catalog) {
        goalrl::learn::goal::Catalog::load(name).unwrap();
    }
    for name in names(Kind::Rules) {
        goalrl::learn::reward::compound::Compound::load(name, &Default::default()).unwrap();
    }
    for name in names(Kind::Arena) {
        goalrl_sim::Arena::preset(name).unwrap();
    }
}

#[test]
fn a_misspelt_built_in_is_an_error_of_its_own() {
    let e = misspelt(Kind::Catalog, "paper-tabel1")
        .expect("close to paper-table1")
        .to_string();
    assert!(
        e.starts_with("unknown catalog `paper-tabel1`: did you mean `paper-table1`? (built-in: paper-table1,"),
        "{e}"
    );
    assert!(
        misspelt(Kind::Rules, "my-rules.toml").is_none(),
        "far from every built-in: a file"
    );
    let e = goalrl::learn::space::StateSpace::preset("section44")
        .unwrap_err()
        .to_string();
    assert!(e.contains("(did you mean `section4`?)"), "{e}");
    let e = goalrl::learn::goal::Catalog::load("paper-tabel4")
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean `paper-table4`?"), "{e}");
}

#[test]
fn fixes_list_every_name() {
    assert_eq!(one_of(Kind::Space), "`section4`, `section4-lr` or `section5`");
    assert_eq!(one_of(Kind::ActionSet), "`section4` or `section5`");
    assert!(text(Kind::Catalog, "paper-table1").is_some() && text(Kind::ActionSet, "section4").is_none());
    assert!(text(Kind::Space, "section4").is_some());
}
