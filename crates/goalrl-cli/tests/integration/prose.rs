//! Prose that follows the numbers: every number in a report's prose — the experiments'
//! discussions and explanations (templates filled from the results), the notable differences
//! and the verdict sentences, each marked `class="prose"` in `report.html` — is a number of the
//! `results.json` it sits beside, written as the report writes numbers. The quick reproduction's
//! report is checked by `reproduce::the_quick_reproduction_matches_the_golden_files…`; this
//! module holds the check and tests of the check itself.
//!
//! Not counted as numbers: digits inside a word (`aG5`, `M2`, `fig5a`), references (`Equation
//! 7`, `Table 4`, `Section 4.1`), and the spread's label (`95 % CI`). The glossary of
//! definitions (σ = 1, ρ = 0.9: the paper's parameters) is not prose of a run and is not marked.

use std::collections::BTreeSet;

/// The texts of the report's elements marked `class="prose"`, tags removed.
pub fn prose(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("class=\"prose\"") {
        let start = rest[i..].find('>').map_or(rest.len(), |j| i + j + 1);
        let tag = if rest[..i].ends_with("<li ") { "</li>" } else { "</p>" };
        let end = rest[start..].find(tag).map_or(rest.len(), |j| start + j);
        out.push(strip_tags(&rest[start..end]));
        rest = &rest[end..];
    }
    out
}

fn strip_tags(s: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for c in s.chars() {
        match c {
            '<' => inside = true,
            '>' => inside = false,
            _ if !inside => out.push(c),
            _ => {}
        }
    }
    out.replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">")
}

/// The numbers of a text (see the module docs for what is not one).
pub fn numbers(text: &str) -> Vec<String> {
    let text = text.replace("95 % CI", "").replace("95% CI", "");
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let prev = if i > 0 { Some(chars[i - 1]) } else { None };
        let starts = c.is_ascii_digit() && !prev.is_some_and(|p| p.is_alphanumeric() || p == '_' || p == '.');
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len()
            && (chars[j].is_ascii_digit()
                || ((chars[j] == ',' || chars[j] == '.') && chars.get(j + 1).is_some_and(|d| d.is_ascii_digit())))
        {
            j += 1;
        }
        let word_follows = chars.get(j).is_some_and(|d| d.is_alphabetic());
        let before: String = chars[..i].iter().collect();
        let reference = [
            "Equation ",
            "Equations ",
            "Table ",
            "Tables ",
            "Section ",
            "Sections ",
            "Figure ",
            "Eq. ",
        ]
        .iter()
        .any(|r| before.ends_with(r))
            || before.ends_with(" and ")
                && ["Equation", "Table", "Section"].iter().any(|r| {
                    before
                        .trim_end_matches(" and ")
                        .rsplit(' ')
                        .nth(1)
                        .is_some_and(|w| w.starts_with(r))
                });
        if !word_follows && !reference {
            let negative = prev == Some('−') || prev == Some('-') && i >= 2 && chars[i - 2] == ' ';
            let n: String = chars[i..j].iter().collect();
            found.push(if negative { format!("-{n}") } else { n });
        }
        i = j;
    }
    found
}

/// How the report may write a number `v` of the results: as its tables do (no decimals from
/// 100, one from 10, two below), with thousands separators, as a ratio's two decimals, and as
/// a percentage of a share.
fn forms(v: f64, into: &mut BTreeSet<String>) {
    let table = if v.abs() >= 100.0 || v == v.round() {
        format!("{v:.0}")
    } else if v.abs() >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    };
    into.insert(table);
    for d in 0..=3 {
        into.insert(format!("{v:.d$}"));
    }
    into.insert(goalrl_draw::thousands(v.round().abs() as u64));
    into.insert(format!("{:.0}", 100.0 * v));
    into.insert(format!("{:.1}", 100.0 * v));
}

/// Every form of every number in `results` (see [`forms`]), and the ratios ours / paper of every
/// metric the paper prints.
pub fn allowed(results: &serde_json::Value) -> BTreeSet<String> {
    let mut set = BTreeSet::new();
    fn walk(v: &serde_json::Value, set: &mut BTreeSet<String>) {
        match v {
            serde_json::Value::Number(n) => forms(n.as_f64().unwrap_or(0.0), set),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, set)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, set)),
            _ => {}
        }
    }
    walk(results, &mut set);
    for e in results["experiments"].as_array().into_iter().flatten() {
        for g in e["goals"].as_array().into_iter().flatten() {
            for (m, p) in g["paper"].as_object().into_iter().flatten() {
                let (ours, paper) = (g["metrics"][m]["mean"].as_f64(), p["mean"].as_f64());
                if let (Some(o), Some(p)) = (ours, paper.filter(|p| p.abs() > 1e-9)) {
                    set.insert(format!("{:.2}", o / p));
                }
            }
        }
    }
    set
}

/// The numbers of the report's prose that are not numbers of its results: `(text, number)`.
pub fn strangers(html: &str, results: &serde_json::Value) -> Vec<(String, String)> {
    let ok = allowed(results);
    let mut bad = Vec::new();
    for text in prose(html) {
        for n in numbers(&text) {
            let plain = n.replace(',', "");
            if !ok.contains(&n) && !ok.contains(&plain) {
                bad.push((text.chars().take(160).collect(), n));
            }
        }
    }
    bad
}

#[test]
fn the_check_finds_numbers_and_leaves_words_and_references_alone() {
    let n = numbers("aG5 4,387 ± 191 (95 % CI); M2 of G12 in Table 4 (Equation 7 and 8), 0.9 and −1.5; fig5a 3rd");
    assert_eq!(n, ["4,387", "191", "8", "0.9", "-1.5"]);
    let html = r#"<p>fixed 12</p><p class="prose">ours <b>4,390</b> against 6,521</p><li class="prose"><b>G1</b> — M2: 12 vs 7</li>"#;
    assert_eq!(prose(html), ["ours 4,390 against 6,521", "G1 — M2: 12 vs 7"]);
    let results = serde_json::json!({"experiments": [{"goals": [{"metrics": {"M2": {"mean": 4390.0}}, "paper": {"M2": {"mean": 6521.0}}}]}]});
    // 4,390 and 6,521 are results; 0.67 is their ratio; 12 and 7 are not in these results.
    let bad: Vec<String> = strangers(html, &results).into_iter().map(|(_, n)| n).collect();
    assert_eq!(bad, ["12", "7"]);
    assert!(allowed(&results).contains("0.67"));
}
