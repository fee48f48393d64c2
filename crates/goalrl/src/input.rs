//! Checks of user input shared by every loader (catalogs, rule sets, experiments): names that
//! become file names, words that are drawn into SVG and HTML, and numbers the learner can hold.
//!
//! Each check returns the library's [`Error::Invalid`] naming the
//! origin, the field and the fix; the limits are listed with their reasons in `docs/LIMITS.md`.

use goalrl_sim::input::{check_id, check_text, ID_FIX, TEXT_FIX};

use crate::error::{Error, Result};

/// The largest |σ|, |φ| and |q_init|.
pub const MAX_REWARD: f64 = 1e24;
/// Steps of experience goal generation gathers (held in memory: 16 bytes per attribute and step).
pub const MAX_GENERATE_STEPS: u64 = 5_000_000;
/// Steps of `goalrl sim` (about 100 bytes written a step).
pub const MAX_SIM_STEPS: u64 = 100_000_000;

/// [`is_file_name`]'s rule, for messages.
pub const FILE_NAME_RULE: &str = "letters, digits, `-`, `_` and `.`, not starting or ending with `.`";

/// Whether `s` can be used as a file name on every common file system without quoting: letters,
/// digits, `-`, `_` and `.`, not empty, not starting with `.` (so neither hidden nor `..`) and not
/// ending with one (Windows drops a trailing dot: `x.` would be `x`).
pub fn is_file_name(s: &str) -> bool {
    !s.is_empty()
        && !s.starts_with('.')
        && !s.ends_with('.')
        && s.chars().all(|c| c.is_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// An id that names an output file (a row, an experiment, a figure, a goal).
pub fn name(origin: &str, field: impl Into<String>, value: &str) -> Result<()> {
    check_id(value)
        .and_then(|()| {
            // A name becomes a file: a trailing dot is refused too (Windows drops it).
            if is_file_name(value) {
                Ok(())
            } else {
                Err(format!("`{value}` ends with a dot"))
            }
        })
        .map_err(|p| Error::invalid(origin, field, format!("{p}, so it is not a plain file name"), ID_FIX))
}

/// Words drawn into SVG or HTML (titles, captions, descriptions).
pub fn text(origin: &str, field: impl Into<String>, value: &str) -> Result<()> {
    check_text(value).map_err(|p| Error::invalid(origin, field, p, TEXT_FIX))
}

/// Checks a number stored in the `f32` Q-table (σ, φ, q_init) against [`MAX_REWARD`].
pub fn reward_number(origin: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v.abs() <= MAX_REWARD {
        return Ok(());
    }
    Err(Error::invalid(
        origin,
        field,
        format!(
            "is {v:e}, beyond the ±1e24 the learner can hold (its Q-table is f32, ±3.4e38, and \
             a trial adds up to 1e11 rewards)"
        ),
        "give a finite number within ±1e24 (the paper uses σ = 1, φ = −1)",
    ))
}
