//! The reproduction's tables and reports, built from `results.json`'s data, plus the run's
//! details (command, date, wall time, machine), which are kept out of `results.json` so that it
//! stays a deterministic function of the configuration.
//!
//! A report opens with what a reader wants first: a table of contents, the summary (per table:
//! pattern agreement, the paper-agreement score, learned versus random), the paper's claims
//! tested on this run ([`crate::claims`]), the run details, and
//! the definitions of the metrics M1–M7 and of the rewards (Equations 4–7 of the paper). Then,
//! per experiment, one table with the paper's value and ours side by side — ours with a ratio
//! and a mark (✓ matched, ≠ not) when the paper prints a value, the spread in a smaller second
//! line — the verdict on the *pattern* (is the goal learned in both, in neither, or in one
//! only), the differences large enough to notice (the rule is printed in the report), and the
//! explanations of the experiment files, a sentence shared by several goals written once.
//!
//! Experiments of one's own (no paper values) get the same report without the paper's
//! columns, titled by their own titles and ids, and figures without a caption get one from
//! their kind.
//!
//! Figures are shown in their experiment's section, each captioned once, below it, with its id,
//! its experiment, its row, its file and this run's numbers; both reports end with an index of
//! every figure by experiment: in a run of two experiments that extend one base, both have a
//! `fig7`, and the caption says whose each is. The names are `goalrl_repro::outputs`'s, as listed in
//! `results.json`.

use std::collections::BTreeMap;
use std::fmt::Write;

use goalrl_repro::agreement::{matches, Agreement, Welch, ALPHA, READING, REL_TOLERANCE, SPREADS};
use goalrl_repro::experiment::FigureKind;
use goalrl_repro::outputs::FigureFile;
use goalrl_repro::prose::{self, num, spread_label};
use goalrl_repro::results::{ExperimentResult, Results, RowResult};

use crate::markup::{h, inline};
use crate::table::{html_table, md_table, Table};

/// How the run went, for the report only (never in `results.json`, which must not change from
/// one run of the same configuration to the next).
pub struct RunDetails {
    /// The command line.
    pub command: String,
    /// When the report was written, UTC.
    pub date: String,
    /// Wall time of the whole run, seconds.
    pub wall_seconds: f64,
    /// Worker threads.
    pub threads: usize,
    /// CPU model, cores, operating system.
    pub machine: String,
    /// Trials of the run, and how many of them came from the journal.
    pub trials: u64,
    /// Trials taken from the journal (an interrupted run resumed).
    pub resumed: u64,
    /// Each experiment's id and seed.
    pub seeds: Vec<(String, u64)>,
    /// Per experiment, the learner's chain trials run in this call and their seconds
    /// ([`goalrl_repro::pipeline::RunStats::learner_trials`]).
    pub learner_trials: BTreeMap<String, (u64, f64)>,
}

/// What the reports show besides `results.json`.
pub struct Extra<'a> {
    /// The run's details, if known.
    pub run: Option<&'a RunDetails>,
    /// Per figure (by its `svg` path), this run's facts for its caption.
    pub facts: &'a BTreeMap<String, String>,
    /// Per experiment id, the replays `report.html` shows ([`crate::replays`]).
    pub replays: &'a BTreeMap<String, Vec<crate::replays::Replay>>,
}

/// The definitions of the metrics and the rewards, as `(term, definition)`: the paper's Section 3,
/// with this project's reading of M1 (see docs/DEFINITIONS.md).
pub const DEFINITIONS: [(&str, &str); 12] = [
    (
        "Equation 4, maintenance",
        "r(S_t) = σ if d(S_t, G) < ρ, else φ: rewarded while the state stays near the goal G.",
    ),
    (
        "Equation 5, approach",
        "r(S_t) = σ if d(S_t, G) < d(S_{t−1}, G) and d(S_t, G) > ρ, else φ: rewarded for getting closer to G without reaching it.",
    ),
    (
        "Equation 6, avoidance",
        "r(S_t) = σ if d(S_t, G) > d(S_{t−1}, G) and d(S_{t−1}, G) > ρ, else φ: rewarded for moving away from G while not at it.",
    ),
    (
        "Equation 7, achievement",
        "r = σ if d(E_t, G) < ρ, else φ, with the event E_t = S_t − S_{t−1}: rewarded when the change of state is the goal's change.",
    ),
    (
        "σ, φ, ρ, d",
        "σ = 1 is the reward when the goal is met, φ = −1 otherwise, ρ = 0.9 the distance threshold and d the Euclidean distance (all as in the paper's Section 4), computed by default on the learning state (every attribute replaced by its bin's centre; docs/DEFINITIONS.md).",
    ),
    (
        "M1",
        "Number of periods of two or more consecutive rewarded steps (a period is a maximal run of steps rewarded σ). The paper's formula counts steps; its tables count periods, and so does goalrl.",
    ),
    ("M2", "Number of steps rewarded σ in the trial."),
    ("M3", "Average length of a period: M2 / J, J the number of periods (0 when there is none)."),
    ("M4", "Length of the longest period, steps."),
    ("M5", "Steps rewarded as a percentage of the trial's T steps: 100 · M2 / T (approach, avoidance)."),
    ("M6", "Approach or avoidance attempts as a percentage of T: 100 · M1 / T."),
    ("M7", "Steps at the goal to be avoided, d(S_t, G) < ρ: failures to avoid."),
];

/// Ours as `mean ± spread`, the spread of the paper's kind.
fn ours(e: &ExperimentResult, g: &RowResult, m: &str) -> String {
    let s = &g.metrics[m];
    let spread = prose::spread_of(s, e.spread);
    format!("{} ± {}", num(s.mean), num(spread))
}

fn paper(g: &RowResult, m: &str) -> String {
    match g.paper.get(m) {
        Some(p) => match p.spread {
            Some(s) => format!("{} ± {}", num(p.mean), num(s)),
            None => num(p.mean),
        },
        None => "—".into(),
    }
}

