//! Tests of `goalrl_repro::sweep::remote` (`crates/goalrl-repro/src/sweep/remote.rs`).

use goalrl_repro::experiment::BudgetOverrides;
use goalrl_repro::journal::Journal;
use goalrl_repro::runner::NoStore;
use goalrl_repro::sweep::remote::*;
use goalrl_repro::sweep::Sweep;

#[test]
fn batches_run_elsewhere_come_back_whole_once() {
    let text = "id = \"rb\"\nbase = \"table2-approach\"\n[set]\ntrials = 2\nsteps = 200\nonly = [\"G1\", \"G2\"]\n[grid]\nlearner.alpha = [0.1, 0.5]\n";
    let s = Sweep::from_toml(text, "rb.toml", None).unwrap();
    let budget = BudgetOverrides::default();
    let path = std::env::temp_dir().join(format!("goalrl-remote-{}.jsonl", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let journal = Journal::open(&path).unwrap();
    let todo = pending(&s, &budget, &journal);
    assert_eq!(
        todo.len(),
        5,
        "2 points x 2 rows of learners, and one baseline walk the 4 rows share"
    );
    let parts = batches(&todo, 3);
    assert_eq!(parts.iter().map(Vec::len).collect::<Vec<_>>(), [3, 2]);
    let first = run_batch(&s, &budget, &parts[0]).unwrap();
    // Two learner chains of 2 trials, and the walk's 2 trials scored for 4 rows.
    assert_eq!(accept(&s, &journal, &first).unwrap(), Accepted { new: 12, repeated: 0 });
    // Retried: the same batch again is kept once.
    assert_eq!(accept(&s, &journal, &first).unwrap(), Accepted { new: 0, repeated: 12 });
    assert_eq!(pending(&s, &budget, &journal), todo[3..].to_vec());
    for p in &parts[1..] {
        accept(&s, &journal, &run_batch(&s, &budget, p).unwrap()).unwrap();
    }
    assert!(pending(&s, &budget, &journal).is_empty());
    // The journal holds each trial once, and they are the local run's trials.
    drop(journal);
    let journal = Journal::open(&path).unwrap();
    assert_eq!(journal.len(), 16);
    let text_lines = std::fs::read_to_string(&path).unwrap().lines().count();
    assert_eq!(text_lines, 16, "no duplicate lines");
    let local = goalrl_repro::runner::run_all(&s.experiments, &budget, &NoStore, |_, _, _| {}).unwrap();
    let resumed = goalrl_repro::runner::run_all(&s.experiments, &budget, &journal, |_, was, _| assert!(was)).unwrap();
    assert_eq!(local, resumed);
    // A damaged line, or a trial of other settings, is refused.
    let mut bad = first.clone();
    let i = bad.iter().position(|&b| b == b':').unwrap() + 3;
    bad[i] ^= 1;
    assert!(accept(&s, &journal, &bad).unwrap_err().to_string().contains("damaged"));
    let other = Sweep::from_toml(&text.replace("0.5]", "0.6]"), "rb.toml", None).unwrap();
    let foreign = run_batch(&other, &budget, &[4]).unwrap();
    assert!(accept(&s, &journal, &foreign)
        .unwrap_err()
        .to_string()
        .contains("settings this sweep does not have"));
    assert!(run_batch(&s, &budget, &[99])
        .unwrap_err()
        .to_string()
        .contains("job 99 does not exist"));
    let _ = std::fs::remove_file(&path);
}
