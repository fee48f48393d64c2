//! Tests of `goalrl::learn::space` (`crates/goalrl/src/learn/space/mod.rs`).

use goalrl::learn::space::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

#[test]
fn section4_has_the_papers_size_and_a_dense_index() {
    let s = StateSpace::section4();
    assert_eq!(s.num_states(), 46_656);
    let lo = [-PI, -PI, -PI, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let hi = [PI, PI, PI, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    assert_eq!(s.index(&lo), 0);
    assert_eq!(s.index(&hi), 46_655);
    assert_eq!(StateSpace::section5().num_states(), 2048);
}

#[test]
fn the_learning_state_replaces_values_by_bin_centres() {
    let w = 2.0 * PI / 9.0;
    let s = StateSpace::section4();
    let v = s.learning_state(&[2.5, -1.6, 0.1, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    assert!((v[0] - (PI - w / 2.0)).abs() < 1e-12);
    assert!((v[1] - (-2.0 * w)).abs() < 1e-12, "{}", v[1]);
    assert_eq!(&v[2..], &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn a_space_of_ones_own_is_checked_where_it_is_written() {
    let text = |attrs: &str| format!("name = \"mine\"\n{attrs}");
    let one = |name: &str, binning: &str| format!("[[attributes]]\nname = \"{name}\"\nbinning = {binning}\n");
    let fine = text(
        &(one("wR", "{ kind = \"uniform\", min = \"-pi\", max = \"pi\", bins = 17 }")
            + &one(
                "theta",
                "{ kind = \"centred\", min = \"-pi\", max = \"pi\", values = 33 }",
            )
            + &one("sFL", "{ kind = \"binary\" }")),
    );
    let s = StateSpace::from_toml(&fine, "mine.toml").unwrap();
    assert_eq!(s.num_states(), 17 * 33 * 2);
    assert_eq!(s.size_text(), "17 × 33 × 2");
    assert_eq!(StateSpace::section4().size_text(), "9 × 9 × 9 × 2^6");
    let cases = [
        (text("attributes = []"), "field `attributes` is empty"),
        (
            text(&(one("wR", "{ kind = \"binary\" }") + &one("wR", "{ kind = \"binary\" }"))),
            "field `attributes[1].name` `wR` is attributes[0] already",
        ),
        (
            text(&one("wR", "{ kind = \"uniform\", min = 1, max = 0, bins = 3 }")),
            "field `attributes[0] (wR).binning` has range [1, 0]",
        ),
        (
            text(&one("wR", "{ kind = \"centred\", min = 0, max = 1, values = 1 }")),
            "field `attributes[0] (wR).binning.values` is 1",
        ),
        (
            text(&one("wR", "{ kind = \"edges\", edges = [0, 0] }")),
            "field `attributes[0] (wR).binning.edges[1]`",
        ),
        (
            text(&one(
                "wR",
                "{ kind = \"uniform\", min = 0, max = 1, bins = 9, step = 1 }",
            )),
            "unknown field `step`",
        ),
    ];
    for (t, want) in cases {
        let e = StateSpace::from_toml(&t, "mine.toml").unwrap_err().to_string();
        assert!(e.starts_with("mine.toml") && e.contains(want), "{e}\nwanted: {want}");
    }
    // A space of one's own may name anything; one the robot learns in names what it observes.
    for (name, want) in [
        (
            "speed",
            "field `attributes[0].name` `speed` is not something the e-puck observes",
        ),
        ("thetta", "(did you mean `theta`?)"),
    ] {
        let s = StateSpace::from_toml(&text(&one(name, "{ kind = \"binary\" }")), "mine.toml").unwrap();
        let e = s.check_observed("mine.toml").unwrap_err().to_string();
        assert!(e.starts_with("mine.toml") && e.contains(want), "{e}");
    }
    StateSpace::section4().check_observed("x").unwrap();
    // Too many states together: 2^16 bins on four attributes is 2^64.
    let wide = "{ kind = \"uniform\", min = 0, max = 1, bins = 65536 }";
    let t = text(&["wR", "wL", "x", "y"].map(|n| one(n, wide)).concat());
    let e = StateSpace::from_toml(&t, "mine.toml").unwrap_err().to_string();
    assert!(
        e.contains("together give more than 2^53 states (65536 × 65536 × 65536 × 65536)"),
        "{e}"
    );
}

#[test]
fn the_list_of_observables_is_what_from_name_reads() {
    // `Observable::LIST` (for "did you mean") beside `from_name`'s match: the same names.
    let mut seen = std::collections::BTreeSet::new();
    for n in Observable::LIST {
        assert!(Observable::from_name(n).is_some(), "{n}");
        assert!(seen.insert(n), "{n} twice");
    }
    assert!(Observable::from_name("ps8").is_none() && Observable::from_name("speed").is_none());
}

#[test]
fn attributes_say_what_they_are() {
    let s = StateSpace::section4();
    let a = &s.attributes;
    assert!(a[0].is_wheel_speed() && a[1].is_wheel_speed() && !a[2].is_wheel_speed());
    assert!(a[2].is_heading() && a[2].is_angle() && !a[0].is_angle());
    assert!(a[3..].iter().all(|x| x.is_binary() && x.is_sensor()));
    assert!(!a[0].is_binary() && !a[2].is_sensor());
    assert_eq!(
        s.angles(),
        [false, false, true, false, false, false, false, false, false]
    );
    let s5 = StateSpace::section5();
    assert!(s5.attributes[..2]
        .iter()
        .all(|x| x.is_binary() && !x.is_sensor() && !x.is_wheel_speed()));
    assert!(s5.attributes[8..].iter().all(|x| x.is_sensor()), "ground sensors");
    let odd = Attribute {
        name: "voltage".into(),
        binning: Binning::Binary,
        angle: false,
    };
    assert!(s.attributes[0].binning == Binning::NINE);
    assert_eq!(odd.observable(), None);
    assert!(!odd.is_sensor() && !odd.is_heading());
}

#[test]
fn events_wrap_angles_where_the_caller_asks() {
    // A turn from 3.1 to −3.1 rad is a change of 2π − 6.2 ≈ 0.083 rad when wrapped.
    let w = 2.0 * PI - 6.2;
    assert!((change(3.1, -3.1, true) - w).abs() < 1e-12);
    assert_eq!(change(3.1, -3.1, false), -6.2);
    assert_eq!(change(0.5, 2.0, true), 1.5);
    let s = StateSpace::section4();
    let prev = [1.0, 2.0, 3.1, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let cur = [1.5, 1.0, -3.1, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let e: Vec<f64> = s.event(&prev, &cur).collect();
    assert_eq!((e[0], e[1], e[3], e[4]), (0.5, -1.0, 1.0, -1.0));
    assert!((e[2] - w).abs() < 1e-12, "θ is wrapped: {}", e[2]);
}

#[test]
fn every_index_is_reached_exactly_once() {
    let s = StateSpace::section5();
    let mut seen = vec![false; 2048];
    for i in 0..2048u64 {
        let v: Vec<f64> = (0..11).rev().map(|k| ((i >> k) & 1) as f64).collect();
        let idx = s.index(&v) as usize;
        assert!(!seen[idx]);
        seen[idx] = true;
    }
}
use goalrl::learn::space::Binning;

#[derive(Deserialize, Serialize)]
struct Holder {
    space: SpaceRef,
}

#[test]
fn three_forms_read_and_write_back() {
    let h: Holder = toml::from_str("space = \"section4\"").unwrap();
    assert_eq!(h.space, SpaceRef::default());
    assert_eq!(h.space.resolve(None).unwrap(), StateSpace::section4());
    let text = "space = { name = \"mine\", attributes = [ { name = \"wR\", binning = { kind = \"centred\", min = \"-pi\", max = \"pi\", values = 9 } }, { name = \"sL\", binning = { kind = \"binary\" } } ] }";
    let h: Holder = toml::from_str(text).unwrap();
    let s = h.space.resolve(None).unwrap();
    assert_eq!(s.names(), ["wR", "sL"]);
    assert_eq!(s.num_states(), 18);
    assert!(matches!(s.attributes[0].binning, Binning::Centred { values: 9, .. }));
    let back: Holder = toml::from_str(&toml::to_string(&h).unwrap()).unwrap();
    assert_eq!(back.space, h.space);
}

#[test]
fn a_mistake_inside_a_written_space_is_named() {
    let e = toml::from_str::<Holder>("space = { name = \"m\", atributes = [] }")
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("unknown field `atributes`"), "{e}");
    let e = toml::from_str::<Holder>(
        "space = { name = \"m\", attributes = [ { name = \"wR\", binning = { kind = \"even\" } } ] }",
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("unknown variant `even`"), "{e}");
    let h: Holder = toml::from_str(
        "space = { name = \"m\", attributes = [ { name = \"speed\", binning = { kind = \"binary\" } } ] }",
    )
    .unwrap();
    let s = h.space.resolve(None).unwrap();
    let e = s.check_observed("space `m`").unwrap_err().to_string();
    assert!(
        e.contains("space `m`: field `attributes[0].name` `speed` is not something the e-puck observes"),
        "{e}"
    );
}

#[test]
fn a_space_file_resolves_against_the_folder_that_names_it() {
    let dir = std::env::temp_dir().join(format!("goalrl-space-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut s = StateSpace::section4();
    s.name = "copy".into();
    std::fs::write(dir.join("copy.toml"), s.to_toml()).unwrap();
    let r = SpaceRef::Preset("copy.toml".into());
    assert_eq!(r.resolve(Some(&dir)).unwrap(), s);
    let e = SpaceRef::Preset("missing.toml".into())
        .resolve(Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.toml"), "{e}");
    let e = SpaceRef::Preset("section44".into())
        .resolve(None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean `section4`?"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
