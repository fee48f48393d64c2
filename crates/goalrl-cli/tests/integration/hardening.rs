//! The hardening passes' cases, end to end (issue 10's, then issue 24's: what sits inside
//! `--out`, work that grows without bound, failures after the work, errors that said too much):
//! each input that used to write outside `--out`, panic, abort, hang, fill memory or fail after
//! the work is refused at once with exit code 2 (or now works), and concurrent or edited runs
//! are caught. Every test here failed on the code before its fix. The policy they check is
//! docs/LIMITS.md.

use crate::common::{bounded, files_under, fresh, goalrl, mkfifo, MINI};
use std::path::Path;
use std::time::Duration;

const QUICK: Duration = Duration::from_secs(20);

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `goalrl run FILE --out OUT` with a bound; asserts exit 2 at once, nothing written, and the
/// message holding every one of `words`.
fn refused(file: &Path, out: &Path, words: &[&str]) -> String {
    let mut c = goalrl();
    c.arg("run").arg(file).arg("--out").arg(out);
    let err = refused_cmd(c, words);
    assert!(!out.exists(), "nothing is written for a refused run");
    err
}

/// Runs `c` with a bound; asserts exit 2 within seconds, and the message holding `words`.
fn refused_cmd(c: std::process::Command, words: &[&str]) -> String {
    let r = bounded(c, QUICK);
    let err = r.stderr();
    assert_eq!(r.code(), Some(2), "{err}");
    assert!(r.elapsed < Duration::from_secs(5), "took {:?}", r.elapsed);
    for w in words {
        assert!(err.contains(w), "`{w}` not in: {err}");
    }
    err
}

#[test]
fn a_figure_id_cannot_write_outside_out() {
    let d = fresh("escape");
    let target = d.join("x");
    for id in ["../../x", "../x", "/abs/x", "a\\u0000b"] {
        let f = write(
            &d,
            "e.toml",
            &format!("{MINI}[[figure]]\nid = \"{id}\"\nkind = \"trajectory\"\nrow = \"G1\"\n"),
        );
        refused(&f, &d.join("out/deep"), &["figure[0].id", "fix"]);
        assert!(!target.exists() && !d.join("x.svg").exists());
    }
}

#[test]
fn duplicate_figures_are_refused_before_the_work() {
    let d = fresh("dup");
    let fig = "[[figure]]\nid = \"f\"\nkind = \"trajectory\"\nrow = \"G1\"\n";
    let f = write(&d, "e.toml", &format!("{MINI}{fig}{fig}"));
    refused(&f, &d.join("out"), &["figure[1].id", "figure[0]"]);
    // Two experiments of one run whose ids name the same files (equal but for case) would
    // write the same figures: refused before the work, naming both files.
    let a = write(&d, "a.toml", &format!("{MINI}{fig}"));
    let b = write(&d, "b.toml", &format!("{}{fig}", MINI.replace("\"mini\"", "\"MINI\"")));
    let mut c = goalrl();
    c.arg("run").arg(&a).arg(&b).arg("--out").arg(d.join("out2"));
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
    assert!(
        r.stderr().contains("a.toml") && r.stderr().contains("b.toml"),
        "{}",
        r.stderr()
    );
    assert!(!d.join("out2").join("journal.jsonl").exists(), "nothing was run");
}

#[test]
fn numbers_beyond_f32_and_budgets_beyond_memory_are_refused() {
    let d = fresh("numbers");
    for extra in [
        "[reward_params]\nphi = -1e39\n",
        "[reward_params]\nsigma = 1e39\n",
        "[learner]\nq_init = 1e39\n",
        "[learner]\nq_init = -1e39\n",
    ] {
        let f = write(&d, "e.toml", &format!("{MINI}{extra}"));
        refused(&f, &d.join("out"), &["f32", "fix"]);
    }
    let f = write(&d, "e.toml", &MINI.replace("steps = 100", "steps = 1000000000000000"));
    refused(&f, &d.join("out"), &["field `steps`", "100000000"]);
    let ok = write(&d, "ok.toml", MINI);
    let mut c = goalrl();
    c.arg("run")
        .arg(&ok)
        .args(["--steps", "1000000000000000", "--out"])
        .arg(d.join("out"));
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(
        r.stderr().contains("--steps") && r.stderr().contains("100000000"),
        "{}",
        r.stderr()
    );
    for args in [
        vec!["sim", "--steps", "18446744073709551615"],
        vec!["goals", "generate", "--steps", "1000000000000000"],
    ] {
        let mut c = goalrl();
        c.args(&args).arg("--out").arg(d.join("o"));
        let r = bounded(c, QUICK);
        assert_eq!(r.code(), Some(2), "{args:?}: {}", r.stderr());
        assert!(
            r.stderr().contains("--steps") && r.stderr().contains("fix"),
            "{}",
            r.stderr()
        );
        assert!(r.elapsed < Duration::from_secs(2));
    }
}

