//! The criterion benchmarks of goalrl, in `benches/`: no code of their own here.
//!
//! - `sim`: the simulator's step in the paper's arenas and the geometry primitives behind its
//!   hand-rolled ray casts (`cargo bench -p goalrl-bench --bench sim`);
//! - `learn`: one trial of Dyna-Q (n = 25), the inner loop of every experiment;
//! - `sart`: SART clustering of 10⁶ experience vectors at two vigilances;
//! - `allgoal`: the all-goal learner's speed and memory.
//!
//! They live in a crate of their own, outside the workspace's default members, so that
//! `cargo test --release` does not compile criterion and its dependencies for test targets that
//! never use it. `goalrl bench` measures the same workloads from the command line; figures and
//! methods are in `docs/PERFORMANCE.md`.
