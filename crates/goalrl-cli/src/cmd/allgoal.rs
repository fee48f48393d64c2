//! `goalrl allgoal CONFIG --out DIR`: the Section 6.2 comparison (all goals learned at once, goal
//! selection strategies against the paper's protocol) and its report: `results.json`,
//! `report.md`, `report.html` (the same text with the figures inline), `figures/*.svg` and `.png`.
//!
//! The computation is `goalrl_repro::allgoal`; this module draws and writes. The charts are
//! drawn here, with `draw`'s tick and escaping helpers, because the learning-curve chart of
//! `draw::curves_svg` shows one learner per panel and these compare several.

/// What `goalrl allgoal` writes into its `--out`.
const ALLGOAL_FILES: [&str; 9] = [
    "results.json",
    "report.md",
    "report.html",
    "figures/mastered.svg",
    "figures/mastered.png",
    "figures/competence.svg",
    "figures/competence.png",
    "figures/pursuit.svg",
    "figures/pursuit.png",
];

use anyhow::{bail, Result};
use std::fmt::Write as _;
use std::path::PathBuf;

use goalrl_repro::allgoal::{AllGoalConfig, Comparison};

use goalrl_draw::{esc, ticks};

/// The `allgoal` subcommand's flags.
#[derive(clap::Args)]
pub struct AllGoalArgs {
    /// The comparison's config (e.g. experiments/extensions/all-goal.toml).
    pub config: PathBuf,
    /// Output directory (created; locked while the run lasts; its files are replaced).
    #[arg(long, default_value = "out-allgoal")]
    pub out: PathBuf,
    /// A small budget for testing: 2,000 steps per goal, one repeat, short tests.
    #[arg(long)]
    pub quick: bool,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Colours of the strategies, in order.
const COLOURS: [&str; 8] = [
    "#222222", "#1f5fa8", "#6aa7e0", "#8c8c8c", "#d9480f", "#2b8a3e", "#9c36b5", "#e8590c",
];

/// Runs the comparison and writes its outputs.
pub fn execute(args: &AllGoalArgs) -> Result<()> {
    if args.threads == Some(0) {
        bail!("--threads 0: no thread to run on; fix: give at least one thread, or omit --threads for one per core");
    }
    if let Some(n) = args.threads {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        let max = crate::cmd::run::THREADS_PER_CORE * cores;
        if n > max {
            bail!("--threads {n}: at most {max} on this machine ({cores} cores); results do not depend on it; fix: omit --threads or give at most {max}");
        }
    }
    let origin = args.config.display().to_string();
    let cfg = AllGoalConfig::read(&args.config)?;
    let cfg = if args.quick { cfg.quick() } else { cfg };
    let prepared = cfg.prepare(&origin, args.config.parent())?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()?;
    // Checked config first, then the folder: locked for this run (one run per folder, as for
    // `run` and `reproduce`).
    let dir = crate::outdir::OutDir::lock(&args.out)?;
    dir.check_planned(ALLGOAL_FILES)?;
    let runs = prepared.config.strategy.len() * prepared.config.repeats as usize;
    eprintln!(
        "allgoal: {} goals, {} real steps per run, {} runs",
        prepared.total_steps() / prepared.config.steps_per_goal,
        goalrl_draw::thousands(prepared.total_steps()),
        runs
    );
    let start = std::time::Instant::now();
    let result = pool.install(|| prepared.run(&|d, n| eprintln!("  run {d}/{n} done")))?;
    let wall = start.elapsed().as_secs_f64();
    let figures_dir = dir.path("figures")?;
    std::fs::create_dir_all(&figures_dir)
        .map_err(|e| crate::outdir::out_error(&args.out, "create its figures folder", &e))?;
    let json = serde_json::to_string_pretty(&result)?;
    crate::util::write_atomic(&dir.path("results.json")?, json.as_bytes())?;
    // The files are those of ALLGOAL_FILES, checked before the runs.
    let figures = [
        ("mastered.svg", mastered_svg(&result)),
        ("competence.svg", competence_svg(&result)),
        ("pursuit.svg", pursuit_svg(&result)),
    ];
    for (name, svg) in &figures {
        let path = figures_dir.join(name);
        crate::util::write_atomic(&path, svg.as_bytes())?;
        crate::util::write_atomic(&path.with_extension("png"), &goalrl_draw::png(svg)?)?;
    }
    let md = report_md(&result);
    crate::util::write_atomic(&dir.path("report.md")?, md.as_bytes())?;
    crate::util::write_atomic(
        &dir.path("report.html")?,
        report_html(&result, &md, &figures).as_bytes(),
    )?;
    println!("{}", summary_table(&result));
    eprintln!(
        "wrote {} (report.md, report.html, results.json, figures/) in {wall:.1} s",
        args.out.display()
    );
    Ok(())
}

fn k(steps: u64) -> String {
    if steps >= 1000 && steps % 1000 == 0 {
        format!("{}k", steps / 1000)
    } else {
        goalrl_draw::thousands(steps)
    }
}

/// The per-strategy summary: goals mastered, when, time on invalid goals.
fn summary_table(c: &Comparison) -> String {
    let mut s = String::from(
        "| strategy | goals mastered (all repeats) | per repeat | median step of mastery | last goal mastered at | budget on invalid goals |\n|---|---|---|---|---|---|\n",
    );
    for st in &c.strategies {
        let mut at: Vec<u64> = st.mastered_at.iter().flatten().copied().collect();
        at.sort_unstable();
        let median = at.get(at.len().saturating_sub(1) / 2).map_or("-".into(), |&v| k(v));
        let last = at.last().map_or("-".into(), |&v| k(v));
        let per: Vec<String> = st.mastered_per_repeat.iter().map(|n| n.to_string()).collect();
        let _ = writeln!(
            s,
            "| {} | {} of {} | {} | {} | {} | {:.1}% |",
            st.name,
            st.mastered,
            c.goals.len(),
            per.join(", "),
            median,
            last,
            100.0 * st.invalid_share
        );
    }
    s
}

/// The report in markdown.
fn report_md(c: &Comparison) -> String {
    let cfg = &c.config;
    let mut s = String::new();
    let _ = writeln!(s, "# {}\n", if c.title.is_empty() { &c.id } else { &c.title });
    let _ = writeln!(
        s,
        "{} goals, a budget of {} real steps per run ({} per goal, the paper's protocol), {} repeat(s) per strategy, seed {}. \
         Competence: each goal's greedy policy, no learning, {} steps from each of {} start poses, tested every {} steps; \
         metric: maintenance {}, approach {}, avoidance {}, achievement {}. **Mastered:** the test runs beat the random \
         policy's by a one-sided Welch's t-test (p < 0.05) and their mean exceeds the random policy's by at least M1 {}, M5 {}, M2 {}; \
         \"mastered at\" is the first test from which it stays mastered to the end (on all the repeats' runs). Planning: {:?}, n = {}.\n",
        c.goals.len(),
        goalrl_draw::thousands(c.total_steps),
        goalrl_draw::thousands(cfg.steps_per_goal),
        cfg.repeats,
        cfg.seed,
        cfg.competence.test_steps,
        c.poses.len(),
        goalrl_draw::thousands(cfg.competence.every),
        cfg.competence.metrics.maintenance,
        cfg.competence.metrics.approach,
        cfg.competence.metrics.avoidance,
        cfg.competence.metrics.achievement,
        cfg.mastery.gap_m1,
        cfg.mastery.gap_m5,
        cfg.mastery.gap_m2,
        cfg.plan_for,
        cfg.learner.planning_steps,
    );
    s.push_str("## Summary\n\n");
    s.push_str(&summary_table(c));
    s.push_str("\n![goals mastered against real steps](figures/mastered.svg)\n\n");
    s.push_str("## Per goal: step at which it is mastered (- : not mastered at the end)\n\n");
    s.push_str("| goal | type | metric | valid | random |");
    for st in &c.strategies {
        let _ = write!(s, " {} |", st.name);
    }
    s.push_str("\n|---|---|---|---|---|");
    for _ in &c.strategies {
        s.push_str("---|");
    }
    s.push('\n');
    let last = c.test_steps.len() - 1;
    for (g, info) in c.goals.iter().enumerate() {
        let valid = match info.valid {
            Some(true) => "yes",
            Some(false) => "no",
            None => "?",
        };
        let _ = write!(
            s,
            "| {} | {} | {} | {} | {:.2} |",
            info.id,
            info.reward.as_str(),
            info.metric,
            valid,
            c.random[g]
        );
        for st in &c.strategies {
            let at = st.mastered_at[g].map_or("-".into(), k);
            let _ = write!(s, " {at} ({:.2}) |", st.competence[last][g]);
        }
        s.push('\n');
    }
    s.push_str("\nIn brackets: the final competence (mean over the repeats).\n\n");
    s.push_str("![competence against real steps, per goal](figures/competence.svg)\n\n");
    s.push_str("## Where the time went\n\nShare of the budget spent pursuing each goal.\n\n");
    s.push_str("![share of the budget per goal](figures/pursuit.svg)\n");
    s
}

/// The same report as one HTML file, the figures inline.
fn report_html(c: &Comparison, md: &str, figures: &[(&str, String)]) -> String {
    let mut body = String::new();
    let mut in_table = false;
    for line in md.lines() {
        if in_table && !line.starts_with('|') {
            body.push_str("</table>\n");
            in_table = false;
        }
        if let Some(h) = line.strip_prefix("# ") {
            let _ = writeln!(body, "<h1>{}</h1>", esc(h));
        } else if let Some(h) = line.strip_prefix("## ") {
            let _ = writeln!(body, "<h2>{}</h2>", esc(h));
        } else if line.starts_with("|---") {
            continue;
        } else if let Some(row) = line.strip_prefix('|') {
            if !in_table {
                body.push_str("<table>\n");
                in_table = true;
            }
            body.push_str("<tr>");
            for cell in row.trim_end_matches('|').split('|') {
                let _ = write!(body, "<td>{}</td>", esc(cell.trim()));
            }
            body.push_str("</tr>\n");
            continue;
        } else if let Some(rest) = line.strip_prefix("![") {
            let file = rest.split("](figures/").nth(1).unwrap_or("").trim_end_matches(')');
            if let Some((_, svg)) = figures.iter().find(|(n, _)| *n == file) {
                let _ = writeln!(body, "<figure>{svg}</figure>");
            }
        } else if !line.is_empty() {
            let text = esc(line);
            let mut bold = String::new();
            for (i, part) in text.split("**").enumerate() {
                if i % 2 == 1 {
                    let _ = write!(bold, "<b>{part}</b>");
                } else {
                    bold.push_str(part);
                }
            }
            let _ = writeln!(body, "<p>{bold}</p>");
        }
    }
    if in_table {
        body.push_str("</table>\n");
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>body{{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}}table{{border-collapse:collapse;font-size:13px}}td{{border:1px solid #ccc;padding:2px 6px}}figure{{margin:1em 0}}</style></head><body>\n{body}</body></html>\n",
        esc(&c.id)
    )
}

fn svg_header(s: &mut String, w: f64, h: f64) {
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="#fff"/>"##
    );
}

fn legend(s: &mut String, c: &Comparison, x0: f64, y: f64, random: bool) {
    let mut x = x0;
    for (i, st) in c.strategies.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="12" fill="#222">{}</text>"##,
            x + 20.0,
            COLOURS[i % COLOURS.len()],
            x + 25.0,
            y + 4.0,
            esc(&st.name)
        );
        x += 35.0 + 7.0 * st.name.len() as f64;
    }
    if random {
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#555" stroke-dasharray="5 3"/><text x="{:.1}" y="{:.1}" font-size="12" fill="#222">random policy</text>"##,
            x + 20.0,
            x + 25.0,
            y + 4.0
        );
    }
}

