//! The fuzz harness (issue 10, item 12): hostile-but-fair files of the four kinds (experiments,
//! arenas, catalogs, rules) and command lines, generated with `proptest` (the stable toolchain
//! has no `cargo fuzz`), asserting what the project promises of any input:
//!
//! - in the library: loading any file returns `Ok` or an error, never a panic, and a loaded
//!   experiment's trials and a loaded arena's simulation run without one, within a time limit;
//! - in the binary: every run exits 0 or 2 (no panic's 101, no abort's signal), within a time
//!   limit (a run still going is killed and reported as a hang), and writes no file outside
//!   its `--out` (nor at the absolute paths the inputs name).
//!
//! Inputs are built from valid seeds by overriding, removing and adding fields with values from
//! a list of edge cases (`common/fuzzgen.rs`), or by mutating a seed's bytes; valid budgets stay
//! small so that a run that is accepted also finishes quickly.
//!
//! CI runs the default number of cases (about a minute in all on 2 cores); a longer campaign:
//! `GOALRL_FUZZ_CASES=5000 GOALRL_FUZZ_SEED=7 cargo test --release -p goalrl-cli --test
//! integration fuzz:: -- --nocapture` (the counts are printed at the end of each property; CI uses seed 1).

use crate::common::fuzzgen::{self, build, byte_edit, edit, escape_dir, mutate, ByteEdit, Edit, Kind, KINDS};
use crate::common::{bounded, files_under, goalrl};
use goalrl_repro::experiment::{Policy, TrialId};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The longest a library case may take, and a binary run before it counts as a hang.
const LIBRARY_LIMIT: Duration = Duration::from_secs(10);
const RUN_LIMIT: Duration = Duration::from_secs(60);

