//! Tests of `goalrl_repro::sweep::shard` (`crates/goalrl-repro/src/sweep/shard.rs`).

use goalrl_repro::experiment::BudgetOverrides;
use goalrl_repro::runner::Job;
use goalrl_repro::sweep::shard::*;
use std::path::PathBuf;

#[test]
fn shards_parse_and_partition_the_jobs() {
    assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
    for bad in ["0/3", "4/3", "1/0", "3", "a/b", "-1/3"] {
        let e = Shard::parse(bad).unwrap_err().to_string();
        assert!(e.starts_with("shard") && !e.contains("--"), "{bad}: {e}");
    }
    // Every job in exactly one shard, and the loads balanced: 50 jobs of costs 1..=50
    // (1,275 in all) over 4 shards by longest-first greedy.
    let n = 4;
    let costs: Vec<f64> = (1..=50).map(f64::from).collect();
    let jobs: Vec<Job> = (0..50).map(|row| Job::Chain { exp: 0, row }).collect();
    let mut seen = vec![0; 50];
    let mut loads = Vec::new();
    for k in 1..=n {
        let mine = Shard { k, n }.select(&jobs, &costs);
        for (i, _) in &mine {
            seen[*i] += 1;
            assert_eq!(Shard::of(*i, n, &costs).k, k, "job {i}");
        }
        loads.push(mine.iter().map(|(i, _)| costs[*i]).sum::<f64>());
    }
    assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
    let (lo, hi) = loads.iter().fold((f64::MAX, 0.0f64), |(a, b), &l| (a.min(l), b.max(l)));
    assert!((hi - lo) / (1_275.0 / 4.0) < 0.01, "loads {loads:?}");
}

fn manifest(k: u32, n: u32) -> (PathBuf, Manifest) {
    (
        PathBuf::from(format!("s{k}")),
        Manifest {
            sweep: "sw".into(),
            spec: "sw.toml".into(),
            fingerprint: "ab".into(),
            shard: Shard { k, n },
            budget: BudgetOverrides::default(),
            quick: false,
            jobs: 3,
            complete: true,
        },
    )
}

#[test]
fn a_set_of_shards_is_checked_whole() {
    assert!(check_set(&[manifest(1, 2), manifest(2, 2)]).is_ok());
    let e = check_set(&[manifest(1, 3), manifest(3, 3)]).unwrap_err().to_string();
    assert!(e.contains("shards 2/3 are missing"), "{e}");
    let e = check_set(&[manifest(1, 2), manifest(1, 2)]).unwrap_err().to_string();
    assert!(e.contains("given twice"), "{e}");
    let mut other = manifest(2, 2);
    other.1.fingerprint = "cd".into();
    let e = check_set(&[manifest(1, 2), other]).unwrap_err().to_string();
    assert!(e.contains("merge the shards of one sweep"), "{e}");
    let mut unfinished = manifest(2, 2);
    unfinished.1.complete = false;
    let e = check_set(&[manifest(1, 2), unfinished]).unwrap_err().to_string();
    assert!(e.contains("did not finish"), "{e}");
}

#[test]
fn an_edited_manifest_is_refused_when_read() {
    let dir = std::env::temp_dir().join(format!("goalrl-manifest-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut m = manifest(2, 3).1;
    m.shard.k = 5;
    std::fs::write(dir.join(MANIFEST), serde_json::to_string(&m).unwrap()).unwrap();
    let e = Manifest::read(&dir).unwrap_err().to_string();
    assert!(e.contains("field `shard` 5/3 is not a shard of 3"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