/// A chart's axes: `(x, y)` mapping closures are built by the caller from the returned frame.
struct Frame {
    ox: f64,
    oy: f64,
    w: f64,
    h: f64,
    xtop: f64,
    ytop: f64,
}

impl Frame {
    fn x(&self, v: f64) -> f64 {
        self.ox + v / self.xtop * self.w
    }
    fn y(&self, v: f64) -> f64 {
        self.oy + self.h - v.clamp(0.0, self.ytop) / self.ytop * self.h
    }
}

#[allow(clippy::too_many_arguments)]
fn axes(s: &mut String, ox: f64, oy: f64, w: f64, h: f64, xmax: f64, ymax: f64, font: f64, xlabels: bool) -> Frame {
    let (xt, xtop) = ticks(xmax.max(1.0), 4);
    let (yt, ytop) = ticks(ymax.max(1e-9), 4);
    let f = Frame {
        ox,
        oy,
        w,
        h,
        xtop,
        ytop,
    };
    let _ = writeln!(
        s,
        r##"<rect x="{ox:.1}" y="{oy:.1}" width="{w:.1}" height="{h:.1}" fill="#fff" stroke="#bbb"/>"##
    );
    for &t in &yt {
        let py = f.y(t);
        let label = if ytop >= 10.0 {
            format!("{t:.0}")
        } else {
            format!("{t:.2}")
        };
        let _ = writeln!(
            s,
            r##"<line x1="{ox:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" font-size="{font}" text-anchor="end" fill="#444">{label}</text>"##,
            ox + w,
            ox - 3.0,
            py + 3.5
        );
    }
    for &t in xt.iter().filter(|_| xlabels) {
        let px = f.x(t);
        let label = if t >= 1000.0 {
            format!("{}k", t / 1000.0)
        } else {
            format!("{t:.0}")
        };
        let _ = writeln!(
            s,
            r##"<text x="{px:.1}" y="{:.1}" font-size="{font}" text-anchor="middle" fill="#444">{label}</text>"##,
            oy + h + font + 2.0
        );
    }
    f
}

