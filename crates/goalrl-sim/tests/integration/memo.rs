//! Tests of `goalrl_sim::memo` (`crates/goalrl-sim/src/memo.rs`).

use goalrl_sim::memo::*;

#[test]
fn a_value_is_made_once_and_the_oldest_goes_first() {
    let memo: Memo<u32, String> = Memo::new(2);
    let made = std::cell::Cell::new(0);
    let make = |k: u32| {
        made.set(made.get() + 1);
        Ok::<_, ()>(format!("v{k}"))
    };
    assert_eq!(memo.get_or_try(1, || make(1)), Ok("v1".into()));
    assert_eq!(memo.get_or_try(1, || make(1)), Ok("v1".into()));
    assert_eq!(made.get(), 1, "the second ask was made again");
    memo.get_or_try(2, || make(2)).unwrap();
    memo.get_or_try(3, || make(3)).unwrap();
    assert_eq!(memo.len(), 2);
    assert_eq!(made.get(), 3);
    // 1 was the oldest: dropped, so made again; 3 is still kept.
    memo.get_or_try(3, || make(3)).unwrap();
    assert_eq!(made.get(), 3);
    memo.get_or_try(1, || make(1)).unwrap();
    assert_eq!(made.get(), 4);
}

#[test]
fn an_error_is_returned_and_nothing_kept() {
    let memo: Memo<u32, u32> = Memo::new(4);
    assert_eq!(memo.get_or_try(7, || Err("no")), Err("no"));
    assert!(memo.is_empty());
    assert_eq!(memo.get_or_try(7, || Ok::<_, &str>(70)), Ok(70));
    assert_eq!(memo.len(), 1);
}
