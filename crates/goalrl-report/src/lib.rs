//! goalrl's outputs as a library: every file a run writes, written the same way for every
//! front end. The command line (`goalrl run`, `reproduce`, `sweep`, `allgoal`) and the Python
//! package (`goalrl.run(..., out=...)`) call it; they add only their flags and their progress
//! display.
//!
//! - [`run`] — a run into an output folder from the validated experiments to the last file
//!   ([`run::run_into`]), and the writing of a finished run's outputs ([`run::write_outputs`]);
//! - [`outdir`] — the output folder: created, locked for one run at a time (on every platform:
//!   `flock` on Unix, `LockFileEx` on Windows), cleaned of what killed runs left, the only place
//!   output paths are built; also the lock of a journal that a Python sweep takes;
//! - [`report`] — the Markdown and HTML reports, built from `results.json`'s data;
//! - [`claims`] — the reports' section on the paper's claims, tested on the run's results;
//! - [`spaces`] — the report's comparison of state spaces and its two charts;
//! - [`verdict`] — the run's verdict in a sentence or two, and the legend of the tables' marks;
//! - [`figures`] — the figures drawn from the run's figure data, as SVG and PNG, with the facts
//!   of this run their captions carry;
//! - [`allgoal`] — the Section 6.2 comparison's report, results and charts;
//! - [`replays`] — the HTML report's replays of one recorded trial per figure-bearing row;
//! - [`files`] — atomic writes (a temporary, then a rename; never through a link);
//! - [`machine`] — the date and the machine, for the report's run details.
//!
//! Errors are [`goalrl::Error`]s: an output folder's problem names the parameter `out`
//! ([`goalrl::Error::Parameter`]), which each front end words its own way.

#![warn(missing_docs)]

pub mod allgoal;
pub mod claims;
pub mod figures;
pub mod files;
pub mod machine;
mod markup;
pub mod outdir;
pub mod replays;
pub mod report;
pub mod run;
pub mod spaces;
mod table;
pub mod verdict;

pub use outdir::OutDir;
pub use run::{run_into, write_outputs, Progress, Quiet, RunOptions};
