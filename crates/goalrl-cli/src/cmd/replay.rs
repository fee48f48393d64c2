//! `goalrl replay`: one trial of one row re-run and recorded step by step
//! ([`goalrl_repro::replay`]), written as an animated SVG for slides, an HTML page with
//! play/pause and a time slider, or the recording as JSON — chosen by `--out`'s extension.
//! The budget flags are `goalrl run`'s, so that the trial replayed is the very trial of a run
//! with the same flags; `--check` compares it with that run's `results.json`.

use anyhow::{anyhow, bail, Context, Result};
use std::path::{Path, PathBuf};

use goalrl_repro::experiment::{BudgetOverrides, Experiment, Policy, TrialId};
use goalrl_repro::replay::{self, Keep, ReplayOptions, DEFAULT_FRAMES};

use crate::util::{flagged, thousands, write_atomic};

/// `goalrl replay`'s flags.
#[derive(clap::Args)]
pub struct ReplayArgs {
    /// An experiment TOML file, or a built-in id.
    #[arg(
        value_name = "EXPERIMENT",
        help = format!("Experiment TOML file, or a built-in id: {}", goalrl_repro::builtin::experiment_ids().join(", "))
    )]
    experiment: String,
    /// The row to replay: a goal id (G1) or a `[[row]]`'s name.
    #[arg(long)]
    row: String,
    /// Which trial: 1 (the first) up to the row's trials, or `long` for the long run of a
    /// trajectory figure.
    #[arg(long, default_value = "1")]
    trial: String,
    /// Replay the random-policy baseline's walk instead of the learner.
    #[arg(long)]
    random: bool,
    /// The budget of `goalrl run --quick` (2 trials x 2,000 steps, long runs of 4,000).
    #[arg(long)]
    quick: bool,
    /// Trials per row (overrides the file and --quick), as the run's.
    #[arg(long)]
    trials: Option<u32>,
    /// Steps per trial (overrides the file and --quick), as the run's.
    #[arg(long)]
    steps: Option<u64>,
    /// Keep only the last N steps of the trial.
    #[arg(long, value_name = "N")]
    last: Option<u64>,
    /// A frame every K steps (default: the fewest that keep at most --frames frames).
    #[arg(long, value_name = "K")]
    every: Option<u64>,
    /// At most this many frames (30 are shown a second).
    #[arg(long, default_value_t = DEFAULT_FRAMES)]
    frames: u64,
    /// Check the trial against a run's results.json (the same experiment and budget).
    #[arg(long, value_name = "RESULTS_JSON")]
    check: Option<PathBuf>,
    /// Output: `.svg` (an animated SVG), `.html` (a page with play/pause and a time slider) or
    /// `.json` (the recording).
    #[arg(long)]
    out: PathBuf,
}

/// What `--out` asks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Format {
    Svg,
    Html,
    Json,
}

impl Format {
    fn of(out: &Path) -> Result<Self> {
        let ext = out.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        Ok(match ext.as_deref() {
            Some("svg") => Format::Svg,
            Some("html" | "htm") => Format::Html,
            Some("json") => Format::Json,
            _ => bail!(
                "--out {}: not a replay's file name; fix: end it in .svg (an animated SVG), .html (a page with \
                 play/pause and a time slider) or .json (the recording)",
                out.display()
            ),
        })
    }
}

/// The trial `--trial` names.
fn trial(text: &str) -> Result<TrialId> {
    if text == "long" {
        return Ok(TrialId::Long);
    }
    match text.parse::<u32>() {
        Ok(n) if n >= 1 => Ok(TrialId::Chain(n - 1)),
        _ => bail!("--trial {text}: not a trial; fix: give 1 for the first trial, 2 for the second, …, or `long`"),
    }
}

/// Runs `goalrl replay`.
pub fn run(args: ReplayArgs) -> Result<()> {
    let format = Format::of(&args.out)?;
    let opts = ReplayOptions {
        trial: trial(&args.trial)?,
        policy: if args.random { Policy::Random } else { Policy::Learner },
        keep: Keep {
            last: args.last,
            every: args.every,
            max_frames: args.frames,
        },
    };
    let mut budget = if args.quick {
        BudgetOverrides::QUICK
    } else {
        BudgetOverrides::default()
    };
    budget.trials = args.trials.or(budget.trials);
    budget.steps = args.steps.or(budget.steps);
    let e = Experiment::load(&args.experiment)?;
    let rec = replay::record(&e, &args.row, &budget, &opts)?;
    if let Some(path) = &args.check {
        check(&rec, path)?;
    }
    let text = match format {
        Format::Svg => goalrl_draw::replay_svg(&rec),
        Format::Html => goalrl_draw::replay_page(&rec),
        Format::Json => serde_json::to_string(&rec)? + "\n",
    };
    write_atomic(&args.out, text.as_bytes()).map_err(|e| flagged("--out", e))?;
    eprintln!(
        "wrote {} ({} bytes): {} {} {}, {} frames of {} steps, M2 = {}",
        args.out.display(),
        thousands(text.len() as u64),
        rec.experiment,
        rec.row,
        rec.trial_label(),
        thousands(rec.frames.len() as u64),
        thousands(rec.steps),
        rec.metrics.m2
    );
    Ok(())
}

/// `--check`: the recording's metrics against `path`'s (a results.json).
fn check(rec: &replay::Recording, path: &Path) -> Result<()> {
    let bytes = goalrl_repro::files::read_bounded(
        path,
        "results.json",
        goalrl_repro::files::MAX_RESULTS_BYTES,
        "give the results.json of a goalrl run",
    )
    .map_err(|e| flagged("--check", e.into()))?;
    let results: goalrl_repro::results::Results = serde_json::from_slice(&bytes)
        .with_context(|| format!("--check {}: not a results.json goalrl wrote", path.display()))?;
    rec.agrees_with_results(&results)
        .map_err(|e| anyhow!("--check {}: {e}", path.display()))?;
    eprintln!(
        "checked: M1-M7 of {} {} {} are those of {}",
        rec.experiment,
        rec.row,
        rec.trial_label(),
        path.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trials_and_formats_are_read_or_refused_with_the_fix() {
        assert_eq!(trial("1").unwrap(), TrialId::Chain(0));
        assert_eq!(trial("long").unwrap(), TrialId::Long);
        for bad in ["0", "-1", "first", ""] {
            let e = trial(bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--trial {bad}:")) && e.contains("fix:"), "{e}");
        }
        assert!(Format::of(Path::new("a/b.SVG")).is_ok_and(|f| f == Format::Svg));
        assert!(Format::of(Path::new("x.htm")).is_ok_and(|f| f == Format::Html));
        let e = Format::of(Path::new("x.png")).err().unwrap().to_string();
        assert!(e.contains("--out x.png") && e.contains(".svg"), "{e}");
    }

    #[test]
    fn a_bad_row_is_refused_with_the_closest_and_every_row() {
        let e = Experiment::load("table1-maintenance").unwrap();
        let err = replay::record(&e, "G99", &BudgetOverrides::QUICK, &ReplayOptions::default()).unwrap_err();
        // As the command line prints it (main: `util::worded`).
        let err = crate::util::worded(&anyhow::Error::from(err));
        assert!(
            err.starts_with("--row G99: experiment `table1-maintenance` has no such row (did you mean `G9`?)"),
            "{err}"
        );
        assert!(err.contains("fix: give one of its rows: `G1`, `G2`"), "{err}");
    }
}