#[test]
fn a_clustering_that_would_not_finish_stops_with_the_fix() {
    // Vigilance 1 makes nearly every step its own cluster: quadratic, never finishing at the
    // allowed 5 M steps. It stops at the cluster limit instead.
    let d = fresh("clusters");
    let mut c = goalrl();
    c.args(["goals", "generate", "--steps", "20000", "--vigilance", "1", "--out"])
        .arg(d.join("g"));
    let r = bounded(c, Duration::from_secs(60));
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
    assert!(
        r.stderr().contains("--vigilance 1") && r.stderr().contains("2000 clusters"),
        "{}",
        r.stderr()
    );
    assert!(!d.join("g").exists());
}

#[test]
fn too_many_threads_are_refused_at_once() {
    let d = fresh("threads");
    let f = write(&d, "e.toml", MINI);
    let mut c = goalrl();
    c.arg("run")
        .arg(&f)
        .args(["--threads", "100000", "--out"])
        .arg(d.join("out"));
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(r.stderr().contains("--threads 100000: at most"), "{}", r.stderr());
    assert!(r.elapsed < Duration::from_secs(2));
}

#[cfg(unix)]
#[test]
fn endless_and_huge_inputs_are_refused_quickly() {
    let d = fresh("endless");
    let f = write(&d, "e.toml", "extends = \"/dev/zero\"\nid = \"z\"\n");
    refused(&f, &d.join("out"), &["extends", "not a regular file"]);
    let f = write(&d, "e.toml", &MINI.replace("\"paper-table1\"", "\"/dev/zero\""));
    refused(&f, &d.join("out"), &["goals", "not a regular file"]);
    let fifo = d.join("fifo.toml");
    mkfifo(&fifo);
    for target in [Path::new("/dev/zero"), fifo.as_path()] {
        let mut c = goalrl();
        c.args(["goals", "show"]).arg(target);
        let r = bounded(c, QUICK);
        assert_eq!(r.code(), Some(2), "{}", r.stderr());
        assert!(r.stderr().contains("not a regular file"), "{}", r.stderr());
    }
    // A 50 MB file of one garbage line: refused by its size, the message short.
    let big = d.join("big.toml");
    std::fs::write(&big, vec![b'@'; 50 << 20]).unwrap();
    let mut c = goalrl();
    c.args(["goals", "show"]).arg(&big);
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(
        r.stderr().contains("16 MiB") && r.stderr().len() < 1000,
        "{}",
        r.stderr().len()
    );
    // Under the limit, a 10 MB garbage line is quoted in an excerpt only.
    std::fs::write(&big, [b"name = 'x'\n".to_vec(), vec![b'@'; 10 << 20]].concat()).unwrap();
    let mut c = goalrl();
    c.args(["goals", "show"]).arg(&big);
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(
        r.stderr().contains("big.toml") && r.stderr().len() < 4000,
        "{}",
        r.stderr().len()
    );
}

#[test]
fn text_that_cannot_be_drawn_is_refused_before_the_trials() {
    let d = fresh("text");
    for extra in [
        "title = \"bad\\u0001title\"\n".to_string(),
        "[[figure]]\nid = \"f\"\nkind = \"curve\"\nrow = \"G1\"\ncaption = \"\\u0008\"\n".to_string(),
    ] {
        let f = write(&d, "e.toml", &format!("{MINI}{extra}"));
        refused(&f, &d.join("out"), &["control character", "fix"]);
    }
}

