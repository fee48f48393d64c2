//! What comes in from files: bounded reading, and the checks on names and text that end up in
//! file names, SVG and HTML. Shared by the simulator's arena files and the library's
//! experiments, catalogs and rules (`goalrl::input`, `goalrl_repro::validate`).
//!
//! Design decisions:
//!
//! - **Only regular files, at most [`MAX_CONFIG_BYTES`].** A configuration file is a few
//!   kilobytes (the paper's largest, Table 4's catalog, is under 4 KB); `/dev/zero` or a FIFO
//!   named as one would otherwise be read forever or block. The kind and size are checked on the
//!   file's metadata *before* it is opened (opening a FIFO blocks), and the read itself is capped
//!   too, in case the file grows in between.
//! - **Short quotes.** A parser's message quotes the offending line; a one-line 50 MB file would
//!   make a 100 MB message. [`excerpt`] cuts every quoted line to [`EXCERPT_CHARS`] characters and
//!   the message to [`EXCERPT_LINES`] lines; the error types apply it when they are displayed.
//! - **Ids are file names.** An id that names an output file ([`check_id`]) is a short name of
//!   ASCII letters, digits, `-`, `_` and `.`, not starting with a dot: no path separator, no
//!   `..`, no control character, nothing a file system could read differently.
//! - **Text is XML text.** Titles, captions, labels and descriptions are drawn into SVG and
//!   HTML. XML 1.0 cannot hold most control characters (not even escaped), so a report would
//!   fail at rasterisation, after every trial; [`check_text`] refuses them at load instead.

use std::io::Read;
use std::path::Path;

/// The largest configuration file read: 16 MiB.
pub const MAX_CONFIG_BYTES: u64 = 16 << 20;

/// Characters of one line kept by [`excerpt`].
pub const EXCERPT_CHARS: usize = 160;

/// Lines kept by [`excerpt`].
pub const EXCERPT_LINES: usize = 12;

/// The longest id ([`check_id`]).
pub const MAX_ID_CHARS: usize = 64;

/// The longest text field ([`check_text`]): 64 Ki characters.
pub const MAX_TEXT_CHARS: usize = 1 << 16;

/// Reads a configuration file as UTF-8: a regular file (symbolic links followed) of at most
/// [`MAX_CONFIG_BYTES`]. The error says what is wrong and the fix (without the file's name,
/// which the caller adds).
pub fn read_config(path: &Path) -> Result<String, String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read: {e}"))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a device, FIFO or socket)"
        };
        return Err(format!("is {kind}; fix: name a TOML file"));
    }
    let too_big = || {
        format!(
            "is larger than the limit of {} MiB for a configuration file; fix: name the TOML file itself \
             (configuration files are a few kilobytes)",
            MAX_CONFIG_BYTES >> 20
        )
    };
    if meta.len() > MAX_CONFIG_BYTES {
        return Err(too_big());
    }
    let f = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    f.take(MAX_CONFIG_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > MAX_CONFIG_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "is not UTF-8 text (invalid byte at offset {}); fix: save the file as UTF-8",
            e.utf8_error().valid_up_to()
        )
    })
}

/// `message` with every line cut to [`EXCERPT_CHARS`] characters and at most [`EXCERPT_LINES`]
/// lines, each cut marked `…`: for a parser's message, which quotes the file.
pub fn excerpt(message: &str) -> String {
    excerpt_to(message, EXCERPT_CHARS)
}

/// Characters of one line kept by [`shorten`].
pub const MESSAGE_CHARS: usize = 2000;

/// `message` with every line cut to [`MESSAGE_CHARS`]: for a whole message that may quote a
/// value of the file (an id, a path) besides its own words and a nested error with its fix.
pub fn shorten(message: &str) -> String {
    excerpt_to(message, MESSAGE_CHARS)
}

fn excerpt_to(message: &str, chars: usize) -> String {
    let mut out = String::new();
    for (i, line) in message.split('\n').enumerate() {
        if i == EXCERPT_LINES {
            out.push_str("\n…");
            break;
        }
        if i > 0 {
            out.push('\n');
        }
        match line.char_indices().nth(chars) {
            Some((cut, _)) => {
                out.push_str(&line[..cut]);
                out.push('…');
            }
            None => out.push_str(line),
        }
    }
    out
}

/// Checks an id that names an output file. `Err` holds the problem (quoting at most a short
/// excerpt of the id).
pub fn check_id(id: &str) -> Result<(), String> {
    let quoted = || format!("`{}`", excerpt(&id.escape_debug().to_string()).replace('\n', " "));
    if id.is_empty() {
        return Err("is empty".into());
    }
    if id.chars().count() > MAX_ID_CHARS {
        return Err(format!("{} is longer than {MAX_ID_CHARS} characters", quoted()));
    }
    if id.starts_with('.') {
        return Err(format!("{} starts with a dot", quoted()));
    }
    if let Some(c) = id
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.')))
    {
        return Err(format!(
            "{} holds {:?}, which cannot be part of a file name here",
            quoted(),
            c
        ));
    }
    Ok(())
}