fn polyline(s: &mut String, f: &Frame, xs: &[u64], ys: &[f64], colour: &str, dash: bool, width: f64) {
    let mut d = String::new();
    for (i, (&x, &y)) in xs.iter().zip(ys).enumerate() {
        let _ = write!(
            d,
            "{}{:.1},{:.1} ",
            if i == 0 { "M" } else { "L" },
            f.x(x as f64),
            f.y(y)
        );
    }
    let dash = if dash { r#" stroke-dasharray="5 3""# } else { "" };
    let _ = writeln!(
        s,
        r##"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{width}"{dash}/>"##
    );
}

/// Goals mastered (on the mean curve, at each test) against real steps, one line per strategy.
fn mastered_svg(c: &Comparison) -> String {
    let (w, h) = (760.0, 380.0);
    let mut s = String::new();
    svg_header(&mut s, w, h);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">Goals mastered (competence at that test passes the mastery level) against real steps</text>"##
    );
    legend(&mut s, c, 20.0, 44.0, false);
    let f = axes(
        &mut s,
        60.0,
        70.0,
        w - 90.0,
        h - 120.0,
        c.total_steps as f64,
        c.goals.len() as f64,
        11.0,
        true,
    );
    for (i, st) in c.strategies.iter().enumerate() {
        let counts: Vec<f64> = st
            .mastered_then
            .iter()
            .map(|row| row.iter().filter(|&&m| m).count() as f64)
            .collect();
        polyline(
            &mut s,
            &f,
            &c.test_steps,
            &counts,
            COLOURS[i % COLOURS.len()],
            false,
            2.0,
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#444">real steps</text><text transform="translate(18,{:.1}) rotate(-90)" font-size="12" text-anchor="middle" fill="#444">goals mastered</text></svg>"##,
        60.0 + (w - 90.0) / 2.0,
        h - 12.0,
        70.0 + (h - 120.0) / 2.0
    );
    s
}

/// Competence against real steps: one panel per goal, a line per strategy, the random policy
/// dashed.
fn competence_svg(c: &Comparison) -> String {
    let n = c.goals.len();
    let cols = 6;
    let rows = n.div_ceil(cols);
    let (pw, ph, gx, gy, left, top) = (170.0, 95.0, 40.0, 40.0, 50.0, 70.0);
    let w = left + cols as f64 * (pw + gx);
    let h = top + rows as f64 * (ph + gy) + 10.0;
    let mut s = String::new();
    svg_header(&mut s, w, h);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">Competence of each goal's greedy policy (its metric per test run) against real steps</text>"##
    );
    legend(&mut s, c, 20.0, 44.0, true);
    for g in 0..n {
        let ox = left + (g % cols) as f64 * (pw + gx);
        let oy = top + (g / cols) as f64 * (ph + gy);
        let ymax = c
            .strategies
            .iter()
            .flat_map(|st| st.competence.iter().map(move |row| row[g]))
            .chain([c.random[g]])
            .fold(0.0, f64::max);
        let info = &c.goals[g];
        let _ = writeln!(
            s,
            r##"<text x="{ox:.1}" y="{:.1}" font-size="11" font-weight="bold" fill="#222">{} ({}, {})</text>"##,
            oy - 5.0,
            esc(&info.id),
            info.metric,
            if info.valid == Some(false) {
                "invalid"
            } else {
                info.reward.as_str()
            }
        );
        let f = axes(&mut s, ox, oy, pw, ph, c.total_steps as f64, ymax.max(1.0), 9.0, true);
        let base = vec![c.random[g]; c.test_steps.len()];
        polyline(&mut s, &f, &c.test_steps, &base, "#555", true, 1.2);
        for (i, st) in c.strategies.iter().enumerate() {
            let ys: Vec<f64> = st.competence.iter().map(|row| row[g]).collect();
            polyline(&mut s, &f, &c.test_steps, &ys, COLOURS[i % COLOURS.len()], false, 1.5);
        }
    }
    s.push_str("</svg>\n");
    s
}