#[test]
fn smaller_things_name_the_field_or_flag_and_the_fix() {
    let d = fresh("small");
    let cat = write(
        &d,
        "empty.toml",
        "name = 'e'\nkind = 'state'\nspace = 'section4'\ngoal = []\n",
    );
    let f = write(
        &d,
        "e.toml",
        &MINI
            .replace("\"paper-table1\"", "\"empty.toml\"")
            .replace("only = [\"G1\", \"G2\"]\n", ""),
    );
    refused(&f, &d.join("out"), &["no goals"]);
    let mut c = goalrl();
    c.args(["goals", "show"]).arg(&cat);
    assert_eq!(bounded(c, QUICK).code(), Some(2));
    let mut c = goalrl();
    c.args(["goals", "generate", "--event-vigilance", "2", "--out"])
        .arg(d.join("g"));
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(
        r.stderr().contains("--event-vigilance 2") && !r.stderr().contains("sart.vigilance"),
        "{}",
        r.stderr()
    );
    // --out names a file.
    let file = write(&d, "a-file", "");
    let ok = write(&d, "ok.toml", MINI);
    let mut c = goalrl();
    c.arg("run").arg(&ok).arg("--out").arg(&file);
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(
        r.stderr().contains("--out") && r.stderr().contains("fix: give a folder"),
        "{}",
        r.stderr()
    );
    let mut c = goalrl();
    c.args(["sim", "--steps", "10", "--out"]).arg(file.join("x.csv"));
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(
        r.stderr().starts_with("error: --out") && r.stderr().contains("fix"),
        "{}",
        r.stderr()
    );
    // An absurd arena is refused as such.
    let arena = write(
        &d,
        "huge.toml",
        "name = 'h'\n[[rectangle]]\nmin = [-1e308, -1e308]\nmax = [1e308, 1e308]\n[start]\nx = 0\ny = 0\n",
    );
    let mut c = goalrl();
    c.args(["arena", "draw"]).arg(&arena).arg("--out").arg(d.join("h.svg"));
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2));
    assert!(
        r.stderr().contains("±1000 m") && !r.stderr().contains("open"),
        "{}",
        r.stderr()
    );
}

#[test]
fn a_second_run_on_one_out_is_refused_and_live_temporaries_are_kept() {
    let d = fresh("lock");
    let out = d.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let f = write(&d, "e.toml", MINI);
    // This test holds the lock as a live run would.
    let lock = goalrl_report::outdir::try_lock_file(&out.join(".lock"))
        .unwrap()
        .unwrap();
    std::fs::write(
        out.join(".lock"),
        "pid 4242, `goalrl reproduce`, started at unix time 0\n",
    )
    .unwrap();
    let mut c = goalrl();
    c.arg("run").arg(&f).arg("--out").arg(&out);
    let r = bounded(c, QUICK);
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
    assert!(r.elapsed < Duration::from_secs(2), "refused at once");
    let err = r.stderr();
    assert!(
        err.contains("in use") && err.contains("pid 4242") && err.contains("fix: wait"),
        "{err}"
    );
    assert!(!out.join("journal.jsonl").exists());
    drop(lock);
    // A temporary of a live process (this test) stays; one of a dead process goes.
    let live = out.join(format!(".traj.csv.tmp{}", std::process::id()));
    let dead = out.join(".results.json.tmp4000000000");
    std::fs::write(&live, "").unwrap();
    std::fs::write(&dead, "").unwrap();
    let mut c = goalrl();
    c.arg("run").arg(&f).arg("--out").arg(&out);
    let r = bounded(c, Duration::from_secs(120));
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    assert!(live.exists() && !dead.exists());
}

#[test]
fn an_edited_journal_line_is_dropped_with_a_warning_and_rerun() {
    let d = fresh("journal");
    let out = d.join("out");
    let f = write(&d, "e.toml", MINI);
    let run = || {
        let mut c = goalrl();
        c.arg("run").arg(&f).arg("--out").arg(&out);
        let r = bounded(c, Duration::from_secs(120));
        assert_eq!(r.code(), Some(0), "{}", r.stderr());
        (std::fs::read_to_string(out.join("results.json")).unwrap(), r.stderr())
    };
    let (first, _) = run();
    let journal = out.join("journal.jsonl");
    let text = std::fs::read_to_string(&journal).unwrap();
    let line = text.lines().next().unwrap();
    let at = line.find("\"m2\":").unwrap() + 5;
    let edited = format!("{}9{}", &line[..at], &line[at..]);
    std::fs::write(&journal, text.replacen(line, &edited, 1)).unwrap();
    let (second, err) = run();
    assert!(err.contains("1 journal lines failed their checksum"), "{err}");
    let others = text.lines().count() - 1;
    assert!(
        err.contains(&format!("({others} from the journal)")),
        "the other trials are reused: {err}"
    );
    assert_eq!(first, second, "the dropped trial reran to the same result");
    assert!(files_under(&out).iter().all(|p| p.starts_with(&out)));
}

