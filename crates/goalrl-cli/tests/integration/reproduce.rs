//! The reproduction end to end: golden files, thread-count independence, resume after an
//! interruption, and bad input refused before any work.
//!
//! The golden files hold the quick run's numbers and file names: `results.json` without its
//! prose, and the tables. Regenerate them after an intended change of results with
//! `GOALRL_BLESS=1 cargo test --release -p goalrl-cli --test integration reproduce::`, and say
//! why in the commit; blessing rewrites the folder, and a golden file the run no longer writes
//! fails the test.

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

/// A file's bytes as far as they must not change between runs of one configuration: the
/// report's run details (command, date, wall time, machine) are cut out, everything else kept.
fn stable(dir: &Path, f: &Path) -> Vec<u8> {
    let bytes = std::fs::read(dir.join(f)).unwrap();
    let (from, to) = match f.to_str() {
        Some("report.md") => ("## Run details", "<a id=\"definitions\"></a>"),
        Some("report.html") => ("<h2 id=\"run\">", "<h2 id=\"definitions\">"),
        _ => return bytes,
    };
    let text = String::from_utf8(bytes).unwrap();
    let (start, end) = (
        text.find(from).expect("the report has run details"),
        text.find(to).expect("the report has definitions"),
    );
    assert!(
        text[start..end].contains("date"),
        "the run details are where they belong"
    );
    format!("{}{}", &text[..start], &text[end..]).into_bytes()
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
/// `paper_note`, `explain`, the figures' `caption`) and the claims' words (`quote`, `test`,
/// `reason`), which are edited as the analysis is, so that the golden files hold numbers and
/// names only (a claim's id, section, needs, numbers and verdict); the tables as they are.
fn golden_form(out: &Path, f: &Path) -> String {
    let text = std::fs::read_to_string(out.join(f)).unwrap();
    if f != Path::new("results.json") {
        return text;
    }
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for c in v.get_mut("claims").and_then(|c| c.as_array_mut()).into_iter().flatten() {
        let c = c.as_object_mut().unwrap();
        for k in ["quote", "test", "reason"] {
            c.remove(k);
        }
    }
    for e in v["experiments"].as_array_mut().unwrap() {
        let e = e.as_object_mut().unwrap();
        e.remove("discussion");
        e.remove("paper_note");
        for g in e["goals"].as_array_mut().unwrap() {
            g.as_object_mut().unwrap().remove("explain");
        }
        for f in e["figures"].as_array_mut().unwrap() {
            f.as_object_mut().unwrap().remove("caption");
        }
    }
    serde_json::to_string_pretty(&v).unwrap() + "\n"
}

/// Every table and figure file `results.json` names, sorted.
fn listed_files(r: &serde_json::Value) -> Vec<String> {
    let mut v = Vec::new();
    for e in r["experiments"].as_array().unwrap() {
        v.push(e["table"].as_str().unwrap().to_string());
        for f in e["figures"].as_array().unwrap() {
            v.push(f["svg"].as_str().unwrap().to_string());
            v.push(f["png"].as_str().unwrap().to_string());
        }
    }
    v.sort();
    v
}

/// Every file under `dir`, as `/`-separated paths starting with `rel`.
fn walk(dir: &Path, rel: &str, v: &mut Vec<String>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = format!("{rel}{}", e.file_name().to_string_lossy());
        if e.file_type().unwrap().is_dir() {
            walk(&e.path(), &format!("{name}/"), v);
        } else {
            v.push(name);
        }
    }
}

