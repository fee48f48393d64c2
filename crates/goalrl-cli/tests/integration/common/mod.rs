//! Helpers shared by the binary's hardening tests and its fuzz harness.

pub mod fuzzgen;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

pub fn goalrl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_goalrl"))
}

/// Makes a FIFO at `p` (the `mkfifo` command), for tests of what must not block on one.
pub fn mkfifo(p: &Path) {
    assert!(
        Command::new("mkfifo").arg(p).status().unwrap().success(),
        "mkfifo {}",
        p.display()
    );
}

/// A fresh folder for one test.
pub fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("goalrl-hard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// What a bounded run gave: its output, or `None` when it was still running at the limit (it is
/// then killed).
pub struct Bounded {
    pub output: Option<Output>,
    pub elapsed: Duration,
}

impl Bounded {
    pub fn code(&self) -> Option<i32> {
        self.output.as_ref().and_then(|o| o.status.code())
    }
    pub fn stderr(&self) -> String {
        self.output
            .as_ref()
            .map(|o| String::from_utf8_lossy(&o.stderr).into_owned())
            .unwrap_or_default()
    }
}

/// Runs `cmd` with no standard input, killing it after `limit`.
pub fn bounded(mut cmd: Command, limit: Duration) -> Bounded {
    let t0 = Instant::now();
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Drain the pipes on threads, so that a chatty child cannot block on a full pipe.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let o = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut out, &mut v);
        v
    });
    let e = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut err, &mut v);
        v
    });
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let output = Output {
                status,
                stdout: o.join().unwrap(),
                stderr: e.join().unwrap(),
            };
            return Bounded {
                output: Some(output),
                elapsed: t0.elapsed(),
            };
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return Bounded {
                output: None,
                elapsed: t0.elapsed(),
            };
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Every file under `dir`, recursively.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return v;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            v.extend(files_under(&p));
        } else {
            v.push(p);
        }
    }
    v
}

/// A small valid experiment: two rows of 1 trial × 100 steps in the 25 cm arena.
pub const MINI: &str = "id = \"mini\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\", \"G2\"]\n\
                        reward = \"maintenance\"\ntrials = 1\nsteps = 100\n";
