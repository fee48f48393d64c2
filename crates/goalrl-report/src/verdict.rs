//! What a reader gets at once: the run's verdict in one or two sentences computed from its
//! results (how much of the paper is reproduced, and what is not, by name), and the legend of
//! every mark, ratio and colour of the report's tables. Both sit on the report's first screen.

use goalrl_repro::agreement::Count;
use goalrl_repro::prose::num;
use goalrl_repro::results::{ExperimentResult, Results};

/// `a of b`.
fn of(c: &Count) -> String {
    format!("{} of {}", c.agree, c.of)
}

/// The goals of `e` on which the paper and ours disagree about learned-or-not, with the side
/// that says learned: `G5, G8 (learned in the paper, not here)`.
fn disagreements(e: &ExperimentResult) -> Option<String> {
    let (mut paper_only, mut ours_only) = (Vec::new(), Vec::new());
    for g in &e.goals {
        match (g.learned.paper, g.learned.reading) {
            (Some(true), Some(false)) => paper_only.push(g.goal.as_str()),
            (Some(false), Some(true)) => ours_only.push(g.goal.as_str()),
            _ => {}
        }
    }
    let mut parts = Vec::new();
    if !paper_only.is_empty() {
        parts.push(format!("{} learned in the paper, not here", paper_only.join(", ")));
    }
    if !ours_only.is_empty() {
        parts.push(format!("{} learned here, not in the paper", ours_only.join(", ")));
    }
    let name = if e.paper.is_empty() { &e.id } else { &e.paper };
    (!parts.is_empty()).then(|| format!("{name}: {}", parts.join("; ")))
}

/// The verdict: one or two sentences, every number from `r` (see the module docs).
pub fn verdict(r: &Results) -> String {
    let a = &r.agreement;
    let quick = if r.config.quick {
        " (a quick budget: not comparable with the paper's)"
    } else {
        ""
    };
    if a.numbers.of == 0 && a.pattern.of == 0 {
        let (learned, rows) = r.experiments.iter().fold((0, 0), |(l, n), e| {
            (l + e.agreement.learned.agree, n + e.agreement.learned.of)
        });
        return format!("{learned} of {rows} rows are learned against a random policy{quick}.");
    }
    let share = a
        .numbers
        .share()
        .map_or(String::new(), |x| format!(" ({} %)", num(100.0 * x)));
    let mut s = format!(
        "This run matches {} of the paper's {} printed numbers{share} and agrees with its learned-or-not pattern \
         for {} goals; {} goals are learned against a random policy{quick}.",
        a.numbers.agree,
        a.numbers.of,
        of(&a.pattern),
        of(&a.learned)
    );
    let not: Vec<String> = r
        .experiments
        .iter()
        .filter(|e| !e.sensitivity)
        .filter_map(disagreements)
        .collect();
    if !not.is_empty() {
        s.push_str(&format!(" Not reproduced: {}.", not.join("; ")));
    } else {
        s.push_str(" Every goal's learned-or-not verdict is the paper's.");
    }
    s
}

/// The legend of the report's marks, ratios and colours, as `(mark, meaning)`; `html` adds the
/// colours, which only the HTML report shows.
pub fn legend(html: bool) -> Vec<(&'static str, &'static str)> {
    let mut v =
        vec![
        ("a/b", "of the b goals (or printed numbers) that can be compared, a agree"),
        ("a/b ≠", "in the summary: some goals' learned-or-not verdicts differ from the paper's (the verdict above names them)"),
        (
            "—",
            "nothing to compare: the paper prints no number there, or a sensitivity run has no random baseline",
        ),
        ("median ours/paper", "the median over the printed numbers of our mean divided by the paper's"),
        ("✓ / ≠", "after our mean: the paper's printed number is matched / not matched (the rule below)"),
        ("×r", "our mean divided by the paper's"),
        (
            "± (second line)",
            "the spread, of the kind the column's head names (sd, or the 95 % CI of the mean), as the paper prints it",
        ),
        (
            "paper / ours",
            "in the learned and valid columns: the paper's verdict, then ours; ✗ marks a goal whose verdicts differ",
        ),
        ("vs random", "learned against the random policy (yes / no), with the random policy's mean and the p-value"),
    ];
    if html {
        v.push((
            "orange cell",
            "a number of ours that does not match the paper's, or a count with disagreements (≠)",
        ));
        v.push((
            "red learned cell",
            "the paper and we disagree on whether the goal is learned (✗)",
        ));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A results.json of two experiments: one goal each, the first disagreeing with the paper.
    fn results(paper: bool, ours: bool) -> Results {
        let goal = |id: &str, p: bool, o: bool| {
            serde_json::json!({"goal": id, "label": "", "arena": "open-5m", "reward": "maintenance",
                "metrics": {}, "paper": {}, "curve": [], "baseline": {}, "baseline_curve": [],
                "learned": {"paper": p, "reading": o, "learned": o}})
        };
        let exp = |id: &str, paper: &str, g: serde_json::Value, agree: usize| {
            serde_json::json!({"id": id, "title": "", "paper": paper, "arena": "open-5m", "reward": "maintenance",
                "trials": 2, "steps": 10, "metrics_shown": [], "spread": "sd", "reward_on": "learning-state",
                "sensitivity": false, "table": "tables/x.csv", "figures": [], "goals": [g],
                "agreement": {"pattern": {"agree": agree, "of": 1}, "numbers": {"agree": 3, "of": 4},
                    "median_ratio": {}, "learned": {"agree": 1, "of": 1}}})
        };
        serde_json::from_value(serde_json::json!({
            "version": 1, "config": {"goalrl": "0", "quick": false},
            "agreement": {"pattern": {"agree": 1 + (paper == ours) as usize, "of": 2}, "numbers": {"agree": 6, "of": 8},
                "median_ratio": {}, "learned": {"agree": 2, "of": 2}},
            "experiments": [exp("small-arena", "Section 4.1", goal("G5", paper, ours), (paper == ours) as usize),
                exp("t1", "Table 1", goal("G1", true, true), 1)]
        }))
        .expect("a valid results.json")
    }

    #[test]
    fn the_verdict_counts_and_names_what_is_not_reproduced() {
        let v = verdict(&results(true, false));
        assert!(
            v.starts_with("This run matches 6 of the paper's 8 printed numbers (75 %)"),
            "{v}"
        );
        assert!(v.contains("pattern for 1 of 2 goals"), "{v}");
        assert!(
            v.ends_with("Not reproduced: Section 4.1: G5 learned in the paper, not here."),
            "{v}"
        );
        let v = verdict(&results(false, true));
        assert!(v.contains("G5 learned here, not in the paper"), "{v}");
        let v = verdict(&results(true, true));
        assert!(
            v.ends_with("Every goal's learned-or-not verdict is the paper's."),
            "{v}"
        );
    }

    #[test]
    fn the_legend_explains_the_html_colours_only_in_html() {
        assert!(legend(true).iter().any(|(m, _)| m.contains("orange")));
        assert!(!legend(false).iter().any(|(m, _)| m.contains("orange")));
        assert!(legend(false).iter().any(|(m, _)| *m == "✓ / ≠"));
    }
}
