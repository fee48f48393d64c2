//! The reports' tables: one data type, written as Markdown ([`md_table`]) or HTML
//! ([`html_table`], each cell's CSS class from its column and content). Its own module so that
//! every section of the report (the experiments', the comparison of state spaces, the claims')
//! writes tables the same way without importing the report module.

use std::fmt::Write;

use crate::markup::{h, inline};

/// A table of strings. A cell's `\n` starts its smaller second line (the report's `two`); `groups`
/// (label, columns spanned) is an optional header row above `header`, naming the metric over
/// its paper and ours columns.
pub(crate) struct Table {
    pub(crate) header: Vec<String>,
    pub(crate) rows: Vec<Vec<String>>,
    pub(crate) groups: Vec<(String, usize)>,
}

impl Table {
    pub(crate) fn new(header: Vec<String>, rows: Vec<Vec<String>>) -> Self {
        Table {
            header,
            rows,
            groups: Vec::new(),
        }
    }
}

pub(crate) fn md_table(s: &mut String, t: &Table) {
    // Markdown has one header row: the group's name goes before each of its columns' names.
    let mut header = t.header.clone();
    let mut col = 0;
    for (name, span) in &t.groups {
        for c in header.iter_mut().skip(col).take(*span) {
            if !name.is_empty() {
                *c = format!("{name} {c}");
            }
        }
        col += span;
    }
    let _ = writeln!(s, "| {} |", header.join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(t.header.len()));
    for row in &t.rows {
        let cells: Vec<String> = row
            .iter()
            .map(|c| match c.split_once('\n') {
                Some((main, sub)) => format!("{main} ({sub})"),
                None => c.clone(),
            })
            .collect();
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
}

/// The CSS class of a cell in column `i` of a table headed `header`.
fn class(header: &str, i: usize, cell: &str) -> &'static str {
    match () {
        _ if i == 0 || header == "rule: condition" || header == "reward" => "text",
        _ if header == "meaning" => "meaning",
        _ if header.starts_with("valid") => "narrow",
        _ if header.starts_with("learned") => "narrow learned",
        _ if cell.contains(" ≠\n") || cell.ends_with(" ≠") => "num differ",
        _ if cell == "—" => "narrow",
        _ if cell.contains('\n') => "num",
        _ if cell.parse::<f64>().is_err() && !cell.starts_with(|c: char| c.is_ascii_digit()) => "text",
        _ => "num",
    }
}

pub(crate) fn html_table(s: &mut String, t: &Table) {
    s.push_str("<table>");
    if t.groups.iter().any(|(n, _)| !n.is_empty()) {
        s.push_str("<tr>");
        for (name, span) in &t.groups {
            if *span > 0 {
                let _ = write!(s, "<th class=\"group\" colspan=\"{span}\">{}</th>", h(name));
            }
        }
        s.push_str("</tr>");
    }
    s.push_str("<tr>");
    for c in &t.header {
        let _ = write!(s, "<th>{}</th>", h(c));
    }
    s.push_str("</tr>\n");
    for row in &t.rows {
        let bad = row.iter().any(|c| c.ends_with('✗'));
        let _ = write!(s, "<tr{}>", if bad { " class=\"bad\"" } else { "" });
        for (i, c) in row.iter().enumerate() {
            let head = t.header.get(i).map(String::as_str).unwrap_or("");
            let body = match c.split_once('\n') {
                Some((main, sub)) => format!("{}<span class=\"sd\">{}</span>", inline(main), inline(sub)),
                None => inline(c),
            };
            let _ = write!(s, "<td class=\"{}\">{body}</td>", class(head, i, c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table>\n");
}
