//! The Section 6.2 comparison's outputs (`goalrl allgoal`): `results.json`, `report.md`,
//! `report.html` (the same text with the figures inline) and `figures/*.svg` and `.png`, the
//! charts drawn by [`goalrl_draw::compare`].

use std::fmt::Write as _;

use goalrl::Result;
use goalrl_draw::compare::{competence_svg, k, mastered_svg, pursuit_svg};
use goalrl_draw::esc;
use goalrl_repro::allgoal::Comparison;

use crate::figures::png_of;
use crate::files::write_atomic;
use crate::outdir::{out_error, OutDir};

/// What `goalrl allgoal` writes into its `--out`.
pub const ALLGOAL_FILES: [&str; 9] = [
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

/// Writes the comparison's outputs (the files of [`ALLGOAL_FILES`], to be checked with
/// [`OutDir::check_planned`] before the runs) into the locked folder `dir`.
pub fn write_allgoal(dir: &OutDir, result: &Comparison) -> Result<()> {
    let figures_dir = dir.path("figures")?;
    let root = figures_dir.parent().unwrap_or(&figures_dir).to_path_buf();
    std::fs::create_dir_all(&figures_dir).map_err(|e| out_error(&root, "create its figures folder", &e))?;
    let json = serde_json::to_string_pretty(result).expect("plain data");
    write_atomic(&dir.path("results.json")?, json.as_bytes())?;
    let figures = [
        ("mastered.svg", mastered_svg(result)),
        ("competence.svg", competence_svg(result)),
        ("pursuit.svg", pursuit_svg(result)),
    ];
    for (name, svg) in &figures {
        let path = figures_dir.join(name);
        write_atomic(&path, svg.as_bytes())?;
        write_atomic(&path.with_extension("png"), &png_of(svg, name)?)?;
    }
    let md = report_md(result);
    write_atomic(&dir.path("report.md")?, md.as_bytes())?;
    write_atomic(&dir.path("report.html")?, report_html(result, &md, &figures).as_bytes())
}

/// The per-strategy summary: goals mastered, when, time on invalid goals.
pub fn summary_table(c: &Comparison) -> String {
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