/// Share of the budget pursued per goal, one bar group per goal.
fn pursuit_svg(c: &Comparison) -> String {
    let n = c.goals.len();
    let ns = c.strategies.len().max(1);
    let (left, top, ph) = (60.0, 70.0, 220.0);
    let group = 4.0 * ns as f64 + 6.0;
    let w = left + n as f64 * group + 20.0;
    let h = top + ph + 50.0;
    let mut s = String::new();
    svg_header(&mut s, w.max(760.0), h);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">Share of the budget spent pursuing each goal (invalid goals in red)</text>"##
    );
    legend(&mut s, c, 20.0, 44.0, false);
    let ymax = c
        .strategies
        .iter()
        .flat_map(|st| st.pursued_share.iter().copied())
        .fold(0.0, f64::max);
    let f = axes(
        &mut s,
        left,
        top,
        n as f64 * group,
        ph,
        n as f64,
        ymax.max(0.01),
        10.0,
        false,
    );
    // The x ticks of `axes` are goal counts; the goal ids are the labels that matter.
    for g in 0..n {
        let x0 = left + g as f64 * group + 3.0;
        for (i, st) in c.strategies.iter().enumerate() {
            let v = st.pursued_share[g];
            let y = f.y(v);
            let _ = writeln!(
                s,
                r##"<rect x="{:.1}" y="{y:.1}" width="4" height="{:.1}" fill="{}"/>"##,
                x0 + 4.0 * i as f64,
                top + ph - y,
                COLOURS[i % COLOURS.len()]
            );
        }
        let colour = if c.goals[g].valid == Some(false) {
            "#c92a2a"
        } else {
            "#222"
        };
        let _ = writeln!(
            s,
            r##"<text transform="translate({:.1},{:.1}) rotate(-60)" font-size="10" text-anchor="end" fill="{colour}">{}</text>"##,
            x0 + group / 2.0,
            top + ph + 26.0,
            esc(&c.goals[g].id)
        );
    }
    s.push_str("</svg>\n");
    s
}