fn cases(default: u32) -> u32 {
    std::env::var("GOALRL_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A runner with the seed `GOALRL_FUZZ_SEED` (default 1): CI is reproducible, and a campaign
/// explores further with other seeds.
fn runner(cases: u32) -> TestRunner {
    let seed: u64 = std::env::var("GOALRL_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    TestRunner::new_with_rng(config(cases), TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        // Failures are reported with their shrunk input; nothing is written into the source tree.
        failure_persistence: None,
        // Shrinking a hang costs a time limit per attempt: bound it.
        max_shrink_time: 60_000,
        ..Config::default()
    }
}

/// A file's content: a structured document or mutated bytes of a seed.
#[derive(Debug, Clone)]
enum Content {
    Doc(Vec<Edit>),
    Bytes(Vec<ByteEdit>),
}

fn content() -> impl Strategy<Value = Content> {
    prop_oneof![
        4 => prop::collection::vec(edit(), 0..8).prop_map(Content::Doc),
        1 => prop::collection::vec(byte_edit(), 1..6).prop_map(Content::Bytes),
    ]
}

fn bytes_of(kind: Kind, c: &Content) -> Vec<u8> {
    match c {
        Content::Doc(edits) => build(kind, edits).text().into_bytes(),
        Content::Bytes(edits) => mutate(&kind.seed().text(), edits),
    }
}

/// A fresh case folder with `in/` holding every kind's seed and the fuzzed file.
fn case_dir(n: u64) -> PathBuf {
    let d = std::env::temp_dir()
        .join(format!("goalrl-fuzz-{}", std::process::id()))
        .join(n.to_string());
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("in")).unwrap();
    for k in KINDS {
        std::fs::write(d.join("in").join(k.file()), k.seed().text()).unwrap();
    }
    // A rule set wrapped in an experiment, and an experiment on the arena file.
    std::fs::write(
        d.join("in/exp-rules.toml"),
        "id = \"r\"\narena = \"maze\"\nspace = \"section5\"\nactions = \"section5\"\ntrials = 1\nsteps = 100\n[[row]]\nrules = \"rules.toml\"\n",
    )
    .unwrap();
    std::fs::write(
        d.join("in/exp-arena.toml"),
        "id = \"a\"\narena = \"arena.toml\"\ngoals = \"cat.toml\"\nreward = \"approach\"\ntrials = 1\nsteps = 100\n\
         [[figure]]\nid = \"map\"\nkind = \"opportunity\"\nrow = \"G1\"\n",
    )
    .unwrap();
    d
}

static LIB_CASES: AtomicU64 = AtomicU64::new(0);
static LIB_LOADED: AtomicU64 = AtomicU64::new(0);
static LIB_REFUSED: AtomicU64 = AtomicU64::new(0);

/// Loads `path` as `kind` and, when it loads, exercises it briefly. `Err` is a refusal.
fn exercise(kind: Kind, path: &Path) -> Result<(), String> {
    let p = path.to_str().unwrap();
    match kind {
        Kind::Experiment => {
            let e = goalrl_repro::experiment::Experiment::load(p).map_err(|e| e.to_string())?;
            goalrl_repro::validate::together(std::slice::from_ref(&e)).map_err(|e| e.to_string())?;
            for row in 0..e.rows.len().min(3) {
                let steps = e.spec.steps.min(300);
                e.run_row_trial(
                    row,
                    TrialId::Chain(0),
                    steps,
                    None,
                    e.recording(row, TrialId::Chain(0)),
                    Policy::Learner,
                )
                .map_err(|e| e.to_string())?;
            }
        }
        Kind::Arena => {
            let params = goalrl_sim::EpuckParams::default();
            let a = goalrl_sim::Arena::load(p, params.body_radius).map_err(|e| e.to_string())?;
            let grid = goalrl::goals::opportunity::Grid::of(&a);
            assert!(grid.len() <= 256 * 256, "{grid:?}");
            let sim = goalrl_sim::Simulator::new(a, params).map_err(|e| e.to_string())?;
            let mut rng = <goalrl_sim::SimRng as rand::SeedableRng>::seed_from_u64(1);
            let mut s = sim.initial_state();
            for i in 0..300 {
                let w = if i % 50 < 25 { 6.0 } else { -3.0 };
                sim.step(&mut s, w, 6.0 - w, &mut rng);
            }
        }
        Kind::Catalog => {
            goalrl::learn::goal::Catalog::load(p).map_err(|e| e.to_string())?;
        }
        Kind::Rules => {
            let c =
                goalrl::learn::reward::compound::Compound::load(p, &Default::default()).map_err(|e| e.to_string())?;
            let mut v = vec![0.0; 11];
            for bits in 0..64u32 {
                for (i, x) in v.iter_mut().enumerate() {
                    *x = (bits >> (i % 6) & 1) as f64;
                }
                let _ = goalrl::learn::reward::RewardFunction::evaluate(&c, &v, &v);
            }
        }
    }
    Ok(())
}

#[test]
fn the_library_refuses_or_runs_every_file_without_a_panic() {
    let mut runner = runner(cases(3000));
    let strategy = (prop::sample::select(KINDS.to_vec()), content());
    runner
        .run(&strategy, |(kind, c)| {
            let n = LIB_CASES.fetch_add(1, Ordering::Relaxed);
            let d = case_dir(n);
            let path = d.join("in").join(kind.file());
            std::fs::write(&path, bytes_of(kind, &c)).unwrap();
            let t0 = Instant::now();
            // On a worker thread, so that a hang fails the case (with its input) instead of the
            // whole test running forever; a hung worker is left behind and ends with the process.
            let (tx, rx) = std::sync::mpsc::channel();
            let p = path.clone();
            std::thread::spawn(move || {
                let _ = tx.send(exercise(kind, &p));
            });
            let result = match rx.recv_timeout(LIBRARY_LIMIT) {
                Ok(r) => r,
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    return Err(TestCaseError::fail(format!(
                        "hang: {kind:?} still running after {LIBRARY_LIMIT:?}"
                    )));
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(TestCaseError::fail(format!("panic on {kind:?}")));
                }
            };
            match result {
                Ok(()) => LIB_LOADED.fetch_add(1, Ordering::Relaxed),
                Err(msg) => {
                    // Every refusal says where; messages stay short.
                    prop_assert!(msg.len() < 10_000, "a {} byte message", msg.len());
                    LIB_REFUSED.fetch_add(1, Ordering::Relaxed)
                }
            };
            prop_assert!(t0.elapsed() < LIBRARY_LIMIT, "took {:?}", t0.elapsed());
            let _ = std::fs::remove_dir_all(&d);
            Ok(())
        })
        .unwrap();
    eprintln!(
        "library fuzz: {} cases, {} loaded and exercised, {} refused, 0 panics",
        LIB_CASES.load(Ordering::Relaxed),
        LIB_LOADED.load(Ordering::Relaxed),
        LIB_REFUSED.load(Ordering::Relaxed)
    );
}

