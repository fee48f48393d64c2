//! `goalrl sweep`, end to end: the same `results.json` locally on 1 and 2 threads, after an
//! interruption, and as shards joined by `goalrl sweep merge`; bad sweeps and bad merges refused
//! before any work. (The Ray backend is tested from Python against a real cluster:
//! crates/goalrl-py/tests/test_sweep_ray.py.)

use crate::common::{bounded, fresh, goalrl};
use std::path::{Path, PathBuf};
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(120);

const SWEEP: &str = r#"id = "ag"
title = "Step size x seed on two approach goals"
base = "table2-approach"
[set]
trials = 3
steps = 1500
only = ["G1", "G2"]
[grid]
learner.alpha = [0.1, 0.5]
seed = [1, 2, 3]
"#;

fn spec(d: &Path, text: &str) -> PathBuf {
    let p = d.join("sweep.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `goalrl sweep ARGS`, asserting success; returns stderr.
fn ok(args: &[&dyn AsRef<std::ffi::OsStr>]) -> String {
    let mut c = goalrl();
    c.arg("sweep");
    for a in args {
        c.arg(a);
    }
    let r = bounded(c, LIMIT);
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    r.stderr()
}

/// Runs `goalrl sweep ARGS`, asserting exit 2 with every one of `words` in the message.
fn refused(args: &[&dyn AsRef<std::ffi::OsStr>], words: &[&str]) -> String {
    let mut c = goalrl();
    c.arg("sweep");
    for a in args {
        c.arg(a);
    }
    let r = bounded(c, LIMIT);
    let err = r.stderr();
    assert_eq!(r.code(), Some(2), "{err}");
    for w in words {
        assert!(err.contains(w), "`{w}` not in: {err}");
    }
    err
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The first `name` on `PATH` that is not a virtual environment's (a system Python has no
/// goalrl installed; the test's own venv, when active, would).
fn which(name: &str) -> Result<std::path::PathBuf, ()> {
    let path = std::env::var_os("PATH").ok_or(())?;
    std::env::split_paths(&path)
        .map(|p| p.join(name))
        .find(|p| p.is_file() && !p.ancestors().any(|a| a.join("pyvenv.cfg").is_file()))
        .ok_or(())
}

#[test]
fn local_threads_resume_shards_and_merge_give_the_same_bytes() {
    let d = fresh("sweep-same");
    let s = spec(&d, SWEEP);
    let (one, two) = (d.join("one"), d.join("two"));
    ok(&[&s, &"--out", &one, &"--threads", &"1"]);
    ok(&[&s, &"--out", &two, &"--threads", &"2"]);
    let expected = read(one.join("results.json"));
    assert_eq!(expected, read(two.join("results.json")), "thread count");
    for f in ["sweep.csv", "summary.csv", "tables/ag-4.csv"] {
        assert_eq!(read(one.join(f)), read(two.join(f)), "{f}");
    }
    // The sweep section: 6 points, the summary per swept value (2 + 3 values x 2 rows).
    let r: serde_json::Value = serde_json::from_str(&expected).unwrap();
    assert_eq!(r["experiments"].as_array().unwrap().len(), 6);
    let sw = &r["sweep"];
    assert_eq!(sw["points"][4]["coords"]["learner.alpha"], 0.5);
    assert_eq!(sw["points"][4]["coords"]["seed"], 2);
    assert_eq!(sw["summary"].as_array().unwrap().len(), 10);
    assert!(
        !one.join("figures/ag-1").exists(),
        "a sweep draws none of its points' figures by default"
    );
    // The summary's mean is the mean of the points' means (alpha = 0.5, row G1: points 4-6).
    let m2 = |i: usize| {
        r["experiments"][i]["goals"][0]["metrics"]["M2"]["mean"]
            .as_f64()
            .unwrap()
    };
    let line = sw["summary"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["field"] == "learner.alpha" && l["value"] == 0.5 && l["row"] == "G1")
        .unwrap();
    let want = (m2(3) + m2(4) + m2(5)) / 3.0;
    assert!((line["mean"]["M2"].as_f64().unwrap() - want).abs() < 1e-9, "{line}");
    assert_eq!(line["points"], 3);

    // Interrupted: a journal cut in the middle of a line resumes to the same bytes.
    let cut = d.join("cut");
    ok(&[&s, &"--out", &cut]);
    let journal = read(cut.join("journal.jsonl"));
    let half = journal.len() / 2 + 7;
    std::fs::write(cut.join("journal.jsonl"), &journal[..half]).unwrap();
    std::fs::remove_file(cut.join("results.json")).unwrap();
    let err = ok(&[&s, &"--out", &cut]);
    assert!(err.contains("from the journal"), "{err}");
    assert_eq!(read(cut.join("results.json")), expected, "resumed");

    // Three shards, merged, equal the unsharded run; the journal holds each trial once.
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.join(format!("s{k}"))).collect();
    for (k, dir) in shards.iter().enumerate() {
        let err = ok(&[&s, &"--shard", &format!("{}/3", k + 1), &"--out", dir]);
        assert!(err.contains(&format!("shard {}/3", k + 1)), "{err}");
        assert!(!dir.join("results.json").exists(), "a shard writes no results");
    }
    let lines = |p: &Path| read(p.join("journal.jsonl")).lines().count();
    let total: usize = shards.iter().map(|p| lines(p)).sum();
    assert_eq!(total, lines(&one), "the shards split the trials");
    let merged = d.join("merged");
    ok(&[&"merge", &shards[2], &shards[0], &shards[1], &"--out", &merged]);
    assert_eq!(read(merged.join("results.json")), expected, "merged");
    assert_eq!(read(merged.join("summary.csv")), read(one.join("summary.csv")));
    // One chart per swept field, of the approach goals' judged metric (M5), the same when merged.
    for field in ["learner.alpha", "seed"] {
        let svg = read(one.join(format!("figures/sweep/{field}.svg")));
        assert!(
            svg.contains(&format!("M5 by {field}")) && svg.contains(">G2</text>"),
            "{field}"
        );
        assert_eq!(read(merged.join(format!("figures/sweep/{field}.svg"))), svg);
        assert!(one.join(format!("figures/sweep/{field}.png")).is_file());
    }
    assert!(read(one.join("report.md")).contains("![seed](figures/sweep/seed.svg)"));
    assert_eq!(lines(&merged), lines(&one), "nothing duplicated");

    // A missing shard, a shard given twice, or a changed sweep file are refused.
    let bad = d.join("bad");
    refused(
        &[&"merge", &shards[0], &shards[1], &"--out", &bad],
        &["shards 3/3 are missing"],
    );
    refused(
        &[&"merge", &shards[0], &shards[0], &shards[1], &"--out", &bad],
        &["given twice"],
    );
    let moved = d.join("moved");
    std::fs::create_dir_all(&moved).unwrap();
    let changed = moved.join("sweep.toml");
    std::fs::write(&changed, SWEEP.replace("steps = 1500", "steps = 1600")).unwrap();
    refused(
        &[
            &"merge", &shards[0], &shards[1], &shards[2], &"--spec", &changed, &"--out", &bad,
        ],
        &["is not the sweep the shards ran", "--spec"],
    );
    assert!(!bad.exists(), "nothing written for a refused merge");
    // A shard whose journal lost trials is named.
    std::fs::write(shards[1].join("journal.jsonl"), "").unwrap();
    refused(
        &[&"merge", &shards[0], &shards[1], &shards[2], &"--out", &bad],
        &["lack trials", "of shard 2/3", "run shard 2/3 again"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_sweeps_and_flags_are_refused_before_any_work() {
    let d = fresh("sweep-bad");
    let out = d.join("out");
    let typo = spec(&d, &SWEEP.replace("learner.alpha", "learner.alpah"));
    refused(
        &[&typo, &"--out", &out],
        &["sweep.toml (point 1: learner.alpah = 0.1", "alpah"],
    );
    let s = spec(&d, SWEEP);
    refused(&[&s, &"--shard", &"4/3", &"--out", &out], &["--shard", "1 <= K <= N"]);
    refused(
        &[&s, &"--shard", &"1/2", &"--backend", &"ray", &"--out", &out],
        &["--shard with --backend ray"],
    );
    refused(&[&s, &"--address", &"127.0.0.1:1", &"--out", &out], &["--backend ray"]);
    refused(&[&s, &"--max-retries", &"5", &"--out", &out], &["--backend ray"]);
    refused(
        &[&s, &"--backend", &"ray", &"--batch", &"0", &"--out", &out],
        &["--batch 0"],
    );
    assert!(!out.exists(), "nothing written for a refused sweep");
    // The Ray backend without a Python that has goalrl and Ray says how to get one.
    let mut c = goalrl();
    c.args(["sweep"]).arg(&s).args(["--backend", "ray", "--out"]).arg(&out);
    c.env("GOALRL_PYTHON", d.join("no-such-python"));
    let r = bounded(c, LIMIT);
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
    assert!(
        r.stderr().contains("GOALRL_PYTHON") && r.stderr().contains("pip install"),
        "{}",
        r.stderr()
    );
    // A Python that starts but has no goalrl (a system python3 outside the venv) is refused
    // before anything is written, naming it, what it lacks and the venv.
    if let Ok(py) = which("python3") {
        let mut c = goalrl();
        c.args(["sweep"]).arg(&s).args(["--backend", "ray", "--out"]).arg(&out);
        c.env("GOALRL_PYTHON", &py)
            .env("PYTHONPATH", d.join("empty"))
            .env("PYTHONNOUSERSITE", "1");
        let r = bounded(c, LIMIT);
        assert_eq!(r.code(), Some(2), "{}", r.stderr());
        let e = r.stderr();
        assert!(
            e.contains("cannot import goalrl")
                && e.contains("No module named")
                && e.contains("GOALRL_PYTHON=")
                && e.contains("virtual environment"),
            "{e}"
        );
        assert!(!out.exists(), "nothing written when the Python lacks the package");
    }
    // A shard folder of another sweep is not reused.
    let shard = d.join("shard");
    ok(&[&s, &"--shard", &"1/2", &"--out", &shard]);
    let other = spec(&d, &SWEEP.replace("seed = [1, 2, 3]", "seed = [4]"));
    refused(
        &[&other, &"--shard", &"1/2", &"--out", &shard],
        &["holds shard 1/2 of sweep `ag`", "--force"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_sweep_that_keeps_its_figures_draws_them_and_shards_its_long_runs() {
    let d = fresh("sweep-figures");
    let s = spec(
        &d,
        "id = \"fig\"\nbase = \"table1-maintenance\"\nfigures = true\n[set]\nonly = [\"G1\", \"G3\"]\n\
         [[set.figure]]\nid = \"long\"\nkind = \"trajectory\"\nrow = \"G1\"\nsteps = 3000\n\
         [[set.figure]]\nid = \"map\"\nkind = \"opportunity\"\nrow = \"G3\"\n[grid]\nlearner.gamma = [0.9, 0.95]\n",
    );
    let whole = d.join("whole");
    ok(&[&s, &"--quick", &"--out", &whole]);
    let r: serde_json::Value = serde_json::from_str(&read(whole.join("results.json"))).unwrap();
    let figs = r["experiments"][1]["figures"].as_array().unwrap();
    let kinds: Vec<&str> = figs.iter().map(|f| f["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["trajectory", "opportunity", "curve"], "{figs:?}");
    for f in figs {
        let svg = whole.join(f["svg"].as_str().unwrap());
        assert!(svg.is_file(), "{}", svg.display());
    }
    let (a, b) = (d.join("a"), d.join("b"));
    ok(&[&s, &"--quick", &"--shard", &"1/2", &"--out", &a]);
    ok(&[&s, &"--quick", &"--shard", &"2/2", &"--out", &b]);
    let merged = d.join("merged");
    ok(&[&"merge", &a, &b, &"--out", &merged]);
    assert_eq!(read(merged.join("results.json")), read(whole.join("results.json")));
    let f = figs[0]["svg"].as_str().unwrap();
    assert_eq!(read(merged.join(f)), read(whole.join(f)), "the same drawing");
    let _ = std::fs::remove_dir_all(&d);
}
