//! Tests of `goalrl_repro::files` (`crates/goalrl-repro/src/files.rs`).

use goalrl_repro::files::*;
use std::fs::File;
use std::io::Write;
use std::path::Path;

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("goalrl-files-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn folders_and_devices_are_refused_by_kind() {
    let d = dir("kinds");
    let e = read_bounded(&d, "results.json", 10, "x").unwrap_err().to_string();
    assert!(e.contains("a folder") && e.contains("fix"), "{e}");
    #[cfg(unix)]
    {
        let e = read_bounded(Path::new("/dev/zero"), "the journal", 10, "x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a regular file"), "{e}");
    }
}

#[cfg(unix)]
#[test]
fn links_are_not_followed() {
    let d = dir("link");
    let target = d.join("target.json");
    std::fs::write(&target, b"{}").unwrap();
    let link = d.join("results.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let e = read_bounded(&link, "results.json", 10, "x").unwrap_err().to_string();
    assert!(e.contains("symbolic link") && e.contains("fix"), "{e}");
}

#[cfg(target_os = "linux")]
#[test]
fn a_fifo_does_not_block() {
    let d = dir("fifo");
    let p = d.join("journal.jsonl");
    let ok = std::process::Command::new("mkfifo").arg(&p).status();
    if !ok.is_ok_and(|s| s.success()) {
        return; // no mkfifo here
    }
    let e = read_bounded(&p, "the journal", 10, "x").unwrap_err().to_string();
    assert!(e.contains("FIFO"), "{e}");
}

#[test]
fn sizes_are_bounded() {
    let d = dir("size");
    let p = d.join("results.json");
    std::fs::write(&p, b"0123456789ab").unwrap();
    assert!(read_bounded(&p, "results.json", 12, "x").is_ok());
    let e = read_bounded(&p, "results.json", 11, "give another output folder")
        .unwrap_err()
        .to_string();
    assert!(e.contains("limit") && e.contains("give another output folder"), "{e}");
}

#[test]
fn journal_lines_stop_at_a_partial_line_and_refuse_a_huge_one() {
    let d = dir("lines");
    let p = d.join("journal.jsonl");
    std::fs::write(&p, b"a\nbc\npartial").unwrap();
    let mut seen = Vec::new();
    let f = File::open(&p).unwrap();
    let complete = journal_lines(&f, &p, |l| seen.push(l.to_vec())).unwrap();
    assert_eq!(seen, vec![b"a".to_vec(), b"bc".to_vec()]);
    assert_eq!(complete, 5);
    // A sparse file of zeros longer than a line may be: refused at the first line, having
    // held at most one line in memory.
    let f = File::create(&p).unwrap();
    f.set_len(MAX_JOURNAL_LINE as u64 + 10).unwrap();
    let f = File::open(&p).unwrap();
    let e = journal_lines(&f, &p, |_| panic!("no line")).unwrap_err().to_string();
    assert!(e.contains("line 1") && e.contains("not a journal"), "{e}");
    // Over the whole limit: refused by size, before reading.
    let mut f = File::create(&p).unwrap();
    f.write_all(b"x\n").unwrap();
    f.set_len(MAX_JOURNAL_BYTES + 1).unwrap();
    let f = File::open(&p).unwrap();
    let e = journal_lines(&f, &p, |_| panic!("not read")).unwrap_err().to_string();
    assert!(e.contains("1024 MiB") && e.contains("shard K/N"), "{e}");
    std::fs::remove_file(&p).unwrap();
}
