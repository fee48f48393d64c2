//! Tests of `goalrl::names` (`crates/goalrl/src/names.rs`).

use goalrl::names::*;

#[test]
fn fixes_list_every_name() {
    assert_eq!(one_of_names(&["x"]), "`x`");
    assert_eq!(one_of_names(&["a", "b", "c"]), "`a`, `b` or `c`");
    assert_eq!(keys(&[("a", 1), ("b", 2)]), ["a", "b"]);
}
