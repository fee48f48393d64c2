//! Tests of `goalrl::goals::regions` (`crates/goalrl/src/goals/regions.rs`).

use goalrl::goals::regions::*;
use goalrl::goals::sart::SartParams;
use goalrl::learn::space::StateSpace;
use goalrl::rng::{below, rng};

/// Section 5 states drawn from three known sensor patterns (wheels at random), with 3% of
/// the states carrying one extra random sensor flip.
fn synthetic(n: usize, seed: u64) -> (Vec<f64>, [[f64; 9]; 3]) {
    let patterns = [
        [1., 0., 0., 0., 0., 0., 0., 0., 0.], // wall on the left
        [0., 0., 1., 1., 0., 0., 0., 0., 0.], // wall in front
        [0., 0., 0., 0., 0., 0., 1., 1., 1.], // on the track, nothing near
    ];
    let mut r = rng(seed);
    let mut s = Vec::new();
    for _ in 0..n {
        let p = patterns[below(&mut r, 3) as usize];
        let mut v = vec![below(&mut r, 2) as f64, below(&mut r, 2) as f64];
        v.extend(p);
        if below(&mut r, 100) < 3 {
            let k = 2 + below(&mut r, 9) as usize;
            v[k] = 1.0 - v[k];
        }
        s.extend(v);
    }
    (s, patterns)
}

#[test]
fn three_known_patterns_are_recovered_as_three_regions() {
    let space = StateSpace::section5();
    let (s, patterns) = synthetic(30_000, 3);
    let regions = find(&s, &space, &RegionParams::default()).unwrap();
    assert_eq!(regions.len(), 3, "{regions:#?}");
    for p in patterns {
        let mut st = vec![1.0, 1.0];
        st.extend(p);
        // Exactly one region takes the pattern, with every sensor fixed as the pattern says.
        let holding: Vec<&Region> = regions.iter().filter(|r| r.compile(&space).holds(&st)).collect();
        assert_eq!(holding.len(), 1, "{p:?}: {regions:#?}");
        let r = holding[0];
        assert_eq!(r.fixed.len(), 9, "{r:?}");
        assert!((r.share - 1.0 / 3.0).abs() < 0.03, "{r:?}");
    }
    assert!(regions.iter().any(|r| r.words.contains("obstacle on the left")));
    assert!(regions.iter().any(|r| r
        .words
        .contains("dark floor under the left, centre, right ground sensors")));
    // Wheels are not region attributes, so no condition names them.
    assert!(regions.iter().all(|r| !r.condition.contains("_dir")));
}

#[test]
fn impure_attributes_are_left_out_and_continuous_ones_become_ranges() {
    // Section 4: wheel speeds and θ continuous, six binary sensors. Region over sL and wR.
    let space = StateSpace::section4();
    let mut r = rng(5);
    let mut s = Vec::new();
    for _ in 0..4000 {
        let wall = below(&mut r, 2) == 1;
        let wr = if wall {
            -1.0 + below(&mut r, 10) as f64 * 0.05
        } else {
            2.0 + below(&mut r, 10) as f64 * 0.05
        };
        s.extend([wr, 0.0, 0.0, wall as u8 as f64, below(&mut r, 2) as f64, 0., 0., 0., 0.]);
    }
    let p = RegionParams {
        attributes: vec!["wR".into(), "sL".into(), "sR".into()],
        // Coarse enough that a coin-flip sensor (one attribute of three at distance 1:
        // similarity 0.42) does not split a cluster, fine enough that sL with wR does.
        sart: SartParams {
            vigilance: 0.4,
            ..SartParams::default()
        },
        ..RegionParams::default()
    };
    let regions = find(&s, &space, &p).unwrap();
    assert_eq!(regions.len(), 2, "{regions:#?}");
    let texts: Vec<&str> = regions.iter().map(|r| r.condition.as_str()).collect();
    assert!(texts.contains(&"sL == 1 and wR >= -1 and wR <= -0.5"), "{texts:?}");
    assert!(texts.contains(&"sL == 0 and wR >= 2 and wR <= 2.5"), "{texts:?}");
    // sR is a coin flip in both: never fixed.
    assert!(texts.iter().all(|t| !t.contains("sR")));
}

#[test]
fn bad_parameters_are_refused_with_the_field() {
    let space = StateSpace::section5();
    let p = RegionParams {
        purity: 0.3,
        ..RegionParams::default()
    };
    assert!(p
        .validate("x", &space)
        .unwrap_err()
        .to_string()
        .contains("regions.purity"));
    let p = RegionParams {
        attributes: vec!["sX".into()],
        ..RegionParams::default()
    };
    let e = p.validate("x", &space).unwrap_err().to_string();
    assert!(e.contains("regions.attributes[0]") && e.contains("sX"), "{e}");
}