/// Every file under `tables/` and `figures/` of an output directory, as `/`-separated paths
/// relative to it, sorted.
fn written_files(out: &Path) -> Vec<String> {
    let mut v = Vec::new();
    for d in ["tables", "figures"] {
        walk(&out.join(d), &format!("{d}/"), &mut v);
    }
    v.sort();
    v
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
    // The run's details say how many threads, in the singular for one.
    for (d, says) in [(&a, ") on 1 thread\n"), (&b, ") on 2 threads\n")] {
        let report = std::fs::read_to_string(d.join("report.md")).unwrap();
        assert!(report.contains(says), "report.md does not say `{says}`");
    }
    for f in deterministic_files(&a) {
        let (x, y) = (stable(&a, &f), stable(&b, &f));
        assert!(x == y, "{} differs between --threads 1 and --threads 2", f.display());
    }
    // The paper's figures keep their numbers as file names, under their table's experiment.
    let r = read_json(&b.join("results.json"));
    let listed = listed_files(&r);
    for f in [
        "table1-maintenance/fig2a",
        "table1-maintenance/fig2c",
        "table1-maintenance/fig3b",
        "table1-maintenance/fig4c",
        "table4-achievement/fig5c",
        "table5-compound/fig7",
        "table5-compound/fig8a",
        "table5-compound/fig8b",
        "table4-achievement/curves",
    ] {
        assert!(
            listed.contains(&format!("figures/{f}.svg")),
            "{f} is not in results.json"
        );
    }
    // Every file results.json names exists (SVG, PNG, table), and no other figure or table.
    assert_eq!(
        listed,
        written_files(&b),
        "results.json lists exactly the files written"
    );
    for f in listed.iter().filter(|f| f.ends_with(".svg")) {
        let svg = std::fs::read_to_string(b.join(f)).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{f}");
        let png = std::fs::read(b.join(f.replace(".svg", ".png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{f}");
    }
    let html = std::fs::read_to_string(b.join("report.html")).unwrap();
    assert!(
        html.contains("<svg") && !html.contains("src=\"figures/"),
        "figures are inlined"
    );
    // Issue 25: the prose's numbers are this run's (a quick budget), not another budget's.
    assert!(
        html.matches("class=\"prose\"").count() > 20,
        "the report marks its prose"
    );
    let strangers = crate::prose::strangers(&html, &r);
    assert!(
        strangers.is_empty(),
        "numbers in the report's prose that are not in its results.json: {strangers:#?}"
    );

    opportunity_maps_agree_with_the_reward(&r, &std::fs::read_to_string(b.join("report.md")).unwrap());

    let g = golden();
    if std::env::var_os("GOALRL_BLESS").is_some() {
        // Start from nothing, so that the golden files of a table no longer written go away.
        let _ = std::fs::remove_dir_all(&g);
        for f in golden_files(&b) {
            let to = g.join(&f);
            std::fs::create_dir_all(to.parent().unwrap()).unwrap();
            std::fs::write(to, golden_form(&b, &f)).unwrap();
        }
        return;
    }
    // Both ways: every file the run writes has a golden file, and every file in the golden
    // folder (whatever its name or place) is one the run writes.
    let mut stored = Vec::new();
    walk(&g, "", &mut stored);
    stored.sort();
    let mut want: Vec<String> = golden_files(&b)
        .iter()
        .map(|f| f.to_string_lossy().replace('\\', "/"))
        .collect();
    want.sort();
    assert_eq!(
        stored, want,
        "the golden folder does not hold exactly the files the run writes; bless with GOALRL_BLESS=1"
    );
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

/// Issue 28: every opportunity figure compares its two maps in `results.json` and in its
/// caption, and the geometric map, which asks the reward's own distance, predicts every cell where
/// a maintenance goal was rewarded (the map it replaced, the goal's own θ bin and exact pattern,
/// predicted none of G5's at the paper's budget).
fn opportunity_maps_agree_with_the_reward(r: &serde_json::Value, report: &str) {
    let mut maps = 0;
    for e in r["experiments"].as_array().unwrap() {
        for f in e["figures"].as_array().unwrap() {
            let m = &f["maps"];
            if f["kind"] != "opportunity" {
                assert!(m.is_null(), "{f}");
                continue;
            }
            maps += 1;
            let n = |k: &str| m[k].as_u64().unwrap();
            assert!(n("both_cells") <= n("rewarded_cells").min(n("predicted_cells")), "{m}");
            assert!(n("predicted_cells") <= n("cells"), "{m}");
            assert_eq!(
                n("both_cells"),
                n("rewarded_cells"),
                "{} {}: a rewarded cell the map missed: {m}",
                e["id"],
                f["id"]
            );
            if n("rewarded_cells") > 0 {
                assert_eq!(m["rewarded_predicted_pct"].as_f64(), Some(100.0), "{m}");
                assert!(report.contains(&format!(
                    "Of the {} cell{} where σ was received, the geometry predicts 100.0%",
                    n("rewarded_cells"),
                    if n("rewarded_cells") == 1 { "" } else { "s" }
                )));
            } else {
                assert!(m.get("rewarded_predicted_pct").is_none(), "{m}");
            }
        }
    }
    assert_eq!(maps, 4, "fig2c, fig4c, fig4c-G8 and the small arena's");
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
            stable(&full, &f) == stable(&cut, &f),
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
fn a_users_experiment_gets_its_own_report() {
    let d = dir("user-report");
    std::fs::create_dir_all(&d).unwrap();
    let cat = "name = \"c\"\nkind = \"state\"\nspace = \"section4\"\n[[goal]]\nid = \"fast\"\nmeaning = \"drive fast\"\nvalues = [3, 3, 0, 0, 0, 0, 0, 0, 0]\n[[goal]]\nid = \"back\"\nvalues = [-3, -3, 0, 0, 0, 0, 0, 0, 0]\n";
    std::fs::write(d.join("cat.toml"), cat).unwrap();
    let exp = "id = \"mine\"\ntitle = \"My fast goal\"\narena = \"small-25cm\"\ngoals = \"cat.toml\"\nreward = \"maintenance\"\ntrials = 2\nsteps = 500\nmetrics = [\"M1\", \"M2\"]\n[explain]\nfast = \"Full speed hits a wall at once.\"\nback = \"Full speed hits a wall at once.\"\n[[figure]]\nid = \"walk\"\nkind = \"trajectory\"\nrow = \"fast\"\n";
    std::fs::write(d.join("exp.toml"), exp).unwrap();
    let out = d.join("out");
    run_file(&d.join("exp.toml"), &out);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.starts_with("# goalrl: My fast goal (mine)"), "{}", &md[..200]);
    assert!(!md.contains("reproduction of Dhakan"), "not the paper's report");
    let table = md.lines().find(|l| l.starts_with("| goal |")).unwrap();
    assert!(!table.contains("paper"), "no empty paper columns: {table}");
    assert!(table.contains("M1 (± sd)") && table.contains("| learned |"), "{table}");
    assert!(
        md.contains("Trajectory of the robot learning row fast."),
        "a default caption for a figure without one"
    );
    // A sentence two goals share is written once, for both.
    assert_eq!(md.matches("Full speed hits a wall at once.").count(), 1);
    assert!(
        md.contains("- **fast, back** — Full speed hits a wall at once."),
        "{md}"
    );
    for section in ["Contents:", "## Run details", "## Definitions: M1–M7 and Equations 4–7"] {
        assert!(md.contains(section), "{section}");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<title>goalrl: My fast goal (mine)</title>"));
}

#[test]
fn an_out_folder_of_another_run_is_refused_unless_forced() {
    let d = dir("force");
    let out = d.join("out");
    let run = |extra: &[&str]| {
        goalrl()
            .args(["run", "small-arena", "--steps", "300", "--out"])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(run(&["--trials", "2"]).status.success());
    // The same run again is fine (it resumes from the journal).
    assert!(run(&["--trials", "2"]).status.success());
    let o = run(&["--trials", "3"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("another run") && e.contains("--force") && e.contains("2 trials x 300 steps"),
        "{e}"
    );
    assert_eq!(
        read_json(&out.join("results.json"))["experiments"][0]["trials"],
        2,
        "untouched"
    );
    let o = run(&["--trials", "3", "--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read_json(&out.join("results.json"))["experiments"][0]["trials"], 3);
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

#[test]
fn two_experiments_extending_one_base_run_together_into_their_own_files() {
    // Both inherit table5-compound's fig7, fig8a and fig8b; each writes its own, under its id.
    let d = dir("together");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("a.toml"), "extends = \"table5-compound\"\nid = \"t5-a\"\n").unwrap();
    std::fs::write(
        d.join("b.toml"),
        "extends = \"table5-compound\"\nid = \"t5-b\"\nseed = 7\n",
    )
    .unwrap();
    let run = |threads: &str| {
        let out = d.join(format!("out-{threads}"));
        let o = goalrl()
            .args(["run", "--trials", "2", "--steps", "800", "--threads", threads, "--out"])
            .arg(&out)
            .arg(d.join("a.toml"))
            .arg(d.join("b.toml"))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let (one, two) = (run("1"), run("2"));

    let r = read_json(&one.join("results.json"));
    let exps = r["experiments"].as_array().unwrap();
    assert_eq!(exps.len(), 2);
    for (e, id) in exps.iter().zip(["t5-a", "t5-b"]) {
        assert_eq!(e["id"], id);
        assert_eq!(e["table"], format!("tables/{id}.csv"));
        let figs: Vec<(&str, &str)> = e["figures"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| (f["id"].as_str().unwrap(), f["svg"].as_str().unwrap()))
            .collect();
        let want: Vec<(&str, String)> = ["fig7", "fig8a", "fig8b", "curves"]
            .into_iter()
            .map(|f| (f, format!("figures/{id}/{f}.svg")))
            .collect();
        assert_eq!(
            figs,
            want.iter().map(|(f, p)| (*f, p.as_str())).collect::<Vec<_>>(),
            "{id}"
        );
        assert_eq!(e["figures"][0]["row"], "wall-following");
        assert!(e["figures"][3].get("row").is_none(), "the curves chart draws every row");
    }
    // Both sets exist, nothing else is written, and every file is the same whatever --threads.
    let files = listed_files(&r);
    assert_eq!(files.len(), 2 * (1 + 4 * 2), "{files:?}");
    assert_eq!(files, written_files(&one));
    assert_eq!(files, written_files(&two));
    for f in files
        .iter()
        .map(String::as_str)
        .chain(["results.json", "report.md", "report.html"])
    {
        let (x, y) = (stable(&one, Path::new(f)), stable(&two, Path::new(f)));
        assert!(x == y, "{f} differs between --threads 1 and --threads 2");
    }
    // The two experiments' figures are their own (another seed, another path), and the reports
    // say whose each is.
    let fig7 = |id: &str| std::fs::read_to_string(one.join(format!("figures/{id}/fig7.svg"))).unwrap();
    assert_ne!(fig7("t5-a"), fig7("t5-b"));
    assert!(
        fig7("t5-a").contains("t5-a / fig7"),
        "the drawing is titled with its experiment"
    );
    let md = std::fs::read_to_string(one.join("report.md")).unwrap();
    let html = std::fs::read_to_string(one.join("report.html")).unwrap();
    for id in ["t5-a", "t5-b"] {
        assert!(
            md.contains(&format!("](figures/{id}/fig7.svg)"))
                && md.contains(&format!("| `figures/{id}/fig8b.svg` | {id} | fig8b |")),
            "report.md: {id}"
        );
        assert!(
            html.contains(&format!("<figure id=\"{id}/fig7\">")),
            "report.html: {id}"
        );
    }
}

#[test]
fn experiments_that_would_write_one_file_are_refused_before_any_work() {
    let d = dir("clash");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("a.toml"), "extends = \"small-arena\"\nid = \"mine\"\n").unwrap();
    std::fs::write(d.join("b.toml"), "extends = \"small-arena\"\nid = \"Mine\"\n").unwrap();
    let out = d.join("out");
    let o = goalrl()
        .args(["run", "--out"])
        .arg(&out)
        .arg(d.join("a.toml"))
        .arg(d.join("b.toml"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!out.exists(), "nothing is written");
    assert!(
        e.contains("a.toml (id `mine`)") && e.contains("b.toml (id `Mine`)") && e.contains("another `id`"),
        "{e}"
    );
    // Within one experiment: two figures of one name, or the learning-curve chart's name (the
    // `[[figure]]`s of a file that extends another replace the parent's).
    let fig = |id: &str| format!("[[figure]]\nid = \"{id}\"\nkind = \"trajectory\"\nrow = \"G5\"\n");
    let e = run_bad(
        "same-figure",
        &[(
            "exp.toml",
            &format!("extends = \"small-arena\"\nid = \"x\"\n{}{}", fig("traj"), fig("traj")),
        )],
    );
    assert!(
        e.contains("exp.toml") && e.contains("figure[1].id") && e.contains("its own id"),
        "{e}"
    );
    let e = run_bad(
        "curves-figure",
        &[(
            "exp.toml",
            &format!("extends = \"small-arena\"\nid = \"x\"\n{}", fig("curves")),
        )],
    );
    assert!(e.contains("figure[0].id") && e.contains("learning-curve"), "{e}");
}