/// `goalrl ARGS…`, refused ([`refused_cmd`]).
#[cfg(unix)]
fn refused_args(args: &[&std::ffi::OsStr], words: &[&str]) -> String {
    let mut c = goalrl();
    c.args(args);
    refused_cmd(c, words)
}

#[cfg(unix)]
#[test]
fn an_atomic_write_refuses_a_fifo_or_a_link_instead_of_replacing_it() {
    // Issue 24, item 1: the rename of the temporary replaced a device node or a FIFO (as root,
    // `--out /dev/null` replaced /dev/null). A FIFO stands in for the device here.
    let d = fresh("fifo-out");
    let fifo = d.join("n");
    mkfifo(&fifo);
    refused_args(
        &[
            "sim".as_ref(),
            "--steps".as_ref(),
            "10".as_ref(),
            "--out".as_ref(),
            fifo.as_os_str(),
        ],
        &["FIFO", "not a regular file", "fix"],
    );
    assert!(
        !std::fs::symlink_metadata(&fifo).unwrap().file_type().is_file(),
        "still a FIFO"
    );
    let target = write(&d, "elsewhere.svg", "keep");
    let link = d.join("arena.svg");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    refused_args(
        &[
            "arena".as_ref(),
            "draw".as_ref(),
            "maze".as_ref(),
            "--out".as_ref(),
            link.as_os_str(),
        ],
        &["symbolic link"],
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
}

#[cfg(unix)]
#[test]
fn links_and_fifos_inside_out_are_refused_before_any_work() {
    // Issue 24, item 2: a journal, lock or output folder inside --out that links elsewhere was
    // written through; a FIFO in the journal's place hung the run holding the lock.
    let d = fresh("inside-out");
    let exp = write(&d, "e.toml", MINI);
    let elsewhere = write(&d, "elsewhere.txt", "keep");
    let elsewhere_dir = d.join("elsewhere-dir");
    std::fs::create_dir_all(&elsewhere_dir).unwrap();
    let cases: [(&str, bool); 4] = [
        ("journal.jsonl", false),
        (".lock", false),
        ("tables", true),
        ("results.json", false),
    ];
    for (name, folder) in cases {
        let out = d.join(format!("out-{}", name.trim_start_matches('.')));
        std::fs::create_dir_all(&out).unwrap();
        let target = if folder { &elsewhere_dir } else { &elsewhere };
        std::os::unix::fs::symlink(target, out.join(name)).unwrap();
        refused_args(
            &["run".as_ref(), exp.as_os_str(), "--out".as_ref(), out.as_os_str()],
            &[name, "symbolic link", "fix"],
        );
        assert_eq!(std::fs::read_to_string(&elsewhere).unwrap(), "keep", "{name}");
        assert!(
            files_under(&elsewhere_dir).is_empty(),
            "{name}: nothing written through the link"
        );
    }
    let out = d.join("out-fifo");
    std::fs::create_dir_all(&out).unwrap();
    mkfifo(&out.join("journal.jsonl"));
    refused_args(
        &["run".as_ref(), exp.as_os_str(), "--out".as_ref(), out.as_os_str()],
        &["journal.jsonl", "FIFO"],
    );
    // A figures/<experiment> folder linked elsewhere, too.
    let out = d.join("out-fig");
    std::fs::create_dir_all(out.join("figures")).unwrap();
    std::os::unix::fs::symlink(&elsewhere_dir, out.join("figures").join("mini")).unwrap();
    refused_args(
        &["run".as_ref(), exp.as_os_str(), "--out".as_ref(), out.as_os_str()],
        &["symbolic link"],
    );
    assert!(files_under(&elsewhere_dir).is_empty());
    // The same folders, plain, run.
    let ok = d.join("out-ok");
    let mut c = goalrl();
    c.arg("run").arg(&exp).arg("--out").arg(&ok);
    let r = bounded(c, Duration::from_secs(60));
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
}

#[cfg(unix)]
#[test]
fn reads_inside_out_are_bounded_and_never_block() {
    // Issue 24, item 3: a journal or results.json of gigabytes (a sparse file) was read whole,
    // and a shard's files as FIFOs or links to /dev/zero hung `sweep merge` or filled memory.
    let d = fresh("bounded-reads");
    let exp = write(&d, "e.toml", MINI);
    let sparse = |p: &Path, len: u64| std::fs::File::create(p).unwrap().set_len(len).unwrap();
    fn run<'a>(exp: &'a Path, out: &'a Path) -> [&'a std::ffi::OsStr; 4] {
        ["run".as_ref(), exp.as_os_str(), "--out".as_ref(), out.as_os_str()]
    }
    // A 3 GiB journal: refused by its size, and left as it was (not truncated).
    let out = d.join("out-huge");
    std::fs::create_dir_all(&out).unwrap();
    sparse(&out.join("journal.jsonl"), 3 << 30);
    refused_args(&run(&exp, &out), &["journal.jsonl", "1024 MiB", "fix"]);
    assert_eq!(std::fs::metadata(out.join("journal.jsonl")).unwrap().len(), 3 << 30);
    // 100 MiB of zeros: refused at its first line, not read whole.
    let out = d.join("out-zeros");
    std::fs::create_dir_all(&out).unwrap();
    sparse(&out.join("journal.jsonl"), 100 << 20);
    refused_args(&run(&exp, &out), &["journal.jsonl", "line 1", "not a journal", "fix"]);
    // results.json of 300 MiB.
    let out = d.join("out-results");
    std::fs::create_dir_all(&out).unwrap();
    sparse(&out.join("results.json"), 300 << 20);
    refused_args(&run(&exp, &out), &["results.json", "256 MiB", "fix"]);

    // Shards: two real ones, then their files swapped for a FIFO, a link to /dev/zero, a
    // sparse journal.
    let sweep = write(
        &d,
        "s.toml",
        "id = \"tiny\"\nbase = \"table2-approach\"\n[set]\ntrials = 1\nsteps = 100\nonly = [\"G1\"]\n\
         [grid]\nseed = [1, 2]\n",
    );
    let shard = |k: &str| {
        let dir = d.join(format!("shard{}", &k[..1]));
        let mut c = goalrl();
        c.arg("sweep").arg(&sweep).args(["--shard", k, "--out"]).arg(&dir);
        let r = bounded(c, Duration::from_secs(60));
        assert_eq!(r.code(), Some(0), "{}", r.stderr());
        dir
    };
    let (s1, s2) = (shard("1/2"), shard("2/2"));
    let merge = |out: &str| {
        let mut c = goalrl();
        c.args(["sweep", "merge"])
            .arg(&s1)
            .arg(&s2)
            .arg("--out")
            .arg(d.join(out));
        c
    };
    let journal = s2.join("journal.jsonl");
    let kept = std::fs::read(&journal).unwrap();
    std::fs::remove_file(&journal).unwrap();
    mkfifo(&journal);
    refused_cmd(merge("m1"), &["journal.jsonl", "FIFO", "fix"]);
    std::fs::remove_file(&journal).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &journal).unwrap();
    // Links are not followed inside a shard folder (O_NOFOLLOW), to /dev/zero or anywhere.
    refused_cmd(merge("m2"), &["journal.jsonl", "symbolic link", "fix"]);
    std::fs::remove_file(&journal).unwrap();
    sparse(&journal, 3 << 30);
    refused_cmd(merge("m3"), &["journal.jsonl", "1024 MiB"]);
    std::fs::write(&journal, &kept).unwrap();
    let manifest = s1.join("shard.json");
    let kept_manifest = std::fs::read(&manifest).unwrap();
    std::fs::remove_file(&manifest).unwrap();
    mkfifo(&manifest);
    refused_cmd(merge("m4"), &["shard.json", "FIFO", "fix"]);
    std::fs::remove_file(&manifest).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &manifest).unwrap();
    refused_cmd(merge("m5"), &["shard.json", "symbolic link"]);
    std::fs::remove_file(&manifest).unwrap();
    std::fs::write(&manifest, &kept_manifest).unwrap();
    // Put back, the shards merge.
    let r = bounded(merge("m6"), Duration::from_secs(60));
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    let _ = std::fs::remove_dir_all(&d);
}

