//! Prose that follows the numbers: the `discussion` and `explain` texts of an experiment file are
//! templates whose measured numbers are placeholders, filled from the results they sit beside.
//! A run at another budget or seed gets prose that is true for it; the fixed words explain
//! causes and carry no measured number.
//!
//! **Placeholders** (in braces; `G` a row's goal id, `M` a metric `M1`–`M7`):
//!
//! | placeholder | filled with |
//! |---|---|
//! | `{pattern}` | `agree of of`: goals on which the learned-or-not verdict agrees with the paper |
//! | `{numbers}` | `agree of of`: the paper's printed numbers matched |
//! | `{learned}` | `agree of of`: goals learned against the random policy |
//! | `{space}` | the state space: `` `section4`, 9 × 9 × 9 × 2^6 = 46,656 states `` |
//! | `{G.M}` | ours, `mean ± spread (sd)` or `(95 % CI)`, the experiment's spread, labelled |
//! | `{G.M.mean}` | our mean alone |
//! | `{G.M.paper}` | the paper's printed value (`mean ± spread` when it prints one) |
//! | `{G.M.random}` | the random policy's mean |
//! | `{X:…}` | any of the above for the experiment with id `X` of the same run |
//!
//! Numbers are written as the report's tables write them ([`num`]), so every number of the
//! prose can be found in its table or in `results.json`. A placeholder for another experiment
//! that is not in the run is written as `(not in this run: experiment X)`, which is true.
//! Placeholders are checked when the experiment is loaded ([`check`]): an unknown name, goal or
//! metric is an error naming the file, the field and the fix, before any trial runs.
//! `{{` and `}}` write a brace.

use crate::agreement::Agreement;
use crate::experiment::Spread;
use crate::results::{ExperimentResult, Results};

/// A count with thousands separated: `12,345`.
pub fn thousands(n: u64) -> String {
    let d = n.to_string();
    let mut s = String::new();
    for (i, c) in d.chars().enumerate() {
        if i > 0 && (d.len() - i) % 3 == 0 {
            s.push(',');
        }
        s.push(c);
    }
    s
}

/// A number as the report's tables write it: no decimals from 100 on (and for whole numbers),
/// one from 10, two below.
pub fn num(v: f64) -> String {
    if v.abs() >= 100.0 || v == v.round() {
        format!("{v:.0}")
    } else if v.abs() >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// The label of a spread, as the tables' headers and the prose write it.
pub fn spread_label(s: Spread) -> &'static str {
    match s {
        Spread::Sd => "sd",
        Spread::Ci95 => "95 % CI",
    }
}

/// The spread of `s` of the kind `k` (the experiment's: what its tables and prose show).
pub fn spread_of(s: &goalrl::learn::metrics::Summary, k: Spread) -> f64 {
    match k {
        Spread::Sd => s.sd,
        Spread::Ci95 => s.ci95,
    }
}

/// What a placeholder asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    /// `{pattern}`: how many of the paper's patterns agree ("a of b").
    Pattern,
    /// `{numbers}`: how many of the paper's printed numbers agree.
    Numbers,
    /// `{learned}`: how many rows learned (beat the random policy).
    Learned,
    /// The experiment's state space ([`crate::spaces::SpaceInfo`]).
    Space,
    /// A row's metric: `(goal, metric, part)`, `part` one of "", "mean", "paper", "random".
    Metric(String, String, String),
}

/// A parsed placeholder: its experiment (`None`: the text's own) and field.
#[derive(Debug, Clone, PartialEq)]
pub struct Placeholder {
    /// The experiment named before a `:`, if any.
    pub experiment: Option<String>,
    /// What is asked for.
    pub field: Field,
}

/// A piece of a template: text, or a placeholder.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// Text as written (`{{` and `}}` already made single braces).
    Text(String),
    /// A placeholder to fill.
    Hole(Placeholder),
}

/// Splits a template into text and placeholders; an unclosed brace or an unknown name is an
/// error (its message, without the origin).
pub fn parse(text: &str) -> Result<Vec<Piece>, String> {
    let mut pieces = Vec::new();
    let mut rest = text;
    let mut plain = String::new();
    while let Some(i) = rest.find(['{', '}']) {
        plain.push_str(&rest[..i]);
        let (c, after) = (rest.as_bytes()[i], &rest[i + 1..]);
        if after.starts_with(c as char) {
            plain.push(c as char);
            rest = &after[1..];
            continue;
        }
        if c == b'}' {
            return Err("has a `}` without its `{` (write `}}` for a brace)".into());
        }
        let Some(end) = after.find('}') else {
            return Err("has a `{` without its `}` (write `{{` for a brace)".into());
        };
        pieces.push(Piece::Text(std::mem::take(&mut plain)));
        pieces.push(Piece::Hole(placeholder(&after[..end])?));
        rest = &after[end + 1..];
    }
    plain.push_str(rest);
    pieces.push(Piece::Text(plain));
    Ok(pieces)
}

