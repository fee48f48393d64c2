//! # goalrl-sim
//!
//! A fast, deterministic 2D simulator of the e-puck robot, built for learning experiments that
//! need millions of steps: a differential-drive disc with a motor model and wheel encoders, eight
//! IR proximity sensors (ray cast, Webots lookup table, binary reading), three ground sensors,
//! collisions that slide, and arenas described as data. It knows nothing of rewards or learning.
//!
//! ```
//! use goalrl_sim::{Arena, EpuckParams, Simulator};
//! use rand::SeedableRng;
//!
//! let sim = Simulator::new(Arena::preset("open-5m")?, EpuckParams::default())?;
//! let mut rng = goalrl_sim::SimRng::seed_from_u64(7);
//! let mut robot = sim.initial_state();
//! for _ in 0..100 {
//!     sim.step(&mut robot, 3.0, 3.0, &mut rng); // left, right wheel targets, rad/s
//! }
//! assert!(robot.x > 2.5); // drove forward along +x from the centre
//! # Ok::<(), goalrl_sim::SimError>(())
//! ```

#![warn(missing_docs)]

pub mod arena;
// Public for its tests only (tests/integration/broad.rs, sim.rs): not part of the API, hidden
// from the docs.
#[doc(hidden)]
pub mod broad;
pub mod error;
pub mod geometry;
pub mod input;
pub mod memo;
pub mod params;
pub mod sim;

pub use arena::{Arena, ArenaSpec, Track, PRESETS};
pub use error::SimError;
pub use geometry::{wrap_angle, Circle, Segment, Vec2};
pub use params::{EpuckParams, IrMount, IrParams, MotorModel, MotorParams};
pub use sim::{arc, Heading, Readings, RobotState, Simulator, Wheel, LEFT, RIGHT};

/// The project's one random generator: xoshiro256++ from `rand_xoshiro`, pinned by version so
/// that seeded runs stay bit-identical. The simulator is the lowest layer, so the type is
/// defined here; the learning crate's `goalrl::rng::Rng` is this same type under another name
/// (an alias, not a second generator), and its seeding helpers and golden-value test cover it.
pub type SimRng = rand_xoshiro::Xoshiro256PlusPlus;

/// The `rand` crate of [`Simulator::step`]'s generator bound (`rand::Rng`) and of
/// [`SimRng`]'s seeding (`rand::SeedableRng`), re-exported so that callers need no matching
/// `rand` of their own.
pub use rand;
