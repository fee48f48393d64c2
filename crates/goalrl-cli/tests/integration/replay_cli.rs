//! `goalrl replay`: the trial replayed is the run's (checked against the golden quick
//! `results.json`, learner and baseline, first and second trial), each format is written and
//! the same bytes every time, and bad flags are refused before any work with the fix.

use std::path::{Path, PathBuf};

use crate::common::{fresh, goalrl};

fn golden() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/quick/results.json")
}

/// Runs `goalrl replay` with `args`: (exit code, stderr).
fn replay(args: &[&str], out: &Path) -> (Option<i32>, String) {
    let o = goalrl()
        .arg("replay")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
}

#[test]
fn the_replayed_trial_is_the_runs_own() {
    let dir = fresh("replay-check");
    let golden = golden();
    let check = golden.to_str().unwrap();
    for extra in [&[][..], &["--trial", "2"], &["--random"], &["--random", "--trial", "2"]] {
        let mut args = vec!["table1-maintenance", "--row", "G3", "--quick", "--check", check];
        args.extend_from_slice(extra);
        let (code, err) = replay(&args, &dir.join("g3.json"));
        assert_eq!(code, Some(0), "{extra:?}: {err}");
        assert!(err.contains("checked: M1-M7 of table1-maintenance G3"), "{err}");
    }
    // The recording's metrics are the golden file's, trial by trial.
    let results: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&golden).unwrap()).unwrap();
    let row = results["experiments"][0]["goals"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["goal"] == "G3")
        .unwrap()
        .clone();
    let rec: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("g3.json")).unwrap()).unwrap();
    assert_eq!(
        rec["metrics"]["m2"], row["baseline"]["M2"]["values"][1],
        "the last run: --random --trial 2"
    );
    assert_eq!(rec["frames"].as_array().unwrap().len(), 2_000);
    // Another budget is another trial: the check refuses it.
    let (code, err) = replay(
        &["table1-maintenance", "--row", "G3", "--steps", "1000", "--check", check],
        &dir.join("x.svg"),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("ran 2000 steps a trial, the replay 1000"), "{err}");
    assert!(!dir.join("x.svg").exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn each_format_is_written_and_the_same_bytes_every_time() {
    let dir = fresh("replay-formats");
    let args = [
        "table5-compound",
        "--row",
        "track-following",
        "--quick",
        "--last",
        "600",
        "--every",
        "2",
    ];
    for ext in ["html", "svg", "json"] {
        let (a, b) = (dir.join(format!("a.{ext}")), dir.join(format!("b.{ext}")));
        for out in [&a, &b] {
            let (code, err) = replay(&args, out);
            assert_eq!(code, Some(0), "{err}");
            assert!(err.contains("300 frames of 2,000 steps"), "{err}");
        }
        let text = std::fs::read_to_string(&a).unwrap();
        assert_eq!(text, std::fs::read_to_string(&b).unwrap(), "{ext}");
        match ext {
            "html" => assert!(text.starts_with("<!DOCTYPE html>") && text.contains(r#"id="replay-slider""#)),
            "svg" => assert!(text.starts_with("<svg") && text.contains("<animateTransform")),
            _ => assert!(text.contains(r#""step":1402"#) && text.contains(r#""ground":"#)),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_flags_are_refused_with_the_fix() {
    let dir = fresh("replay-bad");
    let out = dir.join("r.svg");
    for (args, want) in [
        (
            &["table1-maintenance", "--row", "G99"][..],
            "--row G99: experiment `table1-maintenance` has no such row (did you mean `G9`?); fix: give one of \
             its rows: `G1`, `G2`",
        ),
        (&["table1-maintenance", "--row", "g1"], "(did you mean `G1`?)"),
        (
            &["table1-maintenance", "--row", "G1", "--quick", "--trial", "3"],
            "--trial 3: `table1-maintenance` runs 2 trials",
        ),
        (
            &["table1-maintenance", "--row", "G1", "--trial", "0"],
            "--trial 0: not a trial; fix:",
        ),
        (
            &["table1-maintenance", "--row", "G1", "--trial", "long"],
            "--trial long: row `G1` of `table1-maintenance` has no long run",
        ),
        (
            &["table1-maintenance", "--row", "G1", "--frames", "0"],
            "--frames 0: must be from 1 to",
        ),
        (
            &["table1-maintenance", "--row", "G1", "--last", "0"],
            "--last 0: keeps no step",
        ),
        (
            &["table1-maintanence", "--row", "G1"],
            "did you mean `table1-maintenance`?",
        ),
    ] {
        let (code, err) = replay(args, &out);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let (code, err) = replay(&["table1-maintenance", "--row", "G1"], &dir.join("r.png"));
    assert_eq!(code, Some(2));
    assert!(
        err.contains("--out") && err.contains(".svg") && err.contains(".html"),
        "{err}"
    );
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none(), "nothing written");
    // Every flag has help.
    let help = goalrl().args(["replay", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    for flag in [
        "--row", "--trial", "--random", "--quick", "--last", "--every", "--frames", "--check", "--out",
    ] {
        let line = help
            .lines()
            .find(|l| l.trim_start().starts_with(flag))
            .unwrap_or_else(|| panic!("{flag}"));
        assert!(line.trim().len() > flag.len() + 8, "{line}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
