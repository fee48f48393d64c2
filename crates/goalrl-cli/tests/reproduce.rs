//! The reproduction end to end: golden files, thread-count independence, resume after an
//! interruption, and bad input refused before any work.
//!
//! The golden files hold the quick run's numbers: `results.json` without its prose, and the
//! tables. Regenerate them after an intended change of results with
//! `GOALRL_BLESS=1 cargo test -p goalrl-cli --test reproduce`, and say why in the commit.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn goalrl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_goalrl"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("goalrl-repro-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn quick(out: &Path, threads: &str) -> Output {
    let o = goalrl()
        .args(["reproduce", "--quick", "--threads", threads, "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `goalrl run FILE --out OUT`, which must succeed; returns its `results.json`.
fn run_file(file: &Path, out: &Path) -> serde_json::Value {
    let o = goalrl().arg("run").arg(file).arg("--out").arg(out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    read_json(&out.join("results.json"))
}

fn golden() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/quick")
}

/// The files compared exactly between runs: everything deterministic (not timing.json, not the
/// PNGs, whose glyphs come from the machine's fonts).
fn deterministic_files(out: &Path) -> Vec<PathBuf> {
    let mut v = vec![PathBuf::from("results.json"), PathBuf::from("report.md")];
    v.extend(tables(out));
    v
}

fn tables(out: &Path) -> Vec<PathBuf> {
    let mut t: Vec<PathBuf> = std::fs::read_dir(out.join("tables"))
        .unwrap()
        .map(|e| PathBuf::from("tables").join(e.unwrap().file_name()))
        .collect();
    t.sort();
    t
}

/// The golden form of a file: `results.json` without the experiment files' prose (`discussion`,
/// `paper_note`, `explain`), which is edited as the analysis is, so that the golden files hold
/// numbers only; the tables as they are.
fn golden_form(out: &Path, f: &Path) -> String {
    let text = std::fs::read_to_string(out.join(f)).unwrap();
    if f != Path::new("results.json") {
        return text;
    }
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for e in v["experiments"].as_array_mut().unwrap() {
        let e = e.as_object_mut().unwrap();
        e.remove("discussion");
        e.remove("paper_note");
        for g in e["goals"].as_array_mut().unwrap() {
            g.as_object_mut().unwrap().remove("explain");
        }
    }
    serde_json::to_string_pretty(&v).unwrap() + "\n"
}

fn golden_files(out: &Path) -> Vec<PathBuf> {
    let mut v = vec![PathBuf::from("results.json")];
    v.extend(tables(out));
    v
}

#[test]
fn the_quick_reproduction_matches_the_golden_files_and_does_not_depend_on_threads() {
    let (a, b) = (dir("t1"), dir("t2"));
    quick(&a, "1");
    let o = quick(&b, "2");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("table1-maintenance") && err.contains("report.html"),
        "{err}"
    );
    for f in deterministic_files(&a) {
        let (x, y) = (std::fs::read(a.join(&f)).unwrap(), std::fs::read(b.join(&f)).unwrap());
        assert!(x == y, "{} differs between --threads 1 and --threads 2", f.display());
    }
    // Every figure exists as SVG and PNG, and the HTML report is self-contained.
    for id in [
        "fig2a",
        "fig2c",
        "fig3b",
        "fig4c",
        "fig5c",
        "fig7",
        "fig8a",
        "fig8b",
        "curves-table4-achievement",
    ] {
        let svg = std::fs::read_to_string(b.join("figures").join(format!("{id}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{id}");
        let png = std::fs::read(b.join("figures").join(format!("{id}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{id}");
    }
    let html = std::fs::read_to_string(b.join("report.html")).unwrap();
    assert!(
        html.contains("<svg") && !html.contains("src=\"figures/"),
        "figures are inlined"
    );

    let g = golden();
    if std::env::var_os("GOALRL_BLESS").is_some() {
        let _ = std::fs::remove_file(g.join("report.md"));
        for f in golden_files(&b) {
            let to = g.join(&f);
            std::fs::create_dir_all(to.parent().unwrap()).unwrap();
            std::fs::write(to, golden_form(&b, &f)).unwrap();
        }
        return;
    }
    for f in golden_files(&b) {
        let want = std::fs::read_to_string(g.join(&f))
            .unwrap_or_else(|_| panic!("golden file {} is missing; bless with GOALRL_BLESS=1", f.display()));
        let got = golden_form(&b, &f);
        assert!(
            want == got,
            "{} differs from the golden file (runs are deterministic: a change of results must be deliberate; \
             bless with GOALRL_BLESS=1 and explain it)",
            f.display()
        );
    }
}

#[test]
fn an_interrupted_run_resumes_to_the_same_results() {
    let (full, cut) = (dir("full"), dir("cut"));
    quick(&full, "2");
    // Simulate an interruption: keep the first third of the journal and half of the next line.
    let journal = std::fs::read_to_string(full.join("journal.jsonl")).unwrap();
    let lines: Vec<&str> = journal.lines().collect();
    let keep = lines.len() / 3;
    std::fs::create_dir_all(&cut).unwrap();
    let mut text: String = lines[..keep].iter().map(|l| format!("{l}\n")).collect();
    text.push_str(&lines[keep][..lines[keep].len() / 2]);
    std::fs::write(cut.join("journal.jsonl"), text).unwrap();
    quick(&cut, "2");
    let timing = read_json(&cut.join("timing.json"));
    assert_eq!(timing["resumed_trials"].as_u64().unwrap(), keep as u64);
    for f in deterministic_files(&full) {
        assert!(
            std::fs::read(full.join(&f)).unwrap() == std::fs::read(cut.join(&f)).unwrap(),
            "{} differs after resuming",
            f.display()
        );
    }
    // Running again with everything journaled redoes nothing.
    quick(&cut, "1");
    let timing = read_json(&cut.join("timing.json"));
    assert_eq!(timing["resumed_trials"], timing["trials"]);
}

/// Writes `files` into a fresh directory and runs `goalrl run` on the first; returns stderr.
fn run_bad(name: &str, files: &[(&str, &str)]) -> String {
    let d = dir(name);
    std::fs::create_dir_all(&d).unwrap();
    for (f, text) in files {
        std::fs::write(d.join(f), text).unwrap();
    }
    let out = d.join("out");
    let o = goalrl()
        .args(["run", "--quick", "--out"])
        .arg(&out)
        .arg(d.join(files[0].0))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "bad input exits with 2");
    assert!(!out.exists(), "nothing is written before the input is valid");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const GOOD: &str = "id = \"mine\"\narena = \"open-5m\"\ngoals = \"paper-table1\"\nreward = \"maintenance\"\n";

#[test]
fn bad_input_is_refused_with_the_file_the_field_and_the_fix() {
    let e = run_bad("malformed", &[("exp.toml", "id = \"mine\"\narena = [open\n")]);
    assert!(e.contains("exp.toml") && e.contains("line 2"), "{e}");

    let cat = "name = \"c\"\nkind = \"state\"\nspace = \"section4\"\n[[goal]]\nid = \"X\"\nvalues = [1, 2, 3]\n";
    let exp = "id = \"mine\"\narena = \"open-5m\"\ngoals = \"cat.toml\"\nreward = \"maintenance\"\n";
    let e = run_bad("length", &[("exp.toml", exp), ("cat.toml", cat)]);
    assert!(
        e.contains("exp.toml") && e.contains("cat.toml") && e.contains("goal[0] (X).values") && e.contains("exactly 9"),
        "{e}"
    );

    let e = run_bad(
        "phi",
        &[("exp.toml", &format!("{GOOD}[reward_params]\nsigma = 1.0\nphi = 1.0\n"))],
    );
    assert!(
        e.contains("exp.toml") && e.contains("reward.phi") && e.contains("phi < sigma"),
        "{e}"
    );

    let e = run_bad("preset", &[("exp.toml", &GOOD.replace("open-5m", "open-6m"))]);
    assert!(
        e.contains("exp.toml") && e.contains("`arena`") && e.contains("open-6m") && e.contains("preset"),
        "{e}"
    );

    let e = run_bad("nan", &[("exp.toml", &format!("{GOOD}[reward_params]\nrho = nan\n"))]);
    assert!(
        e.contains("exp.toml") && e.contains("reward.rho") && e.contains("finite"),
        "{e}"
    );

    let e = run_bad("goal", &[("exp.toml", &format!("{GOOD}only = [\"G13\"]\n"))]);
    assert!(e.contains("only[0]") && e.contains("G13") && e.contains("G12"), "{e}");

    let e = run_bad("kind", &[("exp.toml", &GOOD.replace("maintenance", "achievement"))]);
    assert!(e.contains("reward") && e.contains("paper-table4"), "{e}");

    let d = dir("missing");
    let o = goalrl()
        .args(["run", "no-such-experiment.toml", "--out"])
        .arg(d.join("out"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        e.contains("no-such-experiment.toml") && e.contains("table1-maintenance"),
        "{e}"
    );
}

#[test]
fn a_users_experiment_runs_with_relative_paths() {
    let d = dir("user");
    std::fs::create_dir_all(&d).unwrap();
    let cat = "name = \"c\"\nkind = \"state\"\nspace = \"section4\"\n[[goal]]\nid = \"fast\"\nvalues = [3, 3, 0, 0, 0, 0, 0, 0, 0]\n";
    std::fs::write(d.join("cat.toml"), cat).unwrap();
    let exp = "id = \"mine\"\narena = \"small-25cm\"\ngoals = \"cat.toml\"\nreward = \"approach\"\ntrials = 2\nsteps = 500\nmetrics = [\"M5\"]\n";
    std::fs::write(d.join("exp.toml"), exp).unwrap();
    let out = d.join("out");
    let r = run_file(&d.join("exp.toml"), &out);
    let g = &r["experiments"][0]["goals"][0];
    assert_eq!(g["goal"], "fast");
    assert_eq!(g["metrics"]["M5"]["values"].as_array().unwrap().len(), 2);
    assert!(out.join("tables/mine.csv").exists());
}

#[test]
fn an_experiment_can_extend_another_and_override_a_few_fields() {
    let d = dir("extends");
    std::fs::create_dir_all(&d).unwrap();
    let exp = "extends = \"small-arena\"\nid = \"small-fast\"\ntrials = 2\nsteps = 400\nfigure = []\n[robot.motor]\nmodel = { kind = \"instantaneous\" }\n";
    std::fs::write(d.join("exp.toml"), exp).unwrap();
    let out = d.join("out");
    let r = run_file(&d.join("exp.toml"), &out);
    let e = &r["experiments"][0];
    assert_eq!(e["id"], "small-fast");
    assert_eq!(e["arena"], "small-25cm", "inherited");
    assert_eq!(e["trials"], 2, "overridden");
    assert_eq!(e["goals"].as_array().unwrap().len(), 2, "G5 and G8 inherited");
    // A file that extends itself is refused.
    std::fs::write(d.join("loop.toml"), "extends = \"loop.toml\"\nid = \"x\"\n").unwrap();
    let o = goalrl()
        .arg("run")
        .arg(d.join("loop.toml"))
        .arg("--out")
        .arg(d.join("o2"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(2) && e.contains("extends") && e.contains("deep"),
        "{e}"
    );
}

#[test]
fn a_killed_run_leaves_a_consistent_directory_and_resumes() {
    // Killed (SIGKILL: no handler runs) at some point of a run; wherever that is, a second run
    // completes to the same results and leaves no temporary file.
    let (full, cut) = (dir("kill-full"), dir("kill-cut"));
    let run = |out: &Path| {
        goalrl()
            .args(["run", "small-arena", "--trials", "4", "--out"])
            .arg(out)
            .output()
            .unwrap()
    };
    assert!(run(&full).status.success());
    let mut child = goalrl()
        .args(["run", "small-arena", "--trials", "4", "--out"])
        .arg(&cut)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(120));
    let _ = child.kill();
    let _ = child.wait();
    let o = run(&cut);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for e in std::fs::read_dir(&cut).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp"), "a temporary file is left: {name}");
    }
    assert!(std::fs::read(full.join("results.json")).unwrap() == std::fs::read(cut.join("results.json")).unwrap());
}