/// A command line over the case's files; `OUT` is replaced by the case's `--out`.
fn command() -> impl Strategy<Value = Vec<String>> {
    let trials = prop::sample::select(vec!["0", "1", "2", "-1", "x", "4294967296", "10001"]);
    let steps = prop::sample::select(vec![
        "0",
        "1",
        "50",
        "200",
        "1e15",
        "100000001",
        "18446744073709551615",
        "18446744073709551616",
    ]);
    let threads = prop::sample::select(vec!["0", "1", "2", "17", "100000", "-3"]);
    let vig = prop::sample::select(vec!["0.85", "0.5", "2", "-1", "nan", "inf", "0", "1"]);
    let gsteps = prop::sample::select(vec!["0", "1", "300", "5000001", "18446744073709551615"]);
    let exp = prop::sample::select(vec![
        "exp.toml",
        "exp-rules.toml",
        "exp-arena.toml",
        "/dev/zero",
        "table1-maintenance",
    ]);
    let flags = (
        prop::option::of(trials),
        prop::option::of(steps.clone()),
        prop::option::of(threads),
        any::<bool>(),
    );
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    prop_oneof![
        5 => (exp, flags).prop_map(move |(e, (t, st, th, quick))| {
            let mut v = s(&["run", e]);
            // A built-in experiment runs the paper's budget unless told otherwise.
            let (t, st) = if e == "table1-maintenance" { (t.or(Some("1")), st.or(Some("50"))) } else { (t, st) };
            for (f, x) in [("--trials", t), ("--steps", st), ("--threads", th)] {
                if let Some(x) = x {
                    v.push(f.into());
                    v.push(x.into());
                }
            }
            if quick {
                v.push("--quick".into());
            }
            v.extend(s(&["--out", "OUT"]));
            v
        }),
        1 => Just(s(&["goals", "show", "cat.toml"])),
        1 => prop::sample::select(vec!["paper-table1", "paper-table4"]).prop_map(move |r| s(&["goals", "match", "cat.toml", r])),
        1 => Just(s(&["arena", "draw", "arena.toml", "--out", "OUT/a.svg"])),
        1 => steps.prop_map(move |st| s(&["sim", "--arena", "arena.toml", "--steps", st, "--out", "OUT/t.csv"])),
        1 => (gsteps, vig.clone(), prop::option::of(vig)).prop_map(move |(g, v, e)| {
            let mut c = s(&["goals", "generate", "--arena", "arena.toml", "--steps", g, "--vigilance", v, "--out", "OUT/g"]);
            if let Some(e) = e {
                c.extend(s(&["--event-vigilance", e]));
            }
            c
        }),
        1 => prop::sample::select(vec!["100", "0", "10000000001"]).prop_map(move |st| s(&["bench", "sim", "--steps", st])),
    ]
}

static CLI_RUNS: AtomicU64 = AtomicU64::new(0);
static CLI_OK: AtomicU64 = AtomicU64::new(0);
static CLI_REFUSED: AtomicU64 = AtomicU64::new(0);

/// What [`plant_in`] can leave inside `--out` before a run (issue 24): links to a file and a
/// folder outside it, a FIFO, a folder where a file belongs and a file where a folder does, a
/// sparse journal of 2 GiB.
const PLANTS: usize = 7;

