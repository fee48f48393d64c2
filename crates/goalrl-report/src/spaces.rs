//! The report's "State spaces compared" (`report.md`, `report.html`): one table per default whose space other experiments of
//! the run vary ([`goalrl_repro::spaces`]), and two charts over all of them — goals learned
//! against the random policy, and the seconds a learner trial took — by space.
//!
//! Everything but the time column comes from `results.json`. The time is this run's: the
//! seconds the learner's chain trials took on the worker that ran them (so CPU time, one trial
//! a thread), from the run's statistics, for the trials run in this call (a trial taken from the
//! journal has no time: "—").

use std::collections::BTreeMap;
use std::fmt::Write as _;

use goalrl_repro::prose::{num, thousands};
use goalrl_repro::spaces::{SpaceComparison, SpaceMember};
use goalrl_repro::sweep::SweepChart;

use goalrl_repro::results::Results;

use crate::markup::{h, inline};
use crate::table::{html_table, md_table, Table};

/// Per experiment, the learner's chain trials run in the call and their seconds
/// ([`goalrl_repro::pipeline::RunStats::learner_trials`]); `None` when the run is not known.
pub type Timings<'a> = Option<&'a BTreeMap<String, (u64, f64)>>;

/// The anchor and title of the section.
pub const ANCHOR: (&str, &str) = ("spaces", "State spaces compared");

/// The charts' files, relative to the output folder.
pub const CHARTS: [(&str, &str); 2] = [
    ("figures/spaces/learned", "goals learned vs random"),
    ("figures/spaces/seconds", "seconds per learner trial"),
];

const INTRO: &str = "Experiments of this run that differ from a default only in their state space: the same goals, \
trial seeds and budget, each against a random baseline in its own space, so the differences come from the space \
alone (docs/REPRODUCTION.md, \"Granularity\" and \"Nine values: two readings\"). *states* is the space's size, \
*Q-table* its full size in entries (states × actions; a tabular learner allocates only the states it visits), \
*visited* the distinct learning states a learner trial visits (mean over rows and trials). For the goals the paper \
says its 9 bins kept from being achieved (Section 4.4), M2 is the learner's mean count (the random policy's after \
the slash) and the mark says whether it is learned against random (✓) or not (✗). *s / trial* is this run's CPU \
time per learner trial on the machine of the run details.";

/// Seconds per learner trial of `experiment` in this run, if it ran any.
fn seconds(times: Timings, experiment: &str) -> Option<f64> {
    let (n, secs) = times?.get(experiment)?;
    (*n > 0).then(|| secs / *n as f64)
}

fn table(c: &SpaceComparison, times: Timings) -> Table {
    let goals: Vec<String> = c
        .members
        .iter()
        .flat_map(|m| m.goals.iter().map(|g| g.goal.clone()))
        .fold(Vec::new(), |mut v, g| {
            if !v.contains(&g) {
                v.push(g);
            }
            v
        });
    let mut header: Vec<String> = [
        "experiment",
        "space",
        "states",
        "Q-table",
        "visited",
        "pattern",
        "numbers",
        "learned",
        "s / trial",
    ]
    .map(String::from)
    .to_vec();
    header.extend(goals.iter().map(|g| format!("{g} M2")));
    let rows = c.members.iter().map(|m| row(m, &goals, times)).collect();
    Table::new(header, rows)
}

fn row(m: &SpaceMember, goals: &[String], times: Timings) -> Vec<String> {
    let count = |c: goalrl_repro::agreement::Count| format!("{}/{}", c.agree, c.of);
    let mut row = vec![
        m.experiment.clone(),
        format!("{} ({})", m.space.name, m.space.size),
        thousands(m.space.states),
        thousands(m.space.q_entries),
        num(m.states_visited.round()),
        count(m.pattern),
        count(m.numbers),
        count(m.learned),
        seconds(times, &m.experiment).map_or_else(|| "—".to_string(), |s| format!("{s:.2}")),
    ];
    row.extend(goals.iter().map(|id| match m.goals.iter().find(|g| &g.goal == id) {
        Some(g) => {
            let mark = match g.learned {
                Some(true) => " ✓",
                Some(false) => " ✗",
                None => "",
            };
            format!("{} / {}{mark}", num(g.m2), num(g.random_m2))
        }
        None => "—".to_string(),
    }));
    row
}

/// The two charts' data: per default (a line each), goals learned and seconds per trial at each
/// space (x: the spaces' names, from the fewest states to the most).
pub fn charts(r: &Results, times: Timings) -> Vec<SweepChart> {
    let mut spaces: Vec<(u64, String)> = r
        .spaces
        .iter()
        .flat_map(|c| c.members.iter().map(|m| (m.space.states, m.space.name.clone())))
        .collect();
    spaces.sort();
    spaces.dedup();
    let values: Vec<String> = spaces.into_iter().map(|(_, n)| n).collect();
    let series = |f: &dyn Fn(&SpaceMember) -> Option<f64>| -> Vec<(String, Vec<Option<f64>>)> {
        r.spaces
            .iter()
            .map(|c| {
                let at = values
                    .iter()
                    .map(|v| c.members.iter().find(|m| &m.space.name == v).and_then(f))
                    .collect();
                (c.paper.clone(), at)
            })
            .collect()
    };
    let learned = series(&|m| Some(m.learned.agree as f64));
    let secs = series(&|m| seconds(times, &m.experiment));
    [learned, secs]
        .into_iter()
        .zip(CHARTS)
        .map(|(series, (_, metric))| SweepChart {
            field: "state space".to_string(),
            values: values.clone(),
            metric: metric.to_string(),
            axis: metric.to_string(),
            series,
        })
        .collect()
}

/// `report.md`'s section (nothing when the run compares no spaces).
pub fn markdown(s: &mut String, r: &Results, times: Timings) {
    if r.spaces.is_empty() {
        return;
    }
    let _ = writeln!(s, "<a id=\"{}\"></a>\n## {}\n\n{INTRO}\n", ANCHOR.0, ANCHOR.1);
    for (file, what) in CHARTS {
        let _ = writeln!(s, "![{what}]({file}.svg)\n");
    }
    for c in &r.spaces {
        let _ = writeln!(s, "**{} (`{}`)**\n", c.paper, c.base);
        md_table(s, &table(c, times));
        let _ = writeln!(s);
    }
}

/// `report.html`'s section, with the charts' SVG from `svgs`.
pub fn html(s: &mut String, r: &Results, svgs: &BTreeMap<String, String>, times: Timings) {
    if r.spaces.is_empty() {
        return;
    }
    let _ = writeln!(s, "<h2 id=\"{}\">{}</h2>\n<p>{}</p>", ANCHOR.0, ANCHOR.1, inline(INTRO));
    for (file, what) in CHARTS {
        if let Some(svg) = svgs.get(&format!("{file}.svg")) {
            let _ = writeln!(
                s,
                "<figure>{}<figcaption>{}</figcaption></figure>",
                svg.trim_start_matches(|c| c != '<'),
                h(what)
            );
        }
    }
    for c in &r.spaces {
        let _ = writeln!(s, "<h3>{} (<code>{}</code>)</h3>", h(&c.paper), h(&c.base));
        html_table(s, &table(c, times));
    }
}