/// One case of issue 24's corpus: files written into a fresh folder, a command line (`{d}`
/// stands for the folder), the exit code wanted and words the message must (and must not) hold.
struct Case {
    name: &'static str,
    files: Vec<(&'static str, String)>,
    args: &'static str,
    code: i32,
    words: &'static [&'static str],
    never: &'static [&'static str],
}

fn catalog(n: usize) -> String {
    let mut s = String::from("name = 'many'\nkind = 'state'\nspace = 'section4'\n");
    for i in 0..n {
        s.push_str(&format!(
            "[[goal]]\nid = 'g{i}'\nvalues = [0.0, 0.0, {}.0, 0, 0, 0, 0, 0, 0]\n",
            i % 3
        ));
    }
    s
}

fn arena(cylinders: usize) -> String {
    let mut t = String::from("name = 'many'\n[[rectangle]]\nmin = [0, 0]\nmax = [5, 5]\n[start]\nx = 0.2\ny = 0.2\n");
    for i in 0..cylinders {
        let (x, y) = (1.0 + (i % 32) as f64 * 0.12, 1.0 + (i / 32) as f64 * 0.12);
        t.push_str(&format!("[[cylinder]]\ncenter = [{x:.2}, {y:.2}]\nradius = 0.01\n"));
    }
    t
}

