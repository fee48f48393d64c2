//! The binary end to end: outputs exist and are deterministic, bad input fails clearly.

use std::process::Command;

fn goalrl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_goalrl"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("goalrl-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn sim_writes_the_same_csv_for_the_same_seed() {
    let (a, b, c) = (tmp("a.csv"), tmp("b.csv"), tmp("c.csv"));
    for (out, seed) in [(&a, "5"), (&b, "5"), (&c, "6")] {
        let st = goalrl()
            .args([
                "sim",
                "--arena",
                "obstacles",
                "--steps",
                "2000",
                "--seed",
                seed,
                "--out",
            ])
            .arg(out)
            .status()
            .unwrap();
        assert!(st.success());
    }
    let (ta, tb, tc) = (
        std::fs::read(&a).unwrap(),
        std::fs::read(&b).unwrap(),
        std::fs::read(&c).unwrap(),
    );
    assert_eq!(ta, tb);
    assert_ne!(ta, tc);
    let text = String::from_utf8(ta).unwrap();
    assert_eq!(text.lines().count(), 2002);
    assert!(
        text.starts_with("t_s,x_m,y_m,theta_rad,wL_rad_per_s,wR_rad_per_s,ps0"),
        "units in the header"
    );
}

#[test]
fn sim_and_arena_draw_write_png_when_asked_for_png() {
    let (walk, arena) = (tmp("walk.png"), tmp("arena.png"));
    let o = goalrl()
        .args(["sim", "--arena", "maze", "--steps", "500", "--draw"])
        .arg(&walk)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(goalrl()
        .args(["arena", "draw", "small-25cm", "--out"])
        .arg(&arena)
        .status()
        .unwrap()
        .success());
    for f in [&walk, &arena] {
        let bytes = std::fs::read(f).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{} is a PNG", f.display());
    }
    // `sim` needs somewhere to write.
    let o = goalrl().args(["sim", "--steps", "10"]).output().unwrap();
    assert!(!o.status.success());
}