/// One placeholder's text, between the braces.
fn placeholder(inner: &str) -> Result<Placeholder, String> {
    let (experiment, name) = match inner.split_once(':') {
        Some((x, n)) => (Some(x.trim().to_string()), n.trim()),
        None => (None, inner.trim()),
    };
    let field = match name {
        "pattern" => Field::Pattern,
        "numbers" => Field::Numbers,
        "learned" => Field::Learned,
        "space" => Field::Space,
        _ => {
            let parts: Vec<&str> = name.split('.').collect();
            let ok_metric =
                |m: &str| m.len() == 2 && m.starts_with('M') && ('1'..='7').contains(&m.chars().nth(1).unwrap());
            match parts.as_slice() {
                [g, m] if !g.is_empty() && ok_metric(m) => Field::Metric(g.to_string(), m.to_string(), String::new()),
                [g, m, p] if !g.is_empty() && ok_metric(m) && ["mean", "paper", "random"].contains(p) => {
                    Field::Metric(g.to_string(), m.to_string(), p.to_string())
                }
                _ => {
                    return Err(format!(
                        "has the placeholder `{{{inner}}}`, which is none of {{pattern}}, {{numbers}}, {{learned}}, {{space}}, \
                         {{GOAL.M2}}, {{GOAL.M2.mean}}, {{GOAL.M2.paper}}, {{GOAL.M2.random}} (optionally after `ID:`)"
                    ))
                }
            }
        }
    };
    Ok(Placeholder { experiment, field })
}

/// Checks a template's placeholders against the experiment's goal ids (`goals`): the syntax, and
/// that a goal of the text's own experiment exists. Returns the problem, for the caller's error.
pub fn check(text: &str, goals: &[&str]) -> Result<(), String> {
    for piece in parse(text)? {
        if let Piece::Hole(Placeholder {
            experiment: None,
            field: Field::Metric(g, _, _),
        }) = piece
        {
            if !goals.contains(&g.as_str()) {
                return Err(format!(
                    "has a placeholder for goal `{g}`, which is not a row of this experiment (rows: {})",
                    goals.join(", ")
                ));
            }
        }
    }
    Ok(())
}

/// The template `text` of experiment `e` filled from `all`, the run's results (see the module
/// docs). A text that does not parse (never after [`check`]) is returned as it is.
pub fn fill(text: &str, e: &ExperimentResult, all: &Results) -> String {
    let Ok(pieces) = parse(text) else {
        return text.to_string();
    };
    let mut out = String::new();
    for piece in pieces {
        match piece {
            Piece::Text(t) => out.push_str(&t),
            Piece::Hole(p) => {
                let target = match &p.experiment {
                    None => Some(e),
                    Some(id) => all.experiments.iter().find(|x| &x.id == id),
                };
                match target {
                    Some(x) => out.push_str(&value(&p.field, x)),
                    None => out.push_str(&format!(
                        "(not in this run: experiment {})",
                        p.experiment.as_deref().unwrap_or("")
                    )),
                }
            }
        }
    }
    out
}

/// `agree of of`.
fn count(a: &Agreement, f: &Field) -> String {
    let c = match f {
        Field::Pattern => &a.pattern,
        Field::Numbers => &a.numbers,
        _ => &a.learned,
    };
    format!("{} of {}", c.agree, c.of)
}

/// A placeholder's value in experiment `e`.
fn value(f: &Field, e: &ExperimentResult) -> String {
    let Field::Metric(g, m, part) = f else {
        if *f == Field::Space {
            let s = &e.space;
            return format!("`{}`, {} = {} states", s.name, s.size, thousands(s.states));
        }
        return count(&e.agreement, f);
    };
    let Some(row) = e.goals.iter().find(|r| &r.goal == g) else {
        return format!("(no row {g} in experiment {})", e.id);
    };
    let missing = || format!("(no {m} for {g})");
    match part.as_str() {
        "" => row.metrics.get(m).map_or_else(missing, |s| {
            let spread = spread_of(s, e.spread);
            format!("{} ± {} ({})", num(s.mean), num(spread), spread_label(e.spread))
        }),
        "mean" => row.metrics.get(m).map_or_else(missing, |s| num(s.mean)),
        "random" => row.baseline.get(m).map_or_else(missing, |s| num(s.mean)),
        _ => row.paper.get(m).map_or_else(missing, |p| match p.spread {
            Some(s) => format!("{} ± {}", num(p.mean), num(s)),
            None => num(p.mean),
        }),
    }
}

// The tests of this module: tests/integration/prose.rs.