fn yn(b: Option<bool>) -> &'static str {
    match b {
        Some(true) => "yes",
        Some(false) => "no",
        None => "—",
    }
}

/// The paper-agreement score in one line.
pub fn score_line(a: &Agreement) -> String {
    let mut s = String::new();
    if a.pattern.of > 0 {
        let _ = write!(s, "pattern {}/{}", a.pattern.agree, a.pattern.of);
    }
    if a.numbers.of > 0 {
        let _ = write!(
            s,
            "{}numbers matched {}/{} ({:.0}%)",
            if s.is_empty() { "" } else { "; " },
            a.numbers.agree,
            a.numbers.of,
            100.0 * a.numbers.share().unwrap_or(0.0)
        );
    }
    if a.learned.of > 0 {
        let _ = write!(
            s,
            "{}learned vs random {}/{}",
            if s.is_empty() { "" } else { "; " },
            a.learned.agree,
            a.learned.of
        );
    }
    s
}

/// Median ratios ours/paper, `M1 1.02, M2 0.95`.
fn ratios(a: &Agreement) -> String {
    a.median_ratio
        .iter()
        .map(|(m, r)| format!("{m} {r:.2}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A notable difference ([`goalrl_repro::agreement::notable`]) in words.
pub fn notable(e: &ExperimentResult, g: &RowResult, m: &str) -> Option<String> {
    let p = g.paper.get(m)?;
    let s = &g.metrics[m];
    let ours_spread = prose::spread_of(s, e.spread);
    if goalrl_repro::agreement::notable(p.mean, p.spread, s.mean, ours_spread) {
        let how = if p.mean.abs() > 1e-9 {
            format!("{:.2}× the paper's", s.mean / p.mean)
        } else {
            "where the paper has 0".to_string()
        };
        Some(format!(
            "{m}: ours {} vs the paper's {} ({how})",
            ours(e, g, m),
            paper(g, m)
        ))
    } else {
        None
    }
}

const RULE: &str = "\"valid\" (paper / ours) sets the catalog's validity column (the paper's) beside \
goalrl's screening of the goal in the row's arena: one-step event bounds from the action set and motor model, and \
whether the arena's geometry lets the robot read the sensor pattern. A difference is listed when it exceeds twice the combined spread (the paper's ± and ours, \
of the same kind), 10% of the larger value, and 2 units.";

/// How the verdicts are reached, for the reports.
fn verdict_rules() -> String {
    format!(
        "\"learned\" (paper / ours) applies the paper's own reading of each table ({READING}) to the paper's \
         numbers and to ours; the pattern agrees when both say the same. \"vs random\" is the test of learning: the \
         learner's trials against a random policy's (every action uniformly at random, no planning; same arena, start, \
         steps and reward), one-sided Welch's t-test at {:.0}% on the goal type's metric (maintenance M1, achievement \
         M2, approach and avoidance M5, compound rows their behaviour measure). A printed number is matched when ours \
         is within the larger of {:.0}% of it and {SPREADS} of its printed spread.",
        100.0 * ALPHA,
        100.0 * REL_TOLERANCE
    )
}

/// Whether no experiment of the run has a paper value (a run of one's own experiments).
fn own_only(r: &Results) -> bool {
    r.experiments.iter().all(|e| !has_any_paper(e))
}

/// How the verdicts of a run without paper values are reached.
fn own_rules() -> String {
    format!(
        "\"learned\" applies the paper's reading of its tables to ours ({READING}). \"vs random\" is the test of \
         learning: the learner's trials against a random policy's (every action uniformly at random, no learning; same \
         arena, start, steps and reward), one-sided Welch's t-test at {:.0}% on the goal type's metric (maintenance M1, \
         achievement M2, approach and avoidance M5).",
        100.0 * ALPHA
    )
}

/// The summary at the top: one row per table and the whole run.
fn summary(r: &Results) -> Table {
    if own_only(r) {
        let rows = r
            .experiments
            .iter()
            .map(|e| {
                vec![
                    format!("{} ({})", e.title, e.id),
                    e.goals.len().to_string(),
                    format!("{}/{}", e.agreement.learned.agree, e.agreement.learned.of),
                ]
            })
            .collect();
        return Table::new(
            vec!["experiment".into(), "rows".into(), "learned vs random".into()],
            rows,
        );
    }
    let count = |c: &goalrl_repro::agreement::Count| {
        if c.of > 0 {
            format!("{}/{}", c.agree, c.of)
        } else {
            "—".into() // e.g. sensitivity runs have no baseline
        }
    };
    let cells = |label: String, a: &Agreement| {
        // ≠: some goals' learned-or-not verdicts differ from the paper's (the verdict names them).
        let differ = if a.pattern.agree < a.pattern.of { " ≠" } else { "" };
        vec![
            label,
            count(&a.pattern) + differ,
            match a.numbers.share() {
                Some(x) => format!("{}/{} ({:.0}%)", a.numbers.agree, a.numbers.of, 100.0 * x),
                None => "—".into(),
            },
            ratios(a),
            count(&a.learned),
        ]
    };
    let mut rows: Vec<Vec<String>> = r
        .experiments
        .iter()
        .map(|e| {
            let label = format!("{} ({})", if e.paper.is_empty() { &e.id } else { &e.paper }, e.id);
            cells(label, &e.agreement)
        })
        .collect();
    rows.push(cells(
        "all: the paper's tables, sensitivity runs aside".into(),
        &r.agreement,
    ));
    Table::new(
        vec![
            "table".into(),
            "pattern agrees".into(),
            "paper's numbers matched".into(),
            "median ours/paper".into(),
            "learned vs random".into(),
        ],
        rows,
    )
}

/// Compound rows: behaviour measured from the simulator, learner beside the random baseline.
fn behaviour_table(e: &ExperimentResult) -> Option<Table> {
    let rows: Vec<Vec<String>> = e
        .goals
        .iter()
        .filter_map(|g| {
            let b = g.behaviour.as_ref()?;
            let cell = |m: &str| {
                let (l, r) = (&b.learner[m], &b.baseline[m]);
                let mark = if m == b.judged_by { " ◀" } else { "" };
                two(
                    format!("{} ± {}{mark}", num(l.mean), num(l.sd)),
                    format!("random {} ± {}", num(r.mean), num(r.sd)),
                )
            };
            Some(vec![
                g.goal.clone(),
                cell("forward_along_wall_pct"),
                cell("contacts_per_1000"),
                cell("distance_m"),
                cell("on_track_pct"),
                vs_random_cell(b.test.as_ref()),
            ])
        })
        .collect();
    (!rows.is_empty()).then(|| {
        Table::new(
            vec![
                "row".into(),
                "forward along a wall, % of steps".into(),
                "contacts per 1,000 steps".into(),
                "distance covered, m".into(),
                "on the track, % of steps".into(),
                "behaviour learned vs random (◀)".into(),
            ],
            rows,
        )
    })
}

/// Compound rows: each rule's share of the steps.
fn rules_table(e: &ExperimentResult) -> Option<Table> {
    let rows: Vec<Vec<String>> = e
        .goals
        .iter()
        .flat_map(|g| {
            g.rules.iter().enumerate().map(move |(i, r)| {
                vec![
                    if i == 0 { g.goal.clone() } else { String::new() },
                    format!("{i}: {}", r.when),
                    format!("{} {}", r.ty, r.goal),
                    format!("{:.1}", r.active_pct),
                    format!("{:.1}", r.rewarded_pct),
                    format!("{:.1}", r.baseline_active_pct),
                ]
            })
        })
        .collect();
    (!rows.is_empty()).then(|| {
        Table::new(
            vec![
                "row".into(),
                "rule: condition".into(),
                "reward".into(),
                "active, % of steps".into(),
                "rewarded, % of steps".into(),
                "active under random, %".into(),
            ],
            rows,
        )
    })
}

/// A cell's second line (the spread, a p-value): `main\nsub`. Markdown writes both on one line,
/// HTML the second smaller and grey below the first.
fn two(main: impl Into<String>, sub: impl AsRef<str>) -> String {
    let (main, sub) = (main.into(), sub.as_ref());
    if sub.is_empty() {
        main
    } else {
        format!("{main}\n{sub}")
    }
}

/// Whether any goal of `e` has a paper value for `m`.
fn has_paper(e: &ExperimentResult, m: &str) -> bool {
    e.goals.iter().any(|g| g.paper.contains_key(m))
}

/// Whether `e` has any paper value at all (one's own experiments have none).
fn has_any_paper(e: &ExperimentResult) -> bool {
    e.metrics_shown.iter().any(|m| has_paper(e, m)) || e.goals.iter().any(|g| g.learned.paper.is_some())
}

/// The paper's value as a cell: the mean, the printed spread below.
fn paper_cell(g: &RowResult, m: &str) -> String {
    match g.paper.get(m) {
        Some(p) => two(
            num(p.mean),
            p.spread.map(|s| format!("± {}", num(s))).unwrap_or_default(),
        ),
        None => "—".into(),
    }
}

/// Ours as a cell: the mean with ✓ (matched) or ≠ (not) when the paper prints a value, and the
/// spread and the ratio ours/paper below.
fn ours_cell(e: &ExperimentResult, g: &RowResult, m: &str) -> String {
    let s = &g.metrics[m];
    let spread = prose::spread_of(s, e.spread);
    match g.paper.get(m) {
        Some(p) => {
            let mark = if matches(p.mean, p.spread, s.mean) {
                "✓"
            } else {
                "≠"
            };
            let ratio = if p.mean.abs() > 1e-9 {
                format!(" · ×{:.2}", s.mean / p.mean)
            } else {
                String::new()
            };
            two(format!("{} {mark}", num(s.mean)), format!("± {}{ratio}", num(spread)))
        }
        None => two(num(s.mean), format!("± {}", num(spread))),
    }
}

/// The learned-versus-baseline cell: the verdict, and the baseline's mean with the p-value below.
fn vs_random_cell(t: Option<&Welch>) -> String {
    match t {
        Some(t) => {
            let p = if t.p < 0.001 {
                "p < 0.001".to_string()
            } else {
                format!("p = {:.3}", t.p)
            };
            two(yn(Some(t.better)), format!("random {}, {p}", num(t.baseline)))
        }
        None => "—".into(),
    }
}

struct Section {
    table: Table,
    /// Per goal, its notable differences (numbers and screening).
    differences: Vec<(String, String)>,
    /// Explanations, each with the goals it applies to (a sentence shared by several goals is
    /// written once).
    notes: Vec<(Vec<String>, String)>,
}

/// An experiment's section of the reports: its table (a row per goal), the goals' notable
/// differences and the explanations.
fn section(e: &ExperimentResult, all: &Results) -> Section {
    let show_valid = e
        .goals
        .iter()
        .any(|g| g.catalog_valid.is_some() || g.screening.is_some());
    let (header, groups) = section_header(e, show_valid);
    let mut rows = Vec::new();
    let mut differences = Vec::new();
    let mut notes: Vec<(Vec<String>, String)> = Vec::new();
    for g in &e.goals {
        rows.push(section_row(e, g, show_valid));
        let mut diffs: Vec<String> = e.metrics_shown.iter().filter_map(|m| notable(e, g, m)).collect();
        if let Some(v) = g.screening.as_ref().filter(|v| !v.valid) {
            diffs.push(format!("screening: {}", v.reason));
        }
        if !diffs.is_empty() {
            differences.push((g.goal.clone(), diffs.join("; ")));
        }
        if let Some(x) = g.explain.as_ref().filter(|x| !x.trim().is_empty()) {
            // The template filled from the results (crate docs: prose follows the numbers).
            let x = prose::fill(x, e, all);
            match notes.iter_mut().find(|(_, t)| *t == x) {
                Some((goals, _)) => goals.push(g.goal.clone()),
                None => notes.push((vec![g.goal.clone()], x)),
            }
        }
    }
    Section {
        table: Table { header, rows, groups },
        differences,
        notes,
    }
}

/// The header of an experiment's table and its groups (a metric with the paper's values spans
/// two columns, paper and ours); the `valid` column when `show_valid`.
fn section_header(e: &ExperimentResult, show_valid: bool) -> (Vec<String>, Vec<(String, usize)>) {
    let spread = spread_label(e.spread);
    let mut header = vec!["goal".to_string(), "meaning".to_string()];
    let mut groups: Vec<(String, usize)> = vec![(String::new(), 2)];
    for m in &e.metrics_shown {
        if has_paper(e, m) {
            header.push("paper".into());
            header.push("ours".into());
            groups.push((format!("{m} (± {spread})"), 2));
        } else {
            header.push(format!("{m} (± {spread})"));
            groups.push((String::new(), 1));
        }
    }
    if show_valid {
        header.push("valid".into());
    }
    header.push("learned".into());
    header.push("vs random".into());
    let tail = header.len() - groups.iter().map(|g| g.1).sum::<usize>();
    groups.push((String::new(), tail));
    (header, groups)
}

/// Goal `g`'s row of its experiment's table (see [`section_header`]).
fn section_row(e: &ExperimentResult, g: &RowResult, show_valid: bool) -> Vec<String> {
    let with_paper = has_any_paper(e);
    let mut r = vec![g.goal.clone(), g.label.clone()];
    for m in &e.metrics_shown {
        if has_paper(e, m) {
            r.push(paper_cell(g, m));
        }
        r.push(ours_cell(e, g, m));
    }
    let (lp, lo) = (g.learned.paper, g.learned.reading);
    let mark = match (lp, lo) {
        (Some(a), Some(b)) if a != b => " ✗",
        _ => "",
    };
    if show_valid {
        let sv = g.screening.as_ref().map(|v| v.valid);
        let differ = matches!((g.catalog_valid, sv), (Some(a), Some(b)) if a != b);
        r.push(if with_paper {
            format!("{} / {}{}", yn(g.catalog_valid), yn(sv), if differ { " ≠" } else { "" })
        } else {
            yn(sv.or(g.catalog_valid)).to_string()
        });
    }
    r.push(if with_paper {
        format!("{} / {}{mark}", yn(lp), yn(lo))
    } else {
        yn(lo).to_string()
    });
    r.push(vs_random_cell(g.learned.vs_baseline.as_ref()));
    r
}

fn budget_line(e: &ExperimentResult) -> String {
    let what = if e.paper.is_empty() {
        format!("Experiment `{}`", e.id)
    } else {
        e.paper.clone()
    };
    format!(
        "{what} — arena `{}`, reward {} (computed on the {}), {} trials × {} steps per row. Table: `{}`.",
        e.arena,
        e.reward,
        e.reward_on.replace('-', " "),
        e.trials,
        goalrl_draw::thousands(e.steps),
        e.table
    )
}

/// What a figure draws, for its caption and the index: its row, or every row.
fn draws(f: &FigureFile) -> String {
    match &f.row {
        Some(r) => format!("row {r}"),
        None => "every row".to_string(),
    }
}

/// The figure's caption: the experiment file's, or one from its kind when it has none.
fn caption(f: &FigureFile) -> String {
    if !f.caption.trim().is_empty() {
        return f.caption.clone();
    }
    let row = f.row.as_deref().unwrap_or("");
    match f.kind {
        FigureKind::Trajectory => format!("Trajectory of the robot learning row {row}."),
        FigureKind::Opportunity => {
            format!("Opportunity map of row {row}: where its goal can be met, and where it was.")
        }
        FigureKind::Curve if f.row.is_some() => format!("Learning curve of row {row}."),
        FigureKind::Curve => "Learning curves of every row.".to_string(),
    }
}

/// The caption below a figure: `**fig2a** (table1-maintenance, row G1, file): caption facts`,
/// with markdown marks.
fn figure_caption(e: &ExperimentResult, f: &FigureFile, extra: &Extra) -> String {
    let mut text = caption(f).trim_end().to_string();
    if !text.ends_with(['.', '!', '?']) {
        text.push('.');
    }
    let mut c = format!("**{}** ({}, {}, `{}`): {text}", f.id, e.id, draws(f), f.svg);
    if let Some(facts) = extra.facts.get(&f.svg).filter(|t| !t.is_empty()) {
        c.push(' ');
        c.push_str(facts);
    }
    c
}

/// The index of every figure: file, experiment, figure, what it draws.
fn index(r: &Results) -> Vec<[String; 5]> {
    r.experiments
        .iter()
        .flat_map(|e| {
            e.figures.iter().map(|f| {
                [
                    f.svg.clone(),
                    e.id.clone(),
                    f.id.clone(),
                    format!("{:?}", f.kind).to_lowercase(),
                    draws(f),
                ]
            })
        })
        .collect()
}

const INDEX_HEADER: [&str; 5] = ["file (and .png)", "experiment", "figure", "kind", "draws"];

/// Whether the run is the paper's reproduction (every experiment one of the paper's).
fn is_reproduction(r: &Results) -> bool {
    !r.experiments.is_empty() && r.experiments.iter().all(|e| !e.paper.is_empty())
}

/// The report's title.
fn title(r: &Results) -> String {
    if let Some(sw) = &r.sweep {
        return format!("goalrl sweep: {} ({})", sw.title, sw.id);
    }
    if is_reproduction(r) {
        return "goalrl reproduction of Dhakan et al., goal-type rewards".to_string();
    }
    let names: Vec<String> = r
        .experiments
        .iter()
        .map(|e| {
            if e.title.is_empty() || e.title == e.id {
                e.id.clone()
            } else {
                format!("{} ({})", e.title, e.id)
            }
        })
        .collect();
    format!("goalrl: {}", names.join("; "))
}

/// The sections of the table of contents: `(anchor, title)`.
fn contents(r: &Results) -> Vec<(String, String)> {
    let mut c = vec![("summary".to_string(), "Summary".to_string())];
    if !r.claims.is_empty() {
        c.push((crate::claims::ANCHOR.0.to_string(), crate::claims::ANCHOR.1.to_string()));
    }
    if r.sweep.is_some() {
        c.push(("sweep".to_string(), "The sweep, per swept value".to_string()));
    }
    if !r.spaces.is_empty() {
        c.push((crate::spaces::ANCHOR.0.to_string(), crate::spaces::ANCHOR.1.to_string()));
    }
    c.extend([
        ("run".to_string(), "Run details".to_string()),
        (
            "definitions".to_string(),
            "Definitions: M1–M7 and Equations 4–7".to_string(),
        ),
    ]);
    for e in &r.experiments {
        c.push((e.id.clone(), format!("{} ({})", e.title, e.id)));
    }
    if !index(r).is_empty() {
        c.push(("figure-index".to_string(), "Figures by experiment".to_string()));
    }
    c
}

/// The run details as `(what, value)`.
fn run_rows(r: &Results, run: Option<&RunDetails>) -> Vec<(String, String)> {
    let c = &r.config;
    let budget = match (c.trials, c.steps) {
        _ if c.quick => "--quick: 2 trials × 2,000 steps per row, long runs 4,000 steps".to_string(),
        (None, None) => {
            let sizes: std::collections::BTreeSet<(u32, u64)> =
                r.experiments.iter().map(|e| (e.trials, e.steps)).collect();
            let words: Vec<String> = sizes
                .iter()
                .map(|(t, st)| format!("{t} trials × {} steps", goalrl_draw::thousands(*st)))
                .collect();
            if sizes.iter().all(|&s| s == (10, 25_000)) {
                "the experiment files' (the paper's: 10 trials × 25,000 steps per row)".to_string()
            } else {
                format!("the experiment files' own: {} per row", words.join(" / "))
            }
        }
        (t, st) => format!(
            "{} trials × {} steps per row (overriding the experiment files)",
            t.map(|t| t.to_string()).unwrap_or_else(|| "the files'".into()),
            st.map(goalrl_draw::thousands).unwrap_or_else(|| "the files'".into())
        ),
    };
    let mut rows = vec![
        ("goalrl version".to_string(), c.goalrl.clone()),
        ("budget".to_string(), budget),
    ];
    if let Some(d) = run {
        let seeds: Vec<String> = {
            let mut by_seed: Vec<(u64, Vec<&str>)> = Vec::new();
            for (id, s) in &d.seeds {
                match by_seed.iter_mut().find(|(x, _)| x == s) {
                    Some((_, ids)) => ids.push(id),
                    None => by_seed.push((*s, vec![id])),
                }
            }
            by_seed
                .into_iter()
                .map(|(s, ids)| {
                    if ids.len() == d.seeds.len() {
                        format!("{s} (every experiment)")
                    } else {
                        format!("{s} ({})", ids.join(", "))
                    }
                })
                .collect()
        };
        rows.extend([
            ("command".to_string(), format!("`{}`", d.command)),
            ("date".to_string(), d.date.clone()),
            (
                "wall time".to_string(),
                format!(
                    "{:.1} s for {} trials ({} from the journal) on {} thread{}",
                    d.wall_seconds,
                    goalrl_draw::thousands(d.trials),
                    goalrl_draw::thousands(d.resumed),
                    d.threads,
                    if d.threads == 1 { "" } else { "s" }
                ),
            ),
            ("machine".to_string(), d.machine.clone()),
            ("seed".to_string(), seeds.join("; ")),
        ]);
    }
    rows
}

/// The sweep's paragraph and its table per swept value (`summary.csv` in words).
fn sweep_section(sw: &goalrl_repro::sweep::SweepInfo) -> (String, Table) {
    let fields: Vec<String> = sw
        .axes
        .iter()
        .map(|a| format!("`{}` ({} values)", a.field, a.values.len()))
        .collect();
    let seeds = match sw.seeds {
        goalrl_repro::sweep::SeedMode::PerPoint => "each point's trial seeds follow from its coordinates",
        goalrl_repro::sweep::SeedMode::Base => {
            "every point uses its base experiment's trial seeds (common random numbers)"
        }
    };
    let text = format!(
        "{} points over {}; {seeds}. Each point is one experiment below (`{}-1` …). Per swept value and row: \
         the points with that value, how many learned the row against the random baseline, and the mean over \
         those points of each metric's mean over trials (the other fields averaged over the grid). \
         `sweep.csv` has one line per point and row, `summary.csv` this table.",
        sw.points.len(),
        if fields.is_empty() {
            "no field".to_string()
        } else {
            fields.join(", ")
        },
        sw.id
    );
    let mut header: Vec<String> = ["field", "value", "row", "points", "learned"]
        .map(String::from)
        .to_vec();
    header.extend(goalrl::learn::metrics::NAMES.iter().map(|m| m.to_string()));
    let rows = sw
        .summary
        .iter()
        .map(|l| {
            let mut row = vec![
                l.field.clone(),
                goalrl_repro::sweep::label(&l.value),
                l.row.clone(),
                l.points.to_string(),
                format!("{}/{}", l.learned[0], l.learned[1]),
            ];
            row.extend(
                goalrl::learn::metrics::NAMES
                    .iter()
                    .map(|m| l.mean.get(*m).copied().flatten().map(num).unwrap_or_default()),
            );
            row
        })
        .collect();
    (text, Table::new(header, rows))
}

/// The caption under a sweep's chart of `field`.
fn chart_caption(field: &str) -> String {
    format!(
        "`{field}`: per row, the mean over the points with each value (the other fields averaged over the grid) \
         of the metric that judges learning for the rows' goal type (M1 maintenance, M5 approach and avoidance, \
         M2 achievement and compound; M2 when the rows mix types), each point's value a mean over its trials. \
         The numbers are in the table below and in `summary.csv`."
    )
}

/// `report.md`.
pub fn markdown(r: &Results, extra: &Extra) -> String {
    let mut s = String::new();
    md_front(&mut s, r);
    crate::claims::md(&mut s, r);
    if let Some(sw) = &r.sweep {
        md_sweep(&mut s, sw);
    }
    crate::spaces::markdown(&mut s, r, extra.run.map(|d| &d.learner_trials));
    md_details(&mut s, r, extra);
    for e in &r.experiments {
        md_experiment(&mut s, e, r, extra);
    }
    md_index(&mut s, r);
    s
}

/// `report.md`'s front: the title, the introduction, the contents, and the summary with the
/// rules of its verdicts.
fn md_front(s: &mut String, r: &Results) {
    let _ = writeln!(s, "# {}\n", title(r));
    let _ = writeln!(s, "**Verdict.** {}\n", crate::verdict::verdict(r));
    let _ = writeln!(s, "{}\n", intro(r).replace("\n", " "));
    if r.config.quick {
        let _ = writeln!(
            s,
            "**Quick run: a small budget for testing; the numbers are not comparable with the paper's.**\n"
        );
    }
    let _ = writeln!(s, "Contents:\n");
    for (id, t) in contents(r) {
        let _ = writeln!(s, "- [{t}](#{id})");
    }
    let _ = writeln!(s, "\n<a id=\"summary\"></a>\n## Summary\n");
    md_table(s, &summary(r));
    let marks: Vec<String> = crate::verdict::legend(false)
        .iter()
        .map(|(m, t)| format!("**{m}** {t}"))
        .collect();
    let _ = writeln!(s, "\nLegend: {}.", marks.join("; "));
    if own_only(r) {
        let _ = writeln!(s, "\n{}\n", own_rules());
    } else {
        let _ = writeln!(s, "\n{}\n", verdict_rules());
        let _ = writeln!(s, "{RULE}\n");
    }
}

/// `report.md`'s sweep section: the text, a chart per swept field, the table.
fn md_sweep(s: &mut String, sw: &goalrl_repro::sweep::SweepInfo) {
    let (text, table) = sweep_section(sw);
    let _ = writeln!(s, "<a id=\"sweep\"></a>\n## The sweep, per swept value\n\n{text}\n");
    for a in &sw.axes {
        let file = goalrl_repro::sweep::chart_file(&a.field, "svg");
        let _ = writeln!(s, "![{}]({file})\n\n*{}*\n", a.field, chart_caption(&a.field));
    }
    md_table(s, &table);
    let _ = writeln!(s);
}

/// `report.md`'s run details and definitions.
fn md_details(s: &mut String, r: &Results, extra: &Extra) {
    let _ = writeln!(s, "<a id=\"run\"></a>\n## Run details\n");
    for (k, v) in run_rows(r, extra.run) {
        let _ = writeln!(s, "- **{k}**: {v}");
    }
    let _ = writeln!(
        s,
        "\n<a id=\"definitions\"></a>\n## Definitions: M1–M7 and Equations 4–7\n"
    );
    let _ = writeln!(s, "{DEFINITIONS_INTRO}\n");
    for (k, v) in DEFINITIONS {
        let _ = writeln!(s, "- **{k}** — {v}");
    }
    let _ = writeln!(s);
}

/// `report.md`'s section of experiment `e`: its table and score, behaviour and rules tables,
/// differences, explanations, discussion and figures.
fn md_experiment(s: &mut String, e: &ExperimentResult, all: &Results, extra: &Extra) {
    let sec = section(e, all);
    let _ = writeln!(s, "<a id=\"{}\"></a>\n## {} ({})\n", e.id, e.title, e.id);
    let _ = writeln!(s, "{}\n", budget_line(e));
    if !e.paper_note.is_empty() {
        let _ = writeln!(s, "{}\n", e.paper_note);
    }
    md_table(s, &sec.table);
    let line = score_line(&e.agreement);
    if !line.is_empty() {
        let _ = writeln!(s, "\nScore: {line}.");
    }
    if let Some(t) = behaviour_table(e) {
        let _ = writeln!(
            s,
            "\nBehaviour, measured from the simulator (learner beside the random policy):\n"
        );
        md_table(s, &t);
    }
    if let Some(t) = rules_table(e) {
        let _ = writeln!(
            s,
            "\nRules: share of the steps on which each rule applied and rewarded:\n"
        );
        md_table(s, &t);
    }
    if !sec.differences.is_empty() {
        let _ = writeln!(s, "\nNotable differences from the paper:\n");
        for (g, t) in &sec.differences {
            let _ = writeln!(s, "- **{g}** — {t}");
        }
    }
    if !sec.notes.is_empty() {
        let _ = writeln!(s, "\nExplanations:\n");
        for (goals, t) in &sec.notes {
            let _ = writeln!(s, "- **{}** — {t}", goals.join(", "));
        }
    }
    if !e.discussion.is_empty() {
        let _ = writeln!(s, "\n{}", prose::fill(&e.discussion, e, all));
    }
    if !e.figures.is_empty() {
        let _ = writeln!(s);
        for f in &e.figures {
            let _ = writeln!(s, "![{}]({})\n\n*{}*\n", caption(f), f.svg, figure_caption(e, f, extra));
        }
    }
    let _ = writeln!(s);
}

/// `report.md`'s index of the figures by experiment (none when there are no figures).
fn md_index(s: &mut String, r: &Results) {
    let rows = index(r);
    if !rows.is_empty() {
        let _ = writeln!(s, "<a id=\"figure-index\"></a>\n## Figures by experiment\n");
        let _ = writeln!(s, "| {} |", INDEX_HEADER.join(" | "));
        let _ = writeln!(s, "|{}", "---|".repeat(INDEX_HEADER.len()));
        for [file, exp, fig, kind, row] in rows {
            let _ = writeln!(s, "| `{file}` | {exp} | {fig} | {kind} | {row} |");
        }
    }
}

/// What the definitions are.
const DEFINITIONS_INTRO: &str = "From the paper's Section 3 (rewards and metrics) and Section 4 \
(parameters); every metric is counted over a trial of T steps. The project's reading of each, with its \
evidence, is in docs/DEFINITIONS.md of the project.";

/// The paragraph under the title.
fn intro(r: &Results) -> String {
    if let Some(sw) = &r.sweep {
        return format!(
            "goalrl {}: the sweep `{}`, {} points, each one experiment with the rewards of Equations 4–7 and \
             the metrics M1–M7 (definitions below), marked as sensitivity runs (the paper's values are shown \
             where the base experiment has them). `results.json` holds every metric of every trial and, \
             under `sweep`, each point's coordinates and the summary per swept value.",
            r.config.goalrl,
            sw.id,
            sw.points.len()
        );
    }
    if is_reproduction(r) {
        format!(
            "goalrl {} reproducing Dhakan, Merrick, Rano and Siddique, \"Intrinsic Rewards for Maintenance, \
             Approach, Avoidance, and Achievement Goal Types\", Frontiers in Neurorobotics 12:63 (2018), \
             doi:10.3389/fnbot.2018.00063. The paper's values beside ours for every table; `results.json` \
             holds every metric of every trial. Choices the paper does not report (control period, motor \
             model, α, γ, arena sizes) are listed with their evidence in `docs/REPRODUCTION.md` of the project.",
            r.config.goalrl
        )
    } else {
        format!(
            "goalrl {}: the experiments below, with the rewards of Equations 4–7 and the metrics M1–M7 \
             (definitions below); `results.json` holds every metric of every trial.",
            r.config.goalrl
        )
    }
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:1180px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\n\
table{border-collapse:collapse;margin:1em 0;font-size:0.86em}th,td{border:1px solid #ccc;padding:2px 4px;text-align:right;vertical-align:top}\n\
th{background:#f0ede4;font-weight:600;text-align:center;vertical-align:bottom}th.group{text-align:center;background:#e6e1d3}td.text,th.text{text-align:left}\n\
td.meaning{text-align:left;max-width:11em;color:#333}td.narrow{text-align:center}\n\
td .sd{display:block;font-size:0.8em;color:#777}td.num{white-space:nowrap}td.num .sd{white-space:normal}\n\
td.differ{background:#fdf0e6}tr.bad td.learned{color:#b00;font-weight:bold}\n\
figure{margin:1.5em 0}figure svg{max-width:100%;height:auto;border:1px solid #eee}figcaption{font-size:0.9em;color:#444}\n\
.note{background:#fff8e0;padding:0.5em 1em;border-left:4px solid #e0b000}nav ol{columns:2}dl.defs dt{font-weight:600;margin-top:0.4em}dl.defs dd{margin-left:1.5em}\n\
table.details td{text-align:left}.verdict{font-size:1.1em;background:#eef4ff;padding:0.5em 1em;border-left:4px solid #3060c0}\n\
dl.legend{display:grid;grid-template-columns:max-content 1fr;gap:0.1em 1em;font-size:0.9em}dl.legend dt{font-weight:600}dl.legend dd{margin:0}\n\
table.claims td{text-align:left}table.claims td.quote{font-style:italic;min-width:16em;max-width:24em}table.claims td.claim-verdict{text-align:center;font-weight:600;white-space:nowrap}\n\
td.supported{background:#e8f4e8}td.not-supported{background:#fdf0e6;color:#b00}td.not-testable{color:#777}";

/// `report.html`: one self-contained file (styles and figures inlined); `svgs` holds every
/// figure's SVG text by its `svg` path.
pub fn html(r: &Results, svgs: &BTreeMap<String, String>, extra: &Extra) -> String {
    let mut s = String::new();
    html_front(&mut s, r);
    crate::claims::html(&mut s, r);
    if let Some(sw) = &r.sweep {
        html_sweep(&mut s, sw, svgs);
    }
    crate::spaces::html(&mut s, r, svgs, extra.run.map(|d| &d.learner_trials));
    html_details(&mut s, r, extra);
    for e in &r.experiments {
        html_experiment(&mut s, e, r, svgs, extra);
    }
    html_index(&mut s, r);
    s.push_str("</body></html>\n");
    s
}

/// `report.html`'s head and front: the title, the introduction, the contents, and the summary
/// with the rules of its verdicts.
fn html_front(s: &mut String, r: &Results) {
    let _ = writeln!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>\n{STYLE}\n</style></head><body>",
        h(&title(r))
    );
    let _ = writeln!(
        s,
        "<h1>{}</h1>\n<p class=\"prose verdict\"><b>Verdict.</b> {}</p>\n<p>{}</p>",
        h(&title(r)),
        h(&crate::verdict::verdict(r)),
        inline(&intro(r))
    );
    if r.config.quick {
        s.push_str("<p class=\"note\"><b>Quick run</b>: a small budget for testing; the numbers are not comparable with the paper's.</p>\n");
    }
    s.push_str("<nav><b>Contents</b><ol>\n");
    for (id, t) in contents(r) {
        let _ = writeln!(s, "<li><a href=\"#{}\">{}</a></li>", h(&id), h(&t));
    }
    s.push_str("</ol></nav>\n");
    s.push_str("<h2 id=\"summary\">Summary</h2>\n");
    html_table(s, &summary(r));
    s.push_str("<dl class=\"legend\">");
    for (m, t) in crate::verdict::legend(true) {
        let _ = write!(s, "<dt>{}</dt><dd>{}</dd>", h(m), h(t));
    }
    s.push_str("</dl>\n");
    if own_only(r) {
        let _ = writeln!(s, "<p>{}</p>", h(&own_rules()));
    } else {
        let _ = writeln!(s, "<p>{}</p>", h(&verdict_rules()));
        let _ = writeln!(s, "<p>{}</p>", h(RULE));
    }
}

/// `report.html`'s sweep section: the text, a chart per swept field (those in `svgs`), the
/// table.
fn html_sweep(s: &mut String, sw: &goalrl_repro::sweep::SweepInfo, svgs: &BTreeMap<String, String>) {
    let (text, table) = sweep_section(sw);
    let _ = writeln!(
        s,
        "<h2 id=\"sweep\">The sweep, per swept value</h2>\n<p>{}</p>",
        inline(&text)
    );
    for a in &sw.axes {
        let file = goalrl_repro::sweep::chart_file(&a.field, "svg");
        if let Some(svg) = svgs.get(&file) {
            let _ = writeln!(
                s,
                "<figure id=\"sweep/{}\">{}<figcaption>{}</figcaption></figure>",
                h(&a.field),
                svg.trim_start_matches(|c| c != '<'),
                inline(&chart_caption(&a.field))
            );
        }
    }
    html_table(s, &table);
}

/// `report.html`'s run details and definitions.
fn html_details(s: &mut String, r: &Results, extra: &Extra) {
    s.push_str("<h2 id=\"run\">Run details</h2>\n<table class=\"details\">\n");
    for (k, v) in run_rows(r, extra.run) {
        let _ = writeln!(s, "<tr><th class=\"text\">{}</th><td>{}</td></tr>", h(&k), inline(&v));
    }
    s.push_str("</table>\n");
    let _ = writeln!(
        s,
        "<h2 id=\"definitions\">Definitions: M1–M7 and Equations 4–7</h2>\n<p>{}</p>\n<dl class=\"defs\">",
        inline(DEFINITIONS_INTRO)
    );
    for (k, v) in DEFINITIONS {
        let _ = writeln!(s, "<dt>{}</dt><dd>{}</dd>", h(k), h(v));
    }
    s.push_str("</dl>\n");
}

/// `report.html`'s section of experiment `e`: its table and score, behaviour and rules tables,
/// differences and explanations ([`html_notes`]), discussion and figures (from `svgs`).
fn html_experiment(
    s: &mut String,
    e: &ExperimentResult,
    all: &Results,
    svgs: &BTreeMap<String, String>,
    extra: &Extra,
) {
    let sec = section(e, all);
    let _ = writeln!(
        s,
        "<h2 id=\"{}\">{} ({})</h2>\n<p>{}</p>",
        h(&e.id),
        h(&e.title),
        h(&e.id),
        inline(&budget_line(e))
    );
    if !e.paper_note.is_empty() {
        let _ = writeln!(s, "<p class=\"note\">{}</p>", inline(&e.paper_note));
    }
    html_table(s, &sec.table);
    let line = score_line(&e.agreement);
    if !line.is_empty() {
        let _ = writeln!(s, "<p>Score: {}.</p>", h(&line));
    }
    if let Some(t) = behaviour_table(e) {
        s.push_str("<p>Behaviour, measured from the simulator (learner beside the random policy):</p>\n");
        html_table(s, &t);
    }
    if let Some(t) = rules_table(e) {
        s.push_str("<p>Rules: share of the steps on which each rule applied and rewarded:</p>\n");
        html_table(s, &t);
    }
    html_notes(s, &sec);
    if !e.discussion.is_empty() {
        for para in prose::fill(&e.discussion, e, all).split("\n\n") {
            let _ = writeln!(s, "<p class=\"prose\">{}</p>", inline(para));
        }
    }
    for f in &e.figures {
        let svg = svgs
            .get(&f.svg)
            .map(|t| t.trim_start_matches(|c| c != '<'))
            .unwrap_or("");
        let _ = writeln!(
            s,
            "<figure id=\"{}/{}\">{svg}<figcaption>{}</figcaption></figure>",
            h(&e.id),
            h(&f.id),
            inline(&figure_caption(e, f, extra)),
        );
    }
    for r in extra.replays.get(&e.id).into_iter().flatten() {
        let _ = writeln!(
            s,
            "<h3>Replay: row {}, {}</h3>\n<p>The robot's pose over the trial, its sensors lit by what they sense and \
             each step's reward as colour (press play, or drag the slider).</p>\n{}",
            h(&r.row),
            h(&r.label),
            r.html
        );
    }
}

/// A section's notable differences and explanations, as HTML lists (none when empty).
fn html_notes(s: &mut String, sec: &Section) {
    if !sec.differences.is_empty() {
        s.push_str("<p>Notable differences from the paper:</p><ul>\n");
        for (g, t) in &sec.differences {
            let _ = writeln!(s, "<li class=\"prose\"><b>{}</b> — {}</li>", h(g), inline(t));
        }
        s.push_str("</ul>\n");
    }
    if !sec.notes.is_empty() {
        s.push_str("<p>Explanations:</p><ul>\n");
        for (goals, t) in &sec.notes {
            let _ = writeln!(
                s,
                "<li class=\"prose\"><b>{}</b> — {}</li>",
                h(&goals.join(", ")),
                inline(t)
            );
        }
        s.push_str("</ul>\n");
    }
}

/// `report.html`'s index of the figures by experiment, each linking to its figure (none when
/// there are no figures).
fn html_index(s: &mut String, r: &Results) {
    let rows = index(r);
    if !rows.is_empty() {
        s.push_str("<h2 id=\"figure-index\">Figures by experiment</h2>\n<table><tr>");
        for c in INDEX_HEADER {
            let _ = write!(s, "<th>{}</th>", h(c));
        }
        s.push_str("</tr>\n");
        for [file, exp, fig, kind, row] in rows {
            let _ = writeln!(
                s,
                "<tr><td class=\"text\"><a href=\"#{}/{}\"><code>{}</code></a></td><td class=\"text\">{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td></tr>",
                h(&exp),
                h(&fig),
                h(&file),
                h(&exp),
                h(&fig),
                h(&kind),
                h(&row)
            );
        }
        s.push_str("</table>\n");
    }
}