/// The shipped all-goal config with `line` added at the top level (before its first table).
fn allgoal(line: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../experiments/extensions/all-goal.toml"
    ))
    .unwrap();
    let (head, tail) = text.split_once("\n[[goals]]").unwrap();
    let head: String = head
        .lines()
        .filter(|l| line.is_empty() || !l.starts_with(line.split('=').next().unwrap().trim()))
        .map(|l| format!("{l}\n"))
        .collect();
    format!("{head}{line}\n[[goals]]{tail}")
}

#[test]
fn second_pass_corpus() {
    // Issue 24, items 4 to 7: small inputs that asked for unbounded work, failures found only
    // after the work, inputs accepted without complaint, and errors that said too much or too
    // little. Each failed on the code before the fix (ran for minutes, exited 0, or quoted the
    // file).
    let exp = |extra: &str| format!("{MINI}{extra}");
    let cases = vec![
        Case {
            name: "a catalog of 2,001 goals",
            files: vec![
                ("c.toml", catalog(2001)),
                (
                    "e.toml",
                    MINI.replace("paper-table1", "c.toml")
                        .replace("only = [\"G1\", \"G2\"]\n", ""),
                ),
            ],
            args: "run {d}/e.toml --out {d}/out",
            code: 2,
            words: &["c.toml", "2001 goals", "at most 2000", "fix"],
            never: &[],
        },
        Case {
            name: "an experiment of 2,001 rows",
            files: vec![(
                "e.toml",
                (0..2001).fold(
                    "id = \"rows\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nreward = \"maintenance\"\n\
                     trials = 1\nsteps = 20\n"
                        .to_string(),
                    |t, i| t + &format!("[[row]]\nname = \"r{i}\"\ngoal = \"G1\"\n"),
                ),
            )],
            args: "run {d}/e.toml --out {d}/out",
            code: 2,
            words: &["e.toml", "2001 rows", "fix"],
            never: &[],
        },
        Case {
            name: "an experiment of 2 x 10^9 steps",
            files: vec![(
                "e.toml",
                MINI.replace("trials = 1\nsteps = 100", "trials = 10\nsteps = 100000000"),
            )],
            args: "run {d}/e.toml --out {d}/out",
            code: 2,
            words: &["2000000000 steps in all", "more than the 1000000000", "fix"],
            never: &[],
        },
        Case {
            name: "an arena of 201 shapes",
            files: vec![("a.toml", arena(197))],
            args: "arena draw {d}/a.toml --out {d}/a.svg",
            code: 2,
            words: &["a.toml", "201 shapes", "at most 200"],
            never: &[],
        },
        Case {
            name: "an arena at the limit",
            files: vec![("a.toml", arena(196))],
            args: "arena draw {d}/a.toml --out {d}/a.svg",
            code: 0,
            words: &[],
            never: &[],
        },
        Case {
            name: "all-goal random_runs = 2^32 - 1",
            files: vec![(
                "g.toml",
                allgoal("").replace("random_runs = 16", "random_runs = 4294967295"),
            )],
            args: "allgoal {d}/g.toml --out {d}/out",
            code: 2,
            words: &["competence.random_runs", "between 1 and 1000"],
            never: &[],
        },
        Case {
            name: "all-goal tests every step",
            files: vec![("g.toml", allgoal("").replace("every = 25000", "every = 1"))],
            args: "allgoal {d}/g.toml --out {d}/out",
            code: 2,
            words: &["competence", "simulated steps in all", "competence.every"],
            never: &[],
        },
        Case {
            name: "an all-goal id that is a path",
            files: vec![("g.toml", allgoal("id = \"../../x\""))],
            args: "allgoal {d}/g.toml --out {d}/out",
            code: 2,
            words: &["field `id`", "fix"],
            never: &[],
        },
        Case {
            name: "an all-goal title with a NUL",
            files: vec![("g.toml", allgoal("title = \"a\\u0000b\""))],
            args: "allgoal {d}/g.toml --out {d}/out",
            code: 2,
            words: &["field `title`", "control character"],
            never: &[],
        },
        Case {
            name: "a swept field that is a path",
            files: vec![(
                "s.toml",
                "id = \"s\"\nbase = \"table2-approach\"\n[set]\ntrials = 1\nsteps = 100\nonly = [\"G1\"]\n\
                 [grid]\n\"explain.G1/../../../x\" = [\"a\", \"b\"]\n"
                    .into(),
            )],
            args: "sweep {d}/s.toml --out {d}/out",
            code: 2,
            words: &["grid.explain.G1/../../../x", "not a field", "fix"],
            never: &[],
        },
        Case {
            name: "an arena that is not TOML (a secret)",
            files: vec![
                ("secret", "root:$6$hash-of-the-password:20228:0:99999:7:::\n".into()),
                ("e.toml", MINI.replace("small-25cm", "secret")),
            ],
            args: "run {d}/e.toml --out {d}/out",
            code: 2,
            words: &["line 1", "not quoted", "fix: name a TOML file"],
            never: &["hash-of-the-password", "root:"],
        },
        Case {
            name: "a type error",
            files: vec![("e.toml", MINI.replace("steps = 100", "steps = \"many\""))],
            args: "run {d}/e.toml --out {d}/out",
            code: 2,
            words: &["`steps`", "write `steps` as an integer, e.g. `steps = 10`"],
            never: &[],
        },
        Case {
            name: "a misspelt field",
            files: vec![("e.toml", MINI.replace("trials = 1", "trails = 1"))],
            args: "run {d}/e.toml --out {d}/out",
            code: 2,
            words: &["unknown field `trails`", "did you mean `trials`?", "seeds_from"],
            never: &[],
        },
        Case {
            name: "a syntax error quotes its line",
            files: vec![("e.toml", exp("learner = [1\n"))],
            args: "run {d}/e.toml --out {d}/out",
            code: 2,
            words: &["line 8", "| learner = [1", "fix: correct the TOML at line 8"],
            never: &[],
        },
        Case {
            name: "a parent's relative arena through extends",
            files: vec![
                ("p/parent.toml", MINI.replace("small-25cm", "mine.toml")),
                ("p/mine.toml", arena(0)),
                (
                    "c/child.toml",
                    "extends = \"../p/parent.toml\"\nid = \"child\"\n".into(),
                ),
            ],
            args: "run {d}/c/child.toml --out {d}/out",
            code: 0,
            words: &[],
            never: &[],
        },
        Case {
            name: "a title of 65,536 emoji",
            files: vec![("e.toml", exp(&format!("title = \"{}\"\n", "🤖".repeat(65_536))))],
            args: "run {d}/e.toml --out {d}/out",
            code: 0,
            words: &[],
            never: &[],
        },
    ];
    for case in cases {
        let d = fresh(&format!("corpus-{}", case.name.replace([' ', ',', '\'', '^'], "-")));
        for (name, text) in &case.files {
            let p = d.join(name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        }
        let mut c = goalrl();
        let dir = d.display().to_string();
        c.args(case.args.split(' ').map(|a| a.replace("{d}", &dir)));
        let r = bounded(c, Duration::from_secs(60));
        let err = r.stderr();
        assert_eq!(r.code(), Some(case.code), "{}: {err}", case.name);
        if case.code == 2 {
            assert!(
                r.elapsed < Duration::from_secs(5),
                "{}: refused at once, not after {:?}",
                case.name,
                r.elapsed
            );
            assert!(
                !d.join("out").join("journal.jsonl").exists(),
                "{}: nothing ran",
                case.name
            );
        } else {
            assert!(
                r.elapsed < Duration::from_secs(30),
                "{}: took {:?}",
                case.name,
                r.elapsed
            );
        }
        for w in case.words {
            assert!(err.contains(w), "{}: `{w}` not in: {err}", case.name);
        }
        for w in case.never {
            assert!(!err.contains(w), "{}: `{w}` leaked into: {err}", case.name);
        }
    }
}

#[test]
fn at_the_row_limit_a_run_finishes_and_its_chart_stays_small() {
    // Issue 24, item 4: 3,000 rows drew a curves chart of 1.9 GB in 155 s. An experiment may
    // have 2,000 rows (a catalog's most goals); the chart draws the first 64 and says so.
    let d = fresh("rows");
    write(&d, "c.toml", &catalog(2000));
    let f = write(
        &d,
        "e.toml",
        "id = \"many\"\narena = \"open-5m\"\ngoals = \"c.toml\"\nreward = \"maintenance\"\ntrials = 1\nsteps = 20\n",
    );
    let out = d.join("out");
    let mut c = goalrl();
    c.arg("run").arg(&f).arg("--out").arg(&out);
    let r = bounded(c, Duration::from_secs(120));
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    let svg = std::fs::read_to_string(out.join("figures/many/curves.svg")).unwrap();
    assert!(svg.contains("the first 64 of 2000 rows"), "the cut is said");
    let png = std::fs::metadata(out.join("figures/many/curves.png")).unwrap().len();
    assert!(png < 5 << 20, "{png} bytes");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn goals_generate_and_merge_keep_to_their_folders() {
    // Issue 24, item 6: two `goals generate` on one --out both wrote; `sweep merge --out` into
    // one of its own shard folders modified it.
    let d = fresh("gen-lock");
    let out = d.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let lock = goalrl_report::outdir::try_lock_file(&out.join(".lock"))
        .unwrap()
        .unwrap();
    let mut c = goalrl();
    c.args(["goals", "generate", "--steps", "2000", "--out"]).arg(&out);
    refused_cmd(c, &["in use", "fix"]);
    assert!(!out.join("maintenance.toml").exists());
    drop(lock);
    let shard = d.join("shard1");
    let sweep = write(
        &d,
        "s.toml",
        "id = \"tiny\"\nbase = \"table2-approach\"\n[set]\ntrials = 1\nsteps = 100\nonly = [\"G1\"]\n[grid]\nseed = [1, 2]\n",
    );
    let mut c = goalrl();
    c.arg("sweep").arg(&sweep).args(["--shard", "1/1", "--out"]).arg(&shard);
    let r = bounded(c, Duration::from_secs(60));
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    let before = files_under(&shard);
    for out in [shard.clone(), shard.join("merged")] {
        let mut c = goalrl();
        c.args(["sweep", "merge"]).arg(&shard).arg("--out").arg(&out);
        refused_cmd(c, &["shard folder", "fix"]);
    }
    assert_eq!(files_under(&shard), before, "the shard is left as it was");
}

#[cfg(unix)]
#[test]
fn what_a_run_will_write_is_checked_before_it() {
    // Issue 24, items 4 and 5: entries one level down inside --out (a figures/<experiment>
    // that is a file, a table that is a FIFO, a chart that is a link) and names too long for
    // the file system failed after every trial; a journal hard-linked to a file elsewhere got
    // the trials appended to that file too.
    let d = fresh("planned");
    let exp = write(&d, "e.toml", MINI);
    let kept = write(&d, "kept.txt", "keep");
    type Plant<'a> = (&'a str, &'a dyn Fn(&Path));
    let plants: [Plant; 4] = [
        ("figures/mini", &|p: &Path| std::fs::write(p, "a file").unwrap()),
        ("tables/mini.csv", &|p: &Path| mkfifo(p)),
        ("figures/mini/curves.svg", &|p: &Path| {
            std::os::unix::fs::symlink(&kept, p).unwrap()
        }),
        ("journal.jsonl", &|p: &Path| std::fs::hard_link(&kept, p).unwrap()),
    ];
    for (i, (rel, plant)) in plants.iter().enumerate() {
        let out = d.join(format!("out{i}"));
        let p = out.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        plant(&p);
        let err = refused_args(
            &["run".as_ref(), exp.as_os_str(), "--out".as_ref(), out.as_os_str()],
            &["fix"],
        );
        assert!(err.contains(rel.rsplit('/').next().unwrap()), "{rel}: {err}");
        let lines = std::fs::read_to_string(out.join("journal.jsonl")).unwrap_or_default();
        assert!(lines.is_empty() || lines == "keep", "{rel}: no trial ran");
        assert_eq!(std::fs::read_to_string(&kept).unwrap(), "keep", "{rel}");
    }
    // An --out so deep that the figures' paths pass 4,095 bytes.
    let mut deep = d.join("deep");
    while deep.as_os_str().len() < 3_860 {
        deep.push("d".repeat(200));
    }
    let room = 4_065 - deep.as_os_str().len();
    deep.push("d".repeat(room));
    std::fs::create_dir_all(&deep).unwrap();
    refused_args(
        &["run".as_ref(), exp.as_os_str(), "--out".as_ref(), deep.as_os_str()],
        &["a shorter --out"],
    );
    assert!(!deep.join("journal.jsonl").exists());
    let _ = std::fs::remove_dir_all(&d);
}
