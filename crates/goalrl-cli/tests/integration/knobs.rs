//! The sensitivity runs' knobs (docs/REPRODUCTION.md, "Hypotheses tested"), end to end:
//! `chain_trials` decides where a trial starts, as `goalrl replay` shows it, and
//! `[action_speeds]` is checked at load with the file, the field and the fix.

use std::path::Path;

use crate::common::{fresh, goalrl, MINI};

/// The robot's position after step 1 and after the last step of a replayed trial.
fn first_and_last(file: &Path, trial: &str, random: bool, out: &Path) -> ([f64; 2], [f64; 2]) {
    let mut c = goalrl();
    c.arg("replay")
        .arg(file)
        .args(["--row", "G1", "--trial", trial, "--every", "1"]);
    if random {
        c.arg("--random");
    }
    let o = c.arg("--out").arg(out).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let rec: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
    let frames = rec["frames"].as_array().unwrap();
    let at = |f: &serde_json::Value| [f["x"].as_f64().unwrap(), f["y"].as_f64().unwrap()];
    (at(&frames[0]), at(frames.last().unwrap()))
}

fn apart(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

#[test]
fn a_chained_trial_starts_where_the_last_ended_an_unchained_one_at_the_start_pose() {
    let d = fresh("knobs-chain");
    let mini = MINI
        .replace("trials = 1", "trials = 2")
        .replace("steps = 100", "steps = 300");
    let chained = d.join("chained.toml");
    std::fs::write(&chained, &mini).unwrap();
    let unchained = d.join("unchained.toml");
    std::fs::write(&unchained, format!("{mini}chain_trials = false\n")).unwrap();
    // small-25cm's start pose; one step moves the robot at most 0.004 m.
    let start = [0.125, 0.125];
    for random in [false, true] {
        let (_, end1) = first_and_last(&chained, "1", random, &d.join("c1.json"));
        assert!(apart(end1, start) > 0.02, "trial 1 moved away: {end1:?}");
        let (first2, _) = first_and_last(&chained, "2", random, &d.join("c2.json"));
        assert!(apart(first2, end1) < 0.01, "chained: {first2:?} after {end1:?}");
        let (first2, _) = first_and_last(&unchained, "2", random, &d.join("u2.json"));
        assert!(apart(first2, start) < 0.01, "unchained: {first2:?}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn action_speeds_of_the_wrong_kind_are_refused_before_any_work() {
    let d = fresh("knobs-speeds");
    let bad = d.join("bad.toml");
    std::fs::write(&bad, format!("{MINI}[action_speeds]\nforward = 1.0\n")).unwrap();
    let o = goalrl()
        .arg("run")
        .arg(&bad)
        .arg("--out")
        .arg(d.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for w in ["bad.toml", "action_speeds.forward", "section4", "fix:"] {
        assert!(err.contains(w), "`{w}` not in: {err}");
    }
    assert!(!d.join("out").exists(), "nothing is written");
    // Section 4's own speed runs.
    let good = d.join("good.toml");
    std::fs::write(&good, format!("{MINI}[action_speeds]\ndelta = 0.7853981633974483\n")).unwrap();
    let o = goalrl()
        .arg("run")
        .arg(&good)
        .arg("--out")
        .arg(d.join("ok"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&d);
}
