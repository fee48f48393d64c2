//! The reports' section on the paper's claims, right after the summary: one table of every
//! claim `results.json` holds (`goalrl_repro::claims`) — where the paper says it, its words, the
//! test, this run's numbers in words and the verdict — and a line counting the verdicts.
//!
//! Design decision: the section only renders; every verdict and number is the library's,
//! computed from the run's results, so the report and `results.json` cannot disagree. The
//! summary above it (the report's first screen) is left as it is. A run without claims (a
//! sweep, one's own experiments) has no such section.

use std::fmt::Write;

use goalrl_repro::agreement::ALPHA;
use goalrl_repro::claims::{tally, Claim, ClaimVerdict};
use goalrl_repro::results::Results;

/// The section's anchor and title, for the table of contents.
pub const ANCHOR: (&str, &str) = ("claims", "The paper's claims");

const HEADER: [&str; 5] = ["claim", "the paper says", "test", "this run", "verdict"];

/// The paragraph above the table: what the section is and how many claims each verdict has.
fn intro(r: &Results) -> String {
    let [yes, no, untestable] = tally(&r.claims);
    let budget = if r.config.quick {
        " This is a quick run: the verdicts are this small budget's, not the paper's budget's."
    } else {
        ""
    };
    format!(
        "The paper's qualitative conclusions (Sections 3–6), quoted, each tested on this run's results with the \
         statistic stated: **{yes} supported, {no} not supported, {untestable} not testable here** (the experiments \
         they need are not in this run, or its sizes cannot reach p < {ALPHA}). \"Learned\" is the test against the \
         random policy of the summary's rules. The reasons for each test are in docs/REPRODUCTION.md of the project, \
         \"The paper's claims\"; `results.json` holds every claim's numbers under `claims`.{budget}"
    )
}

/// The verdict's CSS class.
fn class(v: ClaimVerdict) -> &'static str {
    match v {
        ClaimVerdict::Supported => "supported",
        ClaimVerdict::NotSupported => "not-supported",
        ClaimVerdict::NotTestable => "not-testable",
    }
}

/// A table cell of Markdown: no pipes, no line breaks.
fn md_cell(t: &str) -> String {
    t.replace('|', "\\|").replace('\n', " ")
}

/// `report.md`'s section (nothing when the run has no claims).
pub fn md(s: &mut String, r: &Results) {
    if r.claims.is_empty() {
        return;
    }
    let _ = writeln!(s, "<a id=\"{}\"></a>\n## {}\n\n{}\n", ANCHOR.0, ANCHOR.1, intro(r));
    let _ = writeln!(s, "| {} |", HEADER.join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(HEADER.len()));
    for c in &r.claims {
        let _ = writeln!(
            s,
            "| **{}** ({}) | *“{}”* | {} | {} | **{}** |",
            c.id,
            c.section,
            md_cell(&c.quote),
            md_cell(&c.test),
            md_cell(&c.reason),
            c.verdict.words()
        );
    }
    let _ = writeln!(s);
}

/// One claim's row of `report.html`'s table.
fn html_row(s: &mut String, c: &Claim) {
    let inline = crate::markup::inline;
    let _ = writeln!(
        s,
        "<tr id=\"claim-{id}\"><td class=\"text\"><b>{id}</b><span class=\"sd\">{}</span></td>\
         <td class=\"text quote\">“{}”</td><td class=\"text\">{}</td><td class=\"text\">{}</td>\
         <td class=\"claim-verdict {}\">{}</td></tr>",
        crate::markup::h(&c.section),
        crate::markup::h(&c.quote),
        inline(&c.test),
        inline(&c.reason),
        class(c.verdict),
        c.verdict.words(),
        id = crate::markup::h(&c.id),
    );
}

/// `report.html`'s section (nothing when the run has no claims).
pub fn html(s: &mut String, r: &Results) {
    if r.claims.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "<h2 id=\"{}\">{}</h2>\n<p>{}</p>\n<table class=\"claims\"><tr>",
        ANCHOR.0,
        ANCHOR.1,
        crate::markup::inline(&intro(r))
    );
    for h in HEADER {
        let _ = write!(s, "<th>{h}</th>");
    }
    s.push_str("</tr>\n");
    for c in &r.claims {
        html_row(s, c);
    }
    s.push_str("</table>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn results(claims: serde_json::Value) -> Results {
        serde_json::from_value(serde_json::json!({
            "version": 1, "config": {"goalrl": "0", "quick": true},
            "agreement": {"pattern": {"agree": 0, "of": 0}, "numbers": {"agree": 0, "of": 0},
                "median_ratio": {}, "learned": {"agree": 0, "of": 0}},
            "claims": claims, "experiments": []
        }))
        .expect("a valid results.json")
    }

    #[test]
    fn the_section_renders_every_claim_with_its_verdict() {
        let r = results(serde_json::json!([
            {"id": "a-claim", "section": "Section 4.1", "quote": "the robot | learnt", "test": "a test",
             "needs": ["table1-maintenance"], "numbers": [{"name": "p", "value": 0.01}],
             "verdict": "supported", "reason": "p = 0.010"},
            {"id": "b-claim", "section": "Section 4.4", "quote": "q", "test": "t", "needs": ["granularity-table4-<bins>"],
             "verdict": "not-testable", "reason": "Not in this run: `granularity-table4-<bins>`."}
        ]));
        let mut md_text = String::new();
        md(&mut md_text, &r);
        assert!(
            md_text.contains("1 supported, 0 not supported, 1 not testable here"),
            "{md_text}"
        );
        assert!(
            md_text.contains("| **a-claim** (Section 4.1) | *“the robot \\| learnt”* |"),
            "{md_text}"
        );
        assert!(md_text.contains("quick run"), "{md_text}");
        let mut html_text = String::new();
        html(&mut html_text, &r);
        assert!(
            html_text.contains("<td class=\"claim-verdict not-testable\">not testable here</td>"),
            "{html_text}"
        );
        assert!(
            html_text.contains("<code>granularity-table4-&lt;bins&gt;</code>"),
            "{html_text}"
        );
        // No claims, no section.
        let none = results(serde_json::json!([]));
        let (mut a, mut b) = (String::new(), String::new());
        md(&mut a, &none);
        html(&mut b, &none);
        assert!(a.is_empty() && b.is_empty());
    }
}
