//! Figures drawn from a run's figure data ([`goalrl_repro::figures`]) and written as SVG and
//! PNG, with the facts of this run that their captions carry (steps drawn, map totals, how an
//! opportunity figure's two maps agree): the one place figures are drawn, for every front end
//! and for sweeps' charts.
//!
//! Titles inside the drawings are `<experiment> / <figure>`, so that a figure says whose it is
//! wherever it is copied; the caption is the report's.

use rayon::prelude::*;

use goalrl::{Error, Result};
use goalrl_draw as draw;
use goalrl_repro::experiment::Experiment;
use goalrl_repro::figures::{Figure, FigureData, MapComparison};
use goalrl_repro::outputs::FigureFile;

use crate::files::write_atomic;
use crate::outdir::OutDir;

/// The PNG of `svg`, the error naming `file`.
pub fn png_of(svg: &str, file: &str) -> Result<Vec<u8>> {
    draw::png(svg).map_err(|e| Error::Io {
        file: file.to_string(),
        message: format!("rasterising the figure: {e}"),
    })
}

/// Draws every figure (in parallel) and writes its SVG and PNG.
pub fn write_figures(dir: &OutDir, exps: &[Experiment], figures: &[Figure]) -> Result<Vec<Drawn>> {
    let drawn: Vec<Drawn> = figures.par_iter().map(|f| draw_figure(exps, f)).collect();
    drawn.par_iter().try_for_each(|d| -> Result<()> {
        write_atomic(&dir.path(&d.file.svg)?, d.svg.as_bytes())?;
        let png = png_of(&d.svg, &d.file.svg)?;
        write_atomic(&dir.path(&d.file.png)?, &png)
    })?;
    Ok(drawn)
}

/// A sweep's tables, and its summary drawn: one chart per swept field (SVG and PNG). Returns
/// the charts' `(file, SVG)` for the report (none when `results` are no sweep's).
pub fn write_sweep(dir: &OutDir, results: &goalrl_repro::results::Results) -> Result<Vec<(String, String)>> {
    let mut sweep_svgs: Vec<(String, String)> = Vec::new();
    if let Some(info) = &results.sweep {
        write_atomic(&dir.path("sweep.csv")?, info.points_csv(results).as_bytes())?;
        write_atomic(&dir.path("summary.csv")?, info.summary_csv().as_bytes())?;
        for chart in info.charts(results) {
            let title = format!("{} / {}: {} by {}", info.id, chart.field, chart.metric, chart.field);
            let svg = draw::sweep_svg(&title, &chart);
            let file = goalrl_repro::sweep::chart_file(&chart.field, "svg");
            write_atomic(&dir.path(&file)?, svg.as_bytes())?;
            let png = png_of(&svg, &file)?;
            write_atomic(&dir.path(goalrl_repro::sweep::chart_file(&chart.field, "png"))?, &png)?;
            sweep_svgs.push((file, svg));
        }
    }
    Ok(sweep_svgs)
}

