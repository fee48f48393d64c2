//! The goal layer: turning what the robot experienced into goals (Section 3 of the paper).
//!
//! - [`sart`] — the Simplified Adaptive Resonance Theory clustering;
//! - [`generate`](mod@generate) — experience gathering under a random policy, clustering into state and
//!   event goals, screening against the arena's geometry and bounds, descriptions in words,
//!   and matching generated goals to a catalog;
//! - [`opportunity`] — where in an arena a goal can be met, within ρ under the reward's own
//!   distance (the geometric opportunity map), where its sensor pattern can be read at all
//!   (for screening), and the paper's counting argument.
//!
//! This layer builds on [`crate::learn`] (environments, spaces, goals) and never the reverse.

pub mod generate;
pub mod opportunity;
pub mod regions;
pub mod relate;
pub mod rulegen;
pub mod sart;

pub use generate::{generate, Experience, GenerateParams};
pub use opportunity::{geometric_map, pattern_found, pattern_map, GeometricMap, Grid, WheelReach};
pub use sart::{Sart, SartParams};
