//! Tests of `goalrl::error` (`crates/goalrl/src/error.rs`).

use goalrl::error::*;

#[test]
fn a_full_disk_names_the_fix_and_the_resume() {
    // Issue 24, item 5: a full disk named the file but gave no fix.
    let e = Error::io(
        "out/journal.jsonl",
        std::io::Error::from(std::io::ErrorKind::StorageFull),
    )
    .to_string();
    assert!(
        e.contains("out/journal.jsonl") && e.contains("fix: free space") && e.contains("resumes"),
        "{e}"
    );
    let other = Error::io("x", std::io::Error::from(std::io::ErrorKind::NotFound)).to_string();
    assert!(!other.contains("free space"), "{other}");
}