#[cfg(unix)]
fn plant_in(out: &Path, which: usize, file: &Path, dir: &Path) {
    use std::os::unix::fs::symlink;
    std::fs::create_dir_all(out).unwrap();
    match which {
        0 => symlink(file, out.join("journal.jsonl")).unwrap(),
        1 => symlink(dir, out.join("tables")).unwrap(),
        2 => symlink(file, out.join(".lock")).unwrap(),
        3 => crate::common::mkfifo(&out.join("journal.jsonl")),
        4 => std::fs::create_dir_all(out.join("results.json")).unwrap(),
        5 => std::fs::write(out.join("figures"), "a file").unwrap(),
        _ => std::fs::File::create(out.join("journal.jsonl"))
            .unwrap()
            .set_len(2 << 30)
            .unwrap(),
    }
}

#[cfg(not(unix))]
fn plant_in(_: &Path, _: usize, _: &Path, _: &Path) {}

#[test]
fn the_binary_exits_0_or_2_in_time_and_writes_only_under_out() {
    let mut runner = runner(cases(300));
    let plant = prop_oneof![3 => Just(None), 1 => (0..PLANTS).prop_map(Some)];
    let strategy = (prop::sample::select(KINDS.to_vec()), content(), command(), plant);
    let escape = escape_dir();
    runner
        .run(&strategy, |(kind, c, args, plant)| {
            let n = 1_000_000 + CLI_RUNS.fetch_add(1, Ordering::Relaxed);
            let d = case_dir(n);
            std::fs::write(d.join("in").join(kind.file()), bytes_of(kind, &c)).unwrap();
            let out = d.join("out");
            let kept = d.join("kept.txt");
            std::fs::write(&kept, "keep").unwrap();
            std::fs::create_dir_all(d.join("kept-dir")).unwrap();
            if let Some(p) = plant {
                plant_in(&out, p, &kept, &d.join("kept-dir"));
            }
            let before = files_under(&d);
            let mut cmd = goalrl();
            cmd.current_dir(d.join("in"));
            for a in &args {
                cmd.arg(a.replace("OUT", out.to_str().unwrap()));
            }
            let r = bounded(cmd, RUN_LIMIT);
            prop_assert!(
                r.output.is_some(),
                "hang: still running after {:?}: {:?}",
                RUN_LIMIT,
                args
            );
            let code = r.code();
            prop_assert!(
                code == Some(0) || code == Some(2),
                "exit {:?} for {:?} on {:?}:\n{}",
                code,
                args,
                kind,
                r.stderr()
            );
            if code == Some(0) {
                CLI_OK.fetch_add(1, Ordering::Relaxed);
            } else {
                CLI_REFUSED.fetch_add(1, Ordering::Relaxed);
                prop_assert!(
                    r.stderr().starts_with("error: ") && r.stderr().len() < 10_000,
                    "{}",
                    r.stderr()
                );
            }
            for f in files_under(&d) {
                prop_assert!(
                    f.starts_with(&out) || before.contains(&f),
                    "{} written outside --out by {:?}",
                    f.display(),
                    args
                );
            }
            prop_assert!(
                !escape.exists(),
                "a file was written at an absolute path the input named"
            );
            prop_assert_eq!(
                std::fs::read_to_string(&kept).unwrap(),
                "keep",
                "written through a link planted in --out ({:?})",
                plant
            );
            let _ = std::fs::remove_dir_all(&d);
            Ok(())
        })
        .unwrap();
    eprintln!(
        "binary fuzz: {} runs, {} exit 0, {} refused with exit 2, 0 panics, 0 aborts, 0 hangs",
        CLI_RUNS.load(Ordering::Relaxed),
        CLI_OK.load(Ordering::Relaxed),
        CLI_REFUSED.load(Ordering::Relaxed)
    );
}

#[test]
fn generated_seeds_are_valid() {
    // The seeds must load: otherwise the fuzzer only ever exercises refusals.
    let d = case_dir(u64::MAX);
    for k in KINDS {
        exercise(k, &d.join("in").join(k.file())).unwrap_or_else(|e| panic!("{k:?}: {e}"));
    }
    let e = goalrl_repro::experiment::Experiment::load(d.join("in/exp-rules.toml").to_str().unwrap()).unwrap();
    assert_eq!(e.rows.len(), 1);
    goalrl_repro::experiment::Experiment::load(d.join("in/exp-arena.toml").to_str().unwrap()).unwrap();
    let _ = fuzzgen::strings();
    let _ = std::fs::remove_dir_all(&d);
}