/// The fix for an id refused by [`check_id`].
pub const ID_FIX: &str = "use a short name of letters, digits, `-`, `_` and `.` (not starting with a dot), \
                          e.g. `fig2a`: it names an output file";

/// Whether `c` can stand in XML 1.0 text (escaped or not).
pub fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{7e}' | '\u{a0}'..='\u{d7ff}' | '\u{e000}'..='\u{fffd}' | '\u{10000}'..)
}

/// Checks text that is drawn into SVG or HTML: XML characters only (no control characters but
/// tab and newline), at most [`MAX_TEXT_CHARS`].
pub fn check_text(text: &str) -> Result<(), String> {
    if let Some((i, c)) = text.chars().enumerate().find(|(_, c)| !is_xml_char(*c)) {
        return Err(format!(
            "holds the control character {:?} at character {i}, which SVG and HTML cannot show",
            c
        ));
    }
    let n = text.chars().count();
    if n > MAX_TEXT_CHARS {
        return Err(format!(
            "is {n} characters long, more than the {MAX_TEXT_CHARS} allowed"
        ));
    }
    Ok(())
}

/// The fix for text refused by [`check_text`].
pub const TEXT_FIX: &str = "remove control characters (write plain text; tabs and newlines are fine) \
                            and keep it under 64 Ki characters";

/// Characters of the offending line that a TOML syntax error quotes ([`toml_message`]).
pub const QUOTE_CHARS: usize = 80;

/// A TOML error in `text` (read from `origin`) as the user should see it: where (line and
/// column), what, and a fix.
///
/// - **Quotes only TOML.** The offending line is quoted (at most [`QUOTE_CHARS`] characters
///   around the column, control characters escaped) when `origin` is a `.toml` file or no file
///   at all (a built-in, a Python dict). A file of another name where a TOML file belongs
///   (`/etc/shadow`, `/proc/self/environ`) is not quoted, nor are its values or keys: its first
///   line may be a secret, and error messages end up in logs.
/// - **A fix for every kind of mistake.** A wrong type names the field and an example of its
///   kind ("write `steps` as an integer, e.g. `steps = 10`"); an unknown field or value names
///   the closest known one ("did you mean `trials`?") and lists them all; a missing field says
///   to add it; a syntax error points at its line.
pub fn toml_message(origin: &str, text: &str, e: &toml::de::Error) -> String {
    let shown = e.to_string();
    let key = shown
        .lines()
        .last()
        .and_then(|l| l.strip_prefix("in `"))
        .and_then(|l| l.strip_suffix('`'))
        .map(str::to_string);
    let msg = e.message().trim().replace('\n', " ");
    // Text that is not a file the user named (a built-in, a Python dict) is quoted as well.
    let path = Path::new(origin);
    let is_toml = !path.is_file() || path.extension().is_some_and(|x| x.eq_ignore_ascii_case("toml"));
    let mut out = String::new();
    let at = e.span().map(|span| position(text, span.start));
    // With a position the error does not name its key: take it from the line (`key = value`,
    // the value at the column), in a TOML file only.
    let key = key.or_else(|| {
        let (line, col) = at.filter(|_| is_toml)?;
        let content = text.split('\n').nth(line - 1)?;
        let upto: String = content.chars().take(col - 1).collect();
        let (k, _) = upto.rsplit_once('=')?;
        let k = k.trim().trim_start_matches('{').trim_start_matches(',').trim();
        let k = k.rsplit([',', '{']).next()?.trim();
        let bare = !k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || "_-.\"".contains(c));
        bare.then(|| k.replace('"', ""))
    });
    if let Some((line, col)) = at {
        out.push_str(&format!("line {line}, column {col}: "));
    }
    if let Some(k) = key.as_ref().filter(|_| is_toml) {
        out.push_str(&format!("`{k}`: "));
    }
    let (problem, fix) = explain(&msg, key.as_deref(), at.map(|a| a.0));
    // Not a TOML file: nothing of its text is repeated, neither a value nor a key.
    let problem = if is_toml { problem } else { unquoted(&msg) };
    out.push_str(&problem);
    match at {
        Some((line, col)) if is_toml => {
            let content = text.split('\n').nth(line - 1).unwrap_or("");
            out.push_str(&format!("\n  {line} | {}", quote(content, col)));
        }
        Some(_) => out.push_str(
            " (the file's text is not quoted: its name does not end in .toml, so it may not be a configuration file)",
        ),
        None => {}
    }
    let fix = if is_toml || at.is_none() {
        fix
    } else {
        "name a TOML file (is this the file you meant?)".to_string()
    };
    out.push_str(&format!("\nfix: {fix}"));
    out
}

/// A serde error's message for a value that is no text (a Python dict, a list): the problem and
/// its fix, worded as [`toml_message`] words them (an unknown field names the closest known one
/// and lists them all; a wrong type gives an example of the kind wanted).
pub fn value_message(msg: &str) -> String {
    let (problem, fix) = explain(msg.trim(), None, None);
    format!("{problem}; fix: {fix}")
}