/// The charts of the report's comparison of state spaces ([`crate::spaces`]), SVG and
/// PNG; returns their `(file, SVG)` (none when the run compares no spaces).
pub fn write_space_charts(
    dir: &OutDir,
    results: &goalrl_repro::results::Results,
    times: crate::spaces::Timings,
) -> Result<Vec<(String, String)>> {
    if results.spaces.is_empty() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    let charts = crate::spaces::charts(results, times);
    for (chart, (file, what)) in charts.iter().zip(crate::spaces::CHARTS) {
        let svg = draw::sweep_svg(&format!("{} by state space", capitalised(what)), chart);
        let svg_file = format!("{file}.svg");
        write_atomic(&dir.path(&svg_file)?, svg.as_bytes())?;
        write_atomic(&dir.path(format!("{file}.png"))?, &png_of(&svg, &svg_file)?)?;
        out.push((svg_file, svg));
    }
    Ok(out)
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// A drawn figure: its file names, its SVG text, and what the report says below it besides the
/// experiment file's caption (the run's own numbers: steps drawn, map totals).
pub struct Drawn {
    /// The figure's files.
    pub file: FigureFile,
    /// The SVG text.
    pub svg: String,
    /// Facts of this run for the caption.
    pub facts: String,
}

/// A figure's SVG and the facts of this run for its caption.
pub fn draw_figure(exps: &[Experiment], f: &Figure) -> Drawn {
    let e = &exps[f.experiment];
    let name = format!("{} / {}", e.spec.id, f.file.id);
    let (svg, facts) = match (&f.data, f.row) {
        (FigureData::Curves { panels }, row) => draw_curves(e, f, &name, panels, row.is_none()),
        (
            FigureData::Trajectory {
                points,
                ends,
                steps,
                long,
            },
            Some(ri),
        ) => {
            let ends = ends.as_deref().map(|(a, b)| (a, b));
            draw_trajectory(&name, &e.rows[ri], points, ends, *steps, *long)
        }
        (
            FigureData::Opportunity {
                geometric,
                rewarded,
                comparison,
            },
            Some(ri),
        ) => draw_opportunity(&name, &e.rows[ri], geometric, rewarded, comparison, (f.trials, f.steps)),
        (_, None) => unreachable!("only the learning-curve chart draws no single row"),
    };
    Drawn {
        file: f.file.clone(),
        svg,
        facts,
    }
}

/// Learning curves, SVG and facts: the experiment's chart of every row (`every_row`, titled by
/// the experiment) or a `[[figure]]`'s (titled by its caption).
fn draw_curves(
    e: &Experiment,
    f: &Figure,
    name: &str,
    panels: &[goalrl_repro::figures::CurvePanel],
    every_row: bool,
) -> (String, String) {
    let (trials, steps) = (f.trials, f.steps);
    let window = e.spec.curve_window;
    if every_row {
        let svg = draw::curves_svg(&titled(name, &e.spec.title), window, steps, trials, panels);
        let facts = format!(
            "One panel per row: the share of steps on which the row's reward was σ, in windows of {} steps; \
             line and band: mean ± sd over {trials} trials of {} steps (the band clipped to [0, 1]); dashed: \
             the random policy. Each panel has its own y scale, and is titled with the row's goal and meaning, \
             wrapped to two lines (the table gives every label in full).",
            goalrl_draw::thousands(window),
            goalrl_draw::thousands(steps)
        );
        (svg, facts)
    } else {
        let svg = draw::curves_svg(&titled(name, &f.caption), window, steps, trials, panels);
        let facts = format!(
            "Share of steps on which the reward was σ, in windows of {} steps; mean ± sd over {trials} \
             trials (the band clipped to [0, 1]); dashed: the random policy.",
            goalrl_draw::thousands(window)
        );
        (svg, facts)
    }
}

/// A row's recorded path (`steps` steps of trial 1, or of the long run), SVG and facts.
fn draw_trajectory(
    name: &str,
    row: &goalrl_repro::experiment::Row,
    points: &[[f32; 2]],
    ends: Option<(&goalrl_sim::RobotState, &goalrl_sim::RobotState)>,
    steps: u64,
    long: bool,
) -> (String, String) {
    let style = draw::TrajectoryStyle { steps: Some(steps) };
    let svg = draw::trajectory_svg_with(&row.sim, points, ends, &format!("{name}: row {}", row.name), &style);
    let which = if long { "one long run" } else { "trial 1" };
    let facts = format!(
        "Drawn: {which} of row {}, {} steps ({:.0} s of robot time) in `{}`. Colour is time, light blue at the \
         start to dark blue at the end; a path longer than {} arena widths is coloured over its last {} widths \
         only, the rest faint grey. Circles: the robot to scale at the start (green) and the end (red). Axes in \
         metres.",
        row.name,
        goalrl_draw::thousands(steps),
        steps as f64 * row.sim.params().dt,
        row.arena,
        draw::RECENT_WIDTHS,
        draw::RECENT_WIDTHS
    );
    (svg, facts)
}

/// A row's opportunity maps, SVG and facts: where the goal can be met, from the geometry and
/// the reward (`geometric`), beside where the learner received σ (`rewarded`, over `trials` of
/// `steps`), and how the two agree (`comparison`).
fn draw_opportunity(
    name: &str,
    row: &goalrl_repro::experiment::Row,
    geometric: &goalrl::goals::opportunity::GeometricMap,
    rewarded: &[f64],
    comparison: &MapComparison,
    (trials, steps): (u32, u64),
) -> (String, String) {
    let grid = &geometric.grid;
    let received: f64 = rewarded.iter().sum();
    let cm = grid.cell * 100.0;
    let unit_geo = "share of sampled poses within ρ of the goal".to_string();
    let unit_rew = format!("steps rewarded per {cm:.0} cm cell, {trials} trials");
    let title_rew = format!("where reward σ was received (row {})", row.name);
    let svg = draw::heatmaps_svg(
        &row.sim,
        grid,
        &format!("{name}: row {}", row.name),
        [
            draw::MapPanel {
                title: "where the goal can be met (within ρ, from the geometry)",
                unit: &unit_geo,
                values: &geometric.value,
                empty: "no pose is within ρ of the goal",
                decimals: 2,
            },
            draw::MapPanel {
                title: &title_rew,
                unit: &unit_rew,
                values: rewarded,
                empty: "no reward received in any trial",
                decimals: 0,
            },
        ],
        &agreement(comparison),
    );
    let on = match &row.reward {
        goalrl_repro::experiment::RowReward::Primitive(p) => p.view().on().as_str().replace('-', " "),
        goalrl_repro::experiment::RowReward::Compound(_) => {
            unreachable!("validated: an opportunity map draws a goal row")
        }
    };
    let state = match geometric.speed_buckets {
        1 => String::new(),
        k => format!(
            ", and with one speed bucket in {k} (the paper's convention) the chance of the goal state is {:.4}%",
            100.0 * geometric.state_probability
        ),
    };
    let facts = format!(
        "Left, from the geometry and the reward: per {cm:.0} cm cell, the share of sampled poses (3 × 3 \
         positions in the cell, {} headings over the whole circle) at which the robot, with the wheel speeds \
         its actions reach nearest the goal's, would be within ρ of the goal (Equation 4, on the {on} as the \
         rewards are; the sensors as the simulator reads them there). A match is possible at {} of the {} \
         headings; over the arena {:.3}% of the poses match{}. Right, what the learner received: {} rewarded \
         steps in {trials} trials of {} steps. {}. Axes in metres; blank cells: 0.",
        geometric.headings,
        geometric.possible_headings,
        geometric.headings,
        100.0 * geometric.coverage,
        state,
        goalrl_draw::thousands(received as u64),
        goalrl_draw::thousands(steps),
        agreement(comparison)
    );
    (svg, facts)
}

/// How an opportunity figure's maps agree, in words: the two shares of [`MapComparison`] with
/// the cell counts they are shares of (the caption's last sentence and the figure's note).
pub fn agreement(c: &MapComparison) -> String {
    let cells = |n: u64| format!("{} cell{}", goalrl_draw::thousands(n), if n == 1 { "" } else { "s" });
    let received = match (c.rewarded_predicted_pct, c.rewarded_steps_predicted_pct) {
        (Some(p), Some(st)) => format!(
            "Of the {} where σ was received, the geometry predicts {p:.1}% ({st:.1}% of the rewarded steps)",
            cells(c.rewarded_cells)
        ),
        _ => "σ was received in no cell".to_string(),
    };
    let predicted = match c.predicted_rewarded_pct {
        Some(p) => format!(
            "σ was received in {p:.1}% of the {} it predicts",
            cells(c.predicted_cells)
        ),
        None => "the geometry predicts no cell".to_string(),
    };
    format!("{received}; {predicted}")
}

/// `name: text`, or `name` alone when there is no text.
fn titled(name: &str, text: &str) -> String {
    match text.trim() {
        "" => name.to_string(),
        t => format!("{name}: {t}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_agreement_reads_both_shares_and_says_when_one_has_nothing_to_count() {
        let c = MapComparison {
            cells: 4,
            predicted_cells: 3,
            rewarded_cells: 2,
            both_cells: 1,
            rewarded_predicted_pct: Some(50.0),
            predicted_rewarded_pct: Some(100.0 / 3.0),
            rewarded_steps_predicted_pct: Some(75.0),
            coverage_pct: 21.875,
            state_pct: 2.4,
        };
        assert_eq!(
            agreement(&c),
            "Of the 2 cells where σ was received, the geometry predicts 50.0% (75.0% of the rewarded steps); \
             σ was received in 33.3% of the 3 cells it predicts"
        );
        let none = MapComparison {
            rewarded_cells: 0,
            predicted_cells: 0,
            rewarded_predicted_pct: None,
            predicted_rewarded_pct: None,
            rewarded_steps_predicted_pct: None,
            ..c
        };
        assert_eq!(
            agreement(&none),
            "σ was received in no cell; the geometry predicts no cell"
        );
    }
}
