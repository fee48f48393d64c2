//! Tests of `goalrl::learn::model` (`crates/goalrl/src/learn/model.rs`).

use goalrl::learn::model::*;

#[test]
fn a_row_holding_nan_still_gives_an_action() {
    // Before: `greedy` found no action equal to the NaN maximum and panicked.
    assert_eq!(greedy_nan(&[f32::NAN, 1.0, 3.0, f32::NAN, 2.0]), 2);
    assert_eq!(greedy_nan(&[f32::NAN; 5]), 0);
    let mut rng = goalrl::rng::rng(1);
    assert_eq!(greedy(&[f32::NAN, 0.5, f32::NAN, 0.1, 0.0], &mut rng), 1);
    assert!(greedy(&[f32::NAN; 5], &mut rng) < 5);
}

#[test]
fn the_bit_table_agrees_with_the_bit_loop() {
    for m in 0..256u64 {
        for k in 0..m.count_ones() {
            assert_eq!((POSITIONS[m as usize] >> (3 * k) & 7) as usize, nth_set_bit(m, k));
        }
    }
}

#[test]
fn the_model_keeps_the_last_entry_and_the_actions_taken() {
    let mut m: Model<f32> = Model::new(Planning::UniformPairs, 10, 3, 4);
    let mut rows = 0;
    let i = m.id(7, || rows += 1);
    assert_eq!((i, m.id(7, || rows += 1), m.id(2, || rows += 1)), (0, 0, 1));
    assert_eq!(rows, 2, "rows added once per new state");
    assert_eq!(m.mask(i), 0);
    m.record(i, 2, Entry { payload: 1.0, next: 0 });
    m.record(
        i,
        2,
        Entry {
            payload: -1.0,
            next: TERMINAL,
        },
    );
    m.record(i, 0, Entry { payload: 0.5, next: 0 });
    assert_eq!(m.mask(i), 0b101);
    let e = m.entry(2);
    assert_eq!((e.payload, e.next), (-1.0, TERMINAL));
    assert_eq!(m.pairs, vec![2, 0], "each pair once, in order of first observation");
    assert_eq!(m.entry(1).next, UNSEEN);
    m.clear();
    assert_eq!((m.states_seen(), m.lookup(7)), (0, None));
    assert_eq!(m.id(2, || {}), 0, "ids start again from 0");
}

#[test]
fn planning_samples_only_observed_entries() {
    for planning in [Planning::Book, Planning::UniformPairs] {
        let mut m: Model<f32> = Model::new(planning, 100, 5, 8);
        for s in [3u64, 50, 99] {
            let i = m.id(s, || {});
            m.record(i, (s % 5) as usize, Entry { payload: 0.0, next: i });
        }
        let observed: Vec<usize> = [3u64, 50, 99]
            .iter()
            .map(|&s| m.lookup(s).unwrap() as usize * 5 + (s % 5) as usize)
            .collect();
        let mut rng = goalrl::rng::rng(9);
        let mut out = Vec::new();
        m.sample_into::<5>(&mut out, 300, &mut rng);
        assert!(out.iter().all(|&k| observed.contains(&(k as usize))), "{planning:?}");
        for k in &observed {
            assert!(out.contains(&(*k as u32)), "{planning:?}: {k} never drawn");
        }
    }
}