/// A parser's message without the file's words: serde quotes the value it found and the key it
/// did not know.
fn unquoted(msg: &str) -> String {
    if msg.starts_with("invalid type") || msg.starts_with("invalid value") || msg.starts_with("invalid length") {
        let expected = msg.split(", expected ").nth(1).unwrap_or("another kind");
        format!("a value of the wrong kind (expected {expected})")
    } else if msg.starts_with("unknown field") {
        "a field this kind of file does not have".to_string()
    } else if msg.starts_with("unknown variant") {
        "a value the field does not take".to_string()
    } else {
        msg.to_string()
    }
}

/// 1-based line and column (in characters) of byte `at` in `text`.
fn position(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// `line` cut to [`QUOTE_CHARS`] characters around `col`, control characters escaped.
fn quote(line: &str, col: usize) -> String {
    let chars: Vec<char> = line.trim_end_matches('\r').chars().collect();
    let from = col
        .saturating_sub(QUOTE_CHARS / 2)
        .min(chars.len().saturating_sub(QUOTE_CHARS));
    let to = (from + QUOTE_CHARS).min(chars.len());
    let mut s: String = if from > 0 { "…".into() } else { String::new() };
    for c in &chars[from..to] {
        if c.is_control() {
            s.extend(c.escape_debug());
        } else {
            s.push(*c);
        }
    }
    if to < chars.len() {
        s.push('…');
    }
    s
}

/// The problem (reworded where serde's words are terse) and its fix.
fn explain(msg: &str, key: Option<&str>, line: Option<usize>) -> (String, String) {
    let field = key.map(|k| k.rsplit('.').next().unwrap_or(k)).unwrap_or("the value");
    if let Some(rest) = msg.strip_prefix("invalid type: ") {
        let expected = rest.split(", expected ").nth(1).unwrap_or("");
        let (kind, example) = kind_of(expected);
        let fix = match key {
            Some(_) => format!("write `{field}` as {kind}, e.g. `{field} = {example}`"),
            None => format!("write it as {kind}, e.g. {example}"),
        };
        return (msg.to_string(), fix);
    }
    for (what, noun) in [("unknown field `", "fields"), ("unknown variant `", "values")] {
        if let Some(rest) = msg.strip_prefix(what) {
            let (name, tail) = rest.split_once('`').unwrap_or((rest, ""));
            let known: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
            let close = closest(name, &known);
            let kind = if noun == "fields" { "field" } else { "value" };
            let problem = format!("unknown {kind} `{name}`");
            let list = known.join(", ");
            let fix = match close {
                Some(c) => format!("did you mean `{c}`? (the {noun} here: {list})"),
                None if known.is_empty() => "remove it".to_string(),
                None => format!("use one of the {noun} here: {list}"),
            };
            return (problem, fix);
        }
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or(rest);
        return (
            msg.to_string(),
            format!("add `{name} = …` (docs/ describe each file's fields)"),
        );
    }
    let fix = match line {
        Some(l) => format!("correct the TOML at line {l} (the quoted line, at the column given)"),
        None => "correct the value (docs/ describe each file's fields)".to_string(),
    };
    (msg.to_string(), fix)
}

/// Serde's name of an expected type, in words, with an example value.
fn kind_of(expected: &str) -> (&'static str, &'static str) {
    let e = expected.to_ascii_lowercase();
    if ["u8", "u16", "u32", "u64", "usize", "i32", "i64", "integer"]
        .iter()
        .any(|t| e.contains(t))
    {
        ("an integer", "10")
    } else if ["f32", "f64", "float"].iter().any(|t| e.contains(t)) {
        ("a number", "0.5")
    } else if e.contains("bool") {
        ("true or false", "true")
    } else if e.contains("string") || e.contains("char") || e.contains("path") {
        ("text in quotes", "\"…\"")
    } else if e.contains("sequence") || e.contains("array") || e.contains("tuple") {
        ("a list in brackets", "[…]")
    } else if e.contains("map") || e.contains("struct") || e.contains("table") {
        ("a table", "{ … }")
    } else {
        ("the kind the field takes", "…")
    }
}

/// The built-in `name` was probably meant to be: `name` is no existing file and is within a few
/// letters of one of `builtins`. Loaders that take "a built-in name or a path" report such a
/// name as a misspelling ("did you mean `open-5m`?") rather than as a missing file, whichever
/// front end called them.
pub fn misspelt<'a>(name: &str, builtins: &[&'a str]) -> Option<&'a str> {
    if std::path::Path::new(name).exists() {
        return None;
    }
    closest(name, builtins)
}

/// The closest of `candidates` to `name`, when it is close enough to be a misspelling.
pub fn closest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(&name.to_lowercase(), &c.to_lowercase()), *c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| c)
}

// The tests of this module: tests/integration/input.rs.
