//! `goalrl allgoal --quick`: the Section 6.2 comparison runs from its shipped config and writes
//! its report; a bad config is refused naming the file and the field, with nothing written.

use std::process::Command;

fn goalrl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_goalrl"))
}

const CONFIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../experiments/extensions/all-goal.toml"
);

#[test]
fn the_quick_comparison_writes_its_report() {
    let dir = std::env::temp_dir().join(format!("goalrl-allgoal-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = goalrl()
        .args(["allgoal", CONFIG, "--quick", "--threads", "2", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for s in [
        "paper",
        "round-robin-2000",
        "opportunity",
        "progress",
        "aG12",
        "figures/mastered.svg",
    ] {
        assert!(md.contains(s), "report.md lacks {s}");
    }
    for f in [
        "results.json",
        "report.html",
        "figures/competence.svg",
        "figures/pursuit.svg",
        "figures/mastered.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["goals"].as_array().unwrap().len(), 34);
    assert_eq!(json["total_steps"], 68_000);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_config_is_refused_before_any_work() {
    let dir = std::env::temp_dir().join(format!("goalrl-allgoal-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = dir.join("bad.toml");
    let text = std::fs::read_to_string(CONFIG)
        .unwrap()
        .replace("window = 4", "window = 3");
    std::fs::write(&cfg, text).unwrap();
    let out = goalrl()
        .arg("allgoal")
        .arg(&cfg)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("window") && err.contains("fix"),
        "{err}"
    );
    assert!(!dir.join("out").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
