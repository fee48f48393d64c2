//! `goalrl rules generate` and `goalrl goals relate` end to end: the committed generated rule
//! sets of `experiments/extensions/rules/` are what their recorded command lines write.

use std::path::{Path, PathBuf};
use std::process::Command;

fn goalrl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_goalrl"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The arguments of the command line recorded in a generated rules file's first line.
fn recorded_args(text: &str) -> Vec<String> {
    let line = text.lines().next().unwrap();
    let cmd = line
        .split('`')
        .nth(1)
        .unwrap_or_else(|| panic!("no command line in `{line}`"));
    let rest = cmd.strip_prefix("goalrl ").unwrap();
    // Split on spaces, keeping "quoted values" whole.
    let mut args = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    for c in rest.chars() {
        match c {
            '"' => quoted = !quoted,
            ' ' if !quoted => {
                if !cur.is_empty() {
                    args.push(std::mem::take(&mut cur));
                }
            }
            _ => cur.push(c),
        }
    }
    if !cur.is_empty() {
        args.push(cur);
    }
    args
}

#[test]
fn the_committed_generated_rules_are_what_their_command_lines_write() {
    let dir = root().join("experiments/extensions/rules");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_str().unwrap();
            n.ends_with(".toml") && !n.ends_with("-states.toml") && !n.ends_with("-events.toml")
        })
        .collect();
    files.sort();
    assert!(files.len() >= 3, "{files:?}");
    let tmp = std::env::temp_dir().join(format!("goalrl-rules-regen-{}", std::process::id()));
    // Each file in a scratch folder of its own, with the recorded (relative) --out, so the header
    // is the same; as many commands at once as there are cores (each takes under half a second).
    let jobs: Vec<(&PathBuf, Vec<String>, PathBuf, PathBuf)> = files
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let text = std::fs::read_to_string(f).unwrap();
            let args = recorded_args(&text);
            let out = PathBuf::from(&args[args.iter().position(|a| a == "--out").unwrap() + 1]);
            assert_eq!(out.file_name(), f.file_name());
            let scratch = tmp.join(i.to_string());
            std::fs::create_dir_all(&scratch).unwrap();
            let written = scratch.join(out.parent().unwrap());
            (f, args, scratch, written)
        })
        .collect();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    for chunk in jobs.chunks(cores) {
        let running: Vec<_> = chunk
            .iter()
            .map(|(_, args, scratch, _)| {
                goalrl()
                    .args(args)
                    .current_dir(scratch)
                    .stdout(std::process::Stdio::piped())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for ((f, args, _, written), child) in chunk.iter().zip(running) {
            let st = child.wait_with_output().unwrap();
            assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
            let stem = f.file_stem().unwrap().to_str().unwrap();
            for name in [
                format!("{stem}.toml"),
                format!("{stem}-states.toml"),
                format!("{stem}-events.toml"),
            ] {
                let committed = std::fs::read(dir.join(&name)).unwrap();
                let again = std::fs::read(written.join(&name)).unwrap();
                assert!(
                    committed == again,
                    "{name}: regenerating with `goalrl {}` gives other bytes",
                    args.join(" ")
                );
            }
        }
    }
    std::fs::remove_dir_all(&tmp).ok();
}

#[test]
fn relate_prints_every_pair_with_a_verdict() {
    let out = goalrl()
        .args([
            "goals",
            "relate",
            "section5-goals",
            "section5-events",
            "--experience",
            "maze",
            "--steps",
            "5000",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    // 2 state goals x 3 types + 2 event goals = 8 candidates, 28 pairs.
    assert!(text.starts_with("# 8 candidates, 28 pairs over 5000 steps"), "{text}");
    let rows: Vec<&str> = text.lines().skip(2).collect();
    assert_eq!(rows.len(), 28, "{text}");
    assert!(rows
        .iter()
        .all(|r| r.ends_with("complementary") || r.ends_with("conflicting") || r.ends_with("independent")));
}

#[test]
fn bad_flags_are_refused_before_any_work() {
    let out = goalrl()
        .args([
            "rules", "generate", "--arena", "maze", "--steps", "1000", "--out", "x.txt",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out x.txt"));
    let out = goalrl()
        .args([
            "goals",
            "relate",
            "section5-goals",
            "--experience",
            "maze",
            "--lift",
            "0.5",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("relate.lift"));
    let out = goalrl()
        .args(["rules", "generate", "--arena", "maze", "--steps", "10", "--out"])
        .arg(std::env::temp_dir().join(format!("goalrl-tiny-{}.toml", std::process::id())))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("--steps 10") && e.contains("no rule to write"), "{e}");
    let out = goalrl()
        .args(["rules", "generate", "--arena", "maz", "--out", "m.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean `maze`"));
}

#[test]
fn the_evaluation_runs_with_one_command_beside_the_hand_written_rules() {
    let file = root().join("experiments/extensions/generated-rules.toml");
    let e = goalrl_repro::experiment::Experiment::load(file.to_str().unwrap()).unwrap();
    for arena in ["maze", "obstacles", "circular-track"] {
        for row in [
            "generated",
            "generated-free",
            "wall-following",
            "obstacle-avoidance",
            "track-following",
            "forward",
        ] {
            let name = format!("{arena}-{row}");
            let r = &e.rows[e.row_index(&name).unwrap_or_else(|| panic!("no row {name}"))];
            assert_eq!(r.arena, arena);
            assert!(r.behaviour.is_some(), "{name}");
        }
    }
    let seeds = goalrl_repro::experiment::Experiment::load(
        root()
            .join("experiments/extensions/generated-rules-seeds.toml")
            .to_str()
            .unwrap(),
    )
    .unwrap();
    assert_eq!(seeds.rows.len(), 9);
    let out = std::env::temp_dir().join(format!("goalrl-extensions-{}", std::process::id()));
    let st = goalrl()
        .args(["run", file.to_str().unwrap(), "--quick", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let table = std::fs::read_to_string(out.join("tables/generated-rules.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 18);
    assert!(out.join("figures/generated-rules/traj-maze-generated.svg").exists());
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn relate_reads_recorded_states_and_names_a_missing_column() {
    let dir = std::env::temp_dir().join(format!("goalrl-relate-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let head = "wR_dir,wL_dir,sL,sR,sFL,sFR,sRL,sRR,gL,gC,gR\n";
    // Forward for 30 steps, a left turn (wL_dir 1 -> 0), forward again: 60 rows.
    let mut csv = head.to_string();
    for t in 0..60 {
        let wl = if t == 30 { 0 } else { 1 };
        csv.push_str(&format!("1,{wl},0,0,0,0,0,0,0,0,0\n"));
    }
    std::fs::write(dir.join("walk.csv"), &csv).unwrap();
    let out = goalrl()
        .args(["goals", "relate", "section5-goals", "section5-events", "--experience"])
        .arg(dir.join("walk.csv"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("# 8 candidates, 28 pairs over 60 steps"), "{text}");
    // One left turn is achieved (the step into t = 30), and no right turn.
    let row = text.lines().find(|l| l.starts_with("achieve turn-left")).unwrap();
    assert!(row.split_whitespace().nth(4) == Some("1"), "{row}");
    std::fs::write(dir.join("bad.csv"), "wR_dir,wL_dir\n1,1\n").unwrap();
    let out = goalrl()
        .args(["goals", "relate", "section5-goals", "--experience"])
        .arg(dir.join("bad.csv"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no column `sL`"));
    std::fs::remove_dir_all(&dir).ok();
}
