//! Text for the HTML report: escaping, and the inline Markdown (`**bold**`, `` `code` ``) of the
//! experiment files' texts and the claims' words, shared by [`crate::report`] and
//! [`crate::claims`] (kept apart from both, so neither depends on the other for it).

/// `t` escaped for HTML.
pub(crate) fn h(t: &str) -> String {
    goalrl_draw::esc(t)
}

/// Inline markdown (`**bold**` and `code`) to HTML, for the texts of the experiment files.
pub(crate) fn inline(t: &str) -> String {
    let mut out = String::new();
    let mut bold = false;
    let mut code = false;
    let esc = h(t);
    let mut chars = esc.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '*' && chars.peek() == Some(&'*') {
            chars.next();
            out.push_str(if bold { "</b>" } else { "<b>" });
            bold = !bold;
        } else if c == '`' {
            out.push_str(if code { "</code>" } else { "<code>" });
            code = !code;
        } else {
            out.push(c);
        }
    }
    out
}