#[test]
fn misspelt_names_get_a_suggestion() {
    for (args, want) in [
        (
            vec!["arena", "draw", "obstacle", "--out", "x.svg"],
            "did you mean `obstacles`?",
        ),
        (vec!["goals", "show", "paper-tabel1"], "did you mean `paper-table1`?"),
        (vec!["run", "table2-aproach"], "did you mean `table2-approach`?"),
        (
            vec!["sim", "--arena", "open5m", "--out", "x.csv"],
            "did you mean `open-5m`?",
        ),
    ] {
        let o = goalrl().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn goals_list_names_the_built_in_catalogs() {
    let o = goalrl().args(["goals", "list"]).output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for name in ["paper-table1", "paper-table4", "section5-goals", "section5-events"] {
        assert!(text.contains(name), "{text}");
    }
    assert!(text.lines().next().unwrap().starts_with("name"), "{text}");
}

#[test]
fn goals_show_and_match_print_the_same_kind_of_table() {
    let show = goalrl().args(["goals", "show", "paper-table1"]).output().unwrap();
    let matched = goalrl()
        .args(["goals", "match", "paper-table1", "paper-table1"])
        .output()
        .unwrap();
    assert!(show.status.success() && matched.status.success());
    let (show, matched) = (
        String::from_utf8_lossy(&show.stdout),
        String::from_utf8_lossy(&matched.stdout),
    );
    // Aligned text columns, no markdown pipes, one line per goal after the header.
    for t in [&show, &matched] {
        assert!(!t.contains('|'), "{t}");
        assert_eq!(t.lines().filter(|l| l.starts_with("G")).count(), 12, "{t}");
    }
    // A catalog matches itself at distance 0.
    let g1 = matched.lines().find(|l| l.starts_with("G1 ")).unwrap();
    assert!(g1.contains(" G1 ") && g1.contains("0.00"), "{g1}");
}

#[test]
fn every_option_and_argument_has_help() {
    for cmd in [
        vec!["sim"],
        vec!["run"],
        vec!["reproduce"],
        vec!["arena", "draw"],
        vec!["goals", "generate"],
        vec!["goals", "show"],
        vec!["goals", "match"],
        vec!["bench", "sim"],
        vec!["bench", "learn"],
    ] {
        let o = goalrl().args(&cmd).arg("--help").output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        let mut section = "";
        let lines: Vec<&str> = text.lines().collect();
        let is_entry = |line: &str| {
            let l = line.trim_start();
            line.starts_with("  ") && (l.starts_with('-') || l.starts_with('<') || l.starts_with('['))
        };
        for (i, line) in lines.iter().enumerate() {
            if line.ends_with(':') && !line.starts_with(' ') {
                section = line;
                continue;
            }
            if is_entry(line) && (section == "Options:" || section == "Arguments:") {
                // `--flag <VALUE>  Help text`, or the help on the next, deeper-indented line.
                let l = line.trim_start();
                let same_line = l.split("  ").filter(|p| !p.trim().is_empty()).count() >= 2;
                let indent = |t: &str| t.len() - t.trim_start().len();
                let next_line = lines
                    .get(i + 1)
                    .is_some_and(|n| !n.trim().is_empty() && !is_entry(n) && indent(n) > indent(line));
                assert!(same_line || next_line, "{cmd:?}: `{line}` has no help:\n{text}");
            }
        }
    }
    let o = goalrl().args(["arena", "--help"]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("check"), "only commands that exist: {text}");
}

#[test]
fn arena_draw_writes_an_svg_with_the_rays() {
    let out = tmp("maze.svg");
    assert!(goalrl()
        .args(["arena", "draw", "maze", "--out"])
        .arg(&out)
        .status()
        .unwrap()
        .success());
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("ps7") && svg.trim_end().ends_with("</svg>"));
}

#[test]
fn a_malformed_arena_file_is_refused_naming_file_field_and_fix() {
    let f = tmp("bad-arena.toml");
    std::fs::write(&f, "name = 'bad'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[cylinder]]\ncenter = [0.5, 0.5]\nradius = nan\n[start]\nx = 0.2\ny = 0.2\n").unwrap();
    let out = goalrl()
        .args(["arena", "draw"])
        .arg(&f)
        .args(["--out"])
        .arg(tmp("never.svg"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad-arena.toml") && err.contains("cylinder[0].radius") && err.contains("fix"),
        "{err}"
    );
    assert!(!tmp("never.svg").exists());
    let out = goalrl()
        .args(["sim", "--arena", "moon", "--out"])
        .arg(tmp("x.csv"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown arena `moon`"));
}

#[test]
fn bench_prints_one_json_object() {
    let out = goalrl()
        .args(["bench", "sim", "--arena", "open-5m", "--steps", "10000"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["arena"], "open-5m");
    assert!(v["steps_per_s"].as_f64().unwrap() > 0.0);
    let out = goalrl()
        .args(["bench", "learn", "--steps", "2000", "--trials", "2"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["real_steps_per_s"].as_f64().unwrap() > 0.0 && v["q_updates_per_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn generated_goals_include_the_kinds_the_paper_found() {
    // open-5m, default motor model, 300,000 random steps, vigilance 0.93 for states and 0.85 for
    // events (docs/REPRODUCTION.md).
    let out = tmp("gen");
    let o = goalrl()
        .args([
            "goals",
            "generate",
            "--arena",
            "open-5m",
            "--steps",
            "300000",
            "--vigilance",
            "0.93",
            "--event-vigilance",
            "0.85",
            "--seed",
            "1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let show = |f: &str| {
        let o = goalrl().args(["goals", "show"]).arg(out.join(f)).output().unwrap();
        assert!(o.status.success());
        String::from_utf8(o.stdout).unwrap()
    };
    let states = show("maintenance.toml");
    let valid: Vec<&str> = states.lines().filter(|l| l.contains(" yes ")).collect();
    let has = |w: &str| valid.iter().any(|l| l.contains(w));
    for speed in ["low", "moderate", "high"] {
        assert!(
            has(&format!("move forward at {speed} speed")),
            "forward {speed}:\n{states}"
        );
        assert!(
            has(&format!("move backward at {speed} speed")),
            "backward {speed}:\n{states}"
        );
    }
    assert!(has("stopped with an obstacle"), "stopped by a wall:\n{states}");
    // Screening flags something, with a reason, and the catalogs carry their provenance.
    assert!(states.contains("no: cluster of"), "{states}");
    let events = show("achievement.toml");
    let valid_events: Vec<&str> = events.lines().filter(|l| l.contains(" yes ")).collect();
    for kind in [
        "no change",
        "detect an obstacle",
        "lose the obstacle",
        "turn left",
        "turn right",
    ] {
        assert!(valid_events.iter().any(|l| l.contains(kind)), "{kind}:\n{events}");
    }
    let text = std::fs::read_to_string(out.join("maintenance.toml")).unwrap();
    assert!(text.contains("vigilance = 0.93") && text.contains("event_vigilance = 0.85"));
    assert!(text.contains("steps = 300000") && text.contains("cluster_size"));
    // A generated catalog is a catalog: an experiment can use it.
    assert!(goalrl()
        .args(["goals", "show", "paper-table1"])
        .status()
        .unwrap()
        .success());
}

/// A rule whose goal its own condition rules out is refused by `goalrl run` before any work,
/// with the rule's index, the attribute that blocks it and the fix (the built-in `forward`
/// leaves the sensors free; a goal that fixes them cannot be maintained behind an obstacle).
#[test]
fn run_refuses_a_rule_that_can_never_reward() {
    let dir = tmp("bad-rule");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("goals.toml"),
        "name = 'clear'\nkind = 'state'\nspace = 'section5'\n\
         [[goal]]\nid = 'forward-clear'\nvalues = [1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("rules.toml"),
        "name = 'bad'\nspace = 'section5'\ngoals = ['goals.toml']\n\
         [[rule]]\nwhen = 'sRL == 1 or sRR == 1'\ntype = 'maintenance'\ngoal = 'forward-clear'\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("exp.toml"),
        "id = 'bad-rule'\nspace = 'section5'\nactions = 'section5'\ntrials = 1\nsteps = 100\n\
         [[row]]\nname = 'r'\narena = 'obstacles'\nrules = 'rules.toml'\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = goalrl()
        .arg("run")
        .arg(dir.join("exp.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("rule[0]") && err.contains("cannot be rewarded"), "{err}");
    assert!(err.contains("`sRL`") || err.contains("`sRR`"), "{err}");
    assert!(err.contains("free = ["), "{err}");
    assert!(!out.join("journal.jsonl").exists(), "nothing was run");
}

/// `goals show` marks the attributes a goal leaves free with `*`, so that "move forward"
/// does not read as "move forward with nothing sensed".
#[test]
fn goals_show_marks_free_attributes() {
    let o = goalrl().args(["goals", "show", "section5-goals"]).output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("(1, 1, *, *, *, *, *, *, *, *, *)"), "{text}");
    assert!(text.contains("(1, 1, *, *, *, *, *, *, 1, 1, 1)"), "{text}");
    let o = goalrl().args(["goals", "show", "paper-table1"]).output().unwrap();
    assert!(
        !String::from_utf8_lossy(&o.stdout).contains('*'),
        "the paper's goals constrain everything"
    );
}
