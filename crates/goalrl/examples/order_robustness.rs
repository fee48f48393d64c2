//! How much SART's clusters depend on the order experience is presented in: 100,000 random-policy
//! states in `open-5m`, clustered in the order they came and in shuffled orders. Prints the
//! number of clusters and how far each large cluster's centre (over 1% of the inputs) is from
//! the nearest centre of the original order. `cargo run --release -p goalrl --example
//! order_robustness`; the figures are in docs/REPRODUCTION.md.

use goalrl::goals::generate::gather;
use goalrl::goals::sart::{Sart, SartParams};
use goalrl::learn::env::{ActionSet, EpuckEnv};
use goalrl::learn::space::StateSpace;
use goalrl::rng::{below, rng};
use goalrl_sim::{Arena, EpuckParams, Simulator};

fn main() -> Result<(), goalrl::Error> {
    let space = StateSpace::section4();
    let sim = Simulator::new(Arena::preset("open-5m")?, EpuckParams::default())?;
    let mut env = EpuckEnv::new(sim, space, ActionSet::section4(), 1)?;
    let exp = gather(&mut env, 100_000, 1);
    let pi = std::f64::consts::PI;
    let ranges: Vec<(f64, f64)> = (0..9).map(|i| if i < 3 { (-pi, pi) } else { (0.0, 1.0) }).collect();
    for v in [0.85, 0.93] {
        let p = SartParams {
            vigilance: v,
            ..SartParams::default()
        };
        let fit = |rows: &[f64]| -> Result<Sart, goalrl::Error> {
            let mut s = Sart::new(p.clone(), &ranges)?;
            s.fit(rows);
            Ok(s)
        };
        let base = fit(&exp.states)?;
        let big = |s: &Sart| -> Vec<Vec<f64>> {
            s.centres()
                .into_iter()
                .zip(s.counts())
                .filter(|(_, &n)| n >= 1000)
                .map(|(c, _)| c)
                .collect()
        };
        let base_big = big(&base);
        println!(
            "vigilance {v}: in order {} clusters, {} with over 1% of the inputs",
            base.len(),
            base_big.len()
        );
        for seed in 1..=3u64 {
            let mut idx: Vec<usize> = (0..exp.states.len() / 9).collect();
            let mut r = rng(seed);
            for i in (1..idx.len()).rev() {
                idx.swap(i, below(&mut r, i as u32 + 1) as usize);
            }
            let rows: Vec<f64> = idx
                .iter()
                .flat_map(|&i| exp.states[i * 9..i * 9 + 9].iter().copied())
                .collect();
            let s = fit(&rows)?;
            let sb = big(&s);
            // Distance (normalised by the ranges) from each large shuffled centre to the nearest
            // large centre of the original order.
            let d: Vec<f64> = sb
                .iter()
                .map(|c| {
                    base_big
                        .iter()
                        .map(|b| {
                            c.iter()
                                .zip(b)
                                .zip(&ranges)
                                .map(|((x, y), (lo, hi))| ((x - y) / (hi - lo)).powi(2))
                                .sum::<f64>()
                                .sqrt()
                        })
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
            let max = d.iter().cloned().fold(0.0, f64::max);
            let mean = d.iter().sum::<f64>() / d.len().max(1) as f64;
            println!(
                "  shuffle {seed}: {} clusters, {} large; large centres from the in-order ones: mean {mean:.3}, max {max:.3}",
                s.len(),
                sb.len()
            );
        }
    }
    Ok(())
}
