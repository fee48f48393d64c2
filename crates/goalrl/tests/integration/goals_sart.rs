//! Tests of `goalrl::goals::sart` (`crates/goalrl/src/goals/sart.rs`).

use goalrl::goals::sart::*;
use rand::RngExt;

/// Points around `centres` with uniform noise of half-width `spread`.
fn blobs(centres: &[[f64; 3]], per: usize, spread: f64, seed: u64) -> Vec<f64> {
    let mut r = goalrl::rng::rng(seed);
    let mut v = Vec::new();
    for _ in 0..per {
        for c in centres {
            for &ci in c {
                v.push(ci + r.random_range(-spread..spread));
            }
        }
    }
    v
}

/// SART with `vigilance` (other settings default) fitted to 3-attribute `data` in `[0, 1]`.
fn fitted(data: &[f64], vigilance: f64) -> Sart {
    let mut s = Sart::new(
        SartParams {
            vigilance,
            ..Default::default()
        },
        &[(0.0, 1.0); 3],
    )
    .unwrap();
    s.fit(data);
    s
}

const C: [[f64; 3]; 4] = [[0.1, 0.1, 0.1], [0.9, 0.1, 0.5], [0.5, 0.9, 0.9], [0.1, 0.8, 0.2]];

#[test]
fn known_clusters_are_recovered() {
    let s = fitted(&blobs(&C, 500, 0.05, 1), 0.8);
    assert_eq!(s.len(), 4, "{:?}", s.centres());
    for c in &C {
        let near = s
            .centres()
            .iter()
            .map(|w| w.iter().zip(c).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt())
            .fold(f64::INFINITY, f64::min);
        assert!(near < 0.02, "centre {c:?} recovered within {near}");
    }
    assert_eq!(s.counts().iter().sum::<u64>(), 2000);
}

#[test]
fn more_vigilance_never_gives_fewer_clusters() {
    let data = blobs(&C, 300, 0.2, 2);
    let mut last = 0;
    for k in 0..=20 {
        let v = k as f64 / 20.0;
        let s = fitted(&data, v);
        assert!(s.len() >= last, "vigilance {v}: {} < {last}", s.len());
        last = s.len();
    }
    assert!(last > 4);
}

#[test]
fn separated_clusters_do_not_depend_on_presentation_order() {
    let data = blobs(&C, 300, 0.05, 3);
    let mut rows: Vec<&[f64]> = data.chunks_exact(3).collect();
    let mut r = goalrl::rng::rng(9);
    for i in (1..rows.len()).rev() {
        rows.swap(i, r.random_range(0..=i));
    }
    let shuffled: Vec<f64> = rows.concat();
    let run = |d: &[f64]| {
        let s = fitted(d, 0.8);
        let mut c = s.centres();
        c.sort_by(|a, b| a.partial_cmp(b).unwrap());
        c
    };
    let (a, b) = (run(&data), run(&shuffled));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!(x.iter().zip(y).all(|(p, q)| (p - q).abs() < 0.01), "{x:?} vs {y:?}");
    }
}

#[test]
fn vigilance_outside_the_unit_interval_is_refused() {
    let e = Sart::new(
        SartParams {
            vigilance: 1.5,
            ..Default::default()
        },
        &[(0.0, 1.0)],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("sart.vigilance") && e.contains("[0, 1]"), "{e}");
}
