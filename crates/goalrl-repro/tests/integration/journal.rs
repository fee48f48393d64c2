//! Tests of `goalrl_repro::journal` (`crates/goalrl-repro/src/journal.rs`).

use goalrl_repro::experiment::TrialRecord;
use goalrl_repro::experiment::{Experiment, Policy, Recording, TrialId};
use goalrl_repro::journal::*;
use goalrl_repro::runner::{TrialKey, TrialStore};
use std::fs::OpenOptions;
use std::io::Write;

#[test]
fn trials_come_back_exactly_and_a_partial_last_line_is_dropped() {
    let e = Experiment::load("small-arena").unwrap();
    let t = e
        .run_row_trial(0, TrialId::Chain(0), 300, None, Recording::default(), Policy::Learner)
        .unwrap();
    let path = std::env::temp_dir().join(format!("goalrl-journal-{}.jsonl", std::process::id()));
    let _ = std::fs::remove_file(&path);
    {
        let j = Journal::open(&path).unwrap();
        j.put(&t).unwrap();
    }
    // An interrupted second write.
    let mut f = OpenOptions::new().append(true).open(&path).unwrap();
    f.write_all(b"{\"experiment\":\"small-ar").unwrap();
    drop(f);
    let j = Journal::open(&path).unwrap();
    assert_eq!((j.len(), j.unreadable()), (1, 0));
    let key = |policy| TrialKey {
        experiment: "small-arena".into(),
        row: t.row.clone(),
        trial: TrialId::Chain(0),
        policy,
    };
    assert_eq!(t.key(), key(Policy::Learner));
    assert_eq!(j.get(&key(Policy::Learner), t.fingerprint), Some(t.clone()));
    assert_eq!(
        j.get(&key(Policy::Random), t.fingerprint),
        None,
        "the baseline's trial 0 is another trial"
    );
    assert_eq!(j.get(&key(Policy::Learner), t.fingerprint ^ 1), None, "other settings");
    j.put(&t).unwrap();
    drop(j);
    let j = Journal::open(&path).unwrap();
    assert_eq!(
        (j.len(), j.unreadable()),
        (1, 0),
        "the partial line was cut before appending"
    );
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_hand_edited_line_is_dropped_and_counted() {
    let e = Experiment::load("small-arena").unwrap();
    let t = e
        .run_row_trial(0, TrialId::Chain(0), 200, None, Recording::default(), Policy::Learner)
        .unwrap();
    let u = e
        .run_row_trial(
            0,
            TrialId::Chain(1),
            200,
            Some(&t.end),
            Recording::default(),
            Policy::Learner,
        )
        .unwrap();
    let path = std::env::temp_dir().join(format!("goalrl-journal-edit-{}.jsonl", std::process::id()));
    let _ = std::fs::remove_file(&path);
    {
        let j = Journal::open(&path).unwrap();
        j.put(&t).unwrap();
        j.put(&u).unwrap();
    }
    // Change one metric of the first line, keeping it valid JSON.
    let text = std::fs::read_to_string(&path).unwrap();
    let m2 = format!("\"m2\":{}", t.metrics.m2);
    assert!(text.lines().next().unwrap().contains(&m2), "{text}");
    let edited = text.replacen(&m2, &format!("\"m2\":{}", t.metrics.m2 + 1.0), 1);
    std::fs::write(&path, edited).unwrap();
    let j = Journal::open(&path).unwrap();
    assert_eq!((j.len(), j.corrupt(), j.unreadable()), (1, 1, 0));
    assert_eq!(j.get(&t.key(), t.fingerprint), None, "not reused");
    assert_eq!(j.get(&u.key(), u.fingerprint), Some(u.clone()));
    // A line of the format before checksums is unreadable, not trusted.
    std::fs::write(&path, [serde_json::to_vec(&t).unwrap(), b"\n".to_vec()].concat()).unwrap();
    let j = Journal::open(&path).unwrap();
    assert_eq!((j.len(), j.corrupt(), j.unreadable()), (0, 0, 1));
    let _ = std::fs::remove_file(&path);
}

#[test]
fn two_writers_append_and_lose_nothing() {
    // Issue 24, item 6: with both locks gone, two runs wrote over each other's journal
    // lines (each wrote at its own offset). Appended, every line of both is kept.
    let e = Experiment::load("small-arena").unwrap();
    let run = |n| {
        e.run_row_trial(0, TrialId::Chain(n), 100, None, Recording::default(), Policy::Learner)
            .unwrap()
    };
    let path = std::env::temp_dir().join(format!("goalrl-journal-two-{}.jsonl", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let (a, b) = (Journal::open(&path).unwrap(), Journal::open(&path).unwrap());
    let trials: Vec<TrialRecord> = (0..4).map(run).collect();
    a.put(&trials[0]).unwrap();
    b.put(&trials[1]).unwrap();
    a.put(&trials[2]).unwrap();
    b.put(&trials[3]).unwrap();
    drop((a, b));
    let mut read = Journal::read(&path).unwrap();
    read.sort_by_key(|r| format!("{:?}", r.trial));
    assert_eq!(read, trials);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_trial_of_another_budget_is_another_trial_and_reading_changes_nothing() {
    let e = Experiment::load("small-arena").unwrap();
    let run = |steps| {
        e.run_row_trial(0, TrialId::Chain(0), steps, None, Recording::default(), Policy::Learner)
            .unwrap()
    };
    let (short, long) = (run(100), run(150));
    let path = std::env::temp_dir().join(format!("goalrl-journal-budget-{}.jsonl", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let j = Journal::open(&path).unwrap();
    assert!(j.put_new(&short).unwrap());
    assert!(!j.put_new(&short).unwrap(), "the same trial is kept once");
    assert!(j.put_new(&long).unwrap(), "another budget's trial is not a conflict");
    let mut changed = long.clone();
    changed.metrics.m2 += 1.0;
    let err = j.put_new(&changed).unwrap_err().to_string();
    assert!(
        err.contains("came back different") && err.contains("same goalrl build"),
        "{err}"
    );
    drop(j);
    // A partial last line; `read` skips it and leaves the file as it is.
    let mut f = OpenOptions::new().append(true).open(&path).unwrap();
    f.write_all(b"{\"crc32\":\"00").unwrap();
    drop(f);
    let before = std::fs::read(&path).unwrap();
    let records = Journal::read(&path).unwrap();
    assert_eq!(records, vec![short, long]);
    assert_eq!(std::fs::read(&path).unwrap(), before, "read only");
    let _ = std::fs::remove_file(&path);
}
