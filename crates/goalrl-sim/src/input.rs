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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_plain_file_names() {
        for ok in ["fig2a", "G1", "table1-maintenance", "a.b_c-1"] {
            assert_eq!(check_id(ok), Ok(()), "{ok}");
        }
        for bad in [
            "", "../../x", "/abs/x", "a\u{0}b", ".hidden", "a b", "a/b", "a\\b", "é", "..",
        ] {
            assert!(check_id(bad).is_err(), "{bad:?}");
        }
        let long = "x".repeat(MAX_ID_CHARS + 1);
        assert!(check_id(&long).unwrap_err().contains("longer"));
    }

    #[test]
    fn text_refuses_what_xml_cannot_hold() {
        assert_eq!(check_text("Wall following — «ok»\n\ttabbed"), Ok(()));
        for bad in ["a\u{1}b", "\u{0}", "x\u{7f}", "\u{fffe}", "\u{85}"] {
            assert!(check_text(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn excerpts_are_short() {
        let long = format!("line 1\n{}\n", "z".repeat(50_000_000 / 1000));
        let e = excerpt(&long);
        assert!(e.len() < 2 * EXCERPT_CHARS && e.contains('…'), "{}", e.len());
        let many = "x\n".repeat(100);
        assert_eq!(excerpt(&many).lines().count(), EXCERPT_LINES + 1);
        assert_eq!(excerpt("short"), "short");
    }

    #[test]
    fn only_small_regular_files_are_read() {
        let dir = std::env::temp_dir().join(format!("goalrl-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(read_config(&dir).unwrap_err().contains("folder"));
        #[cfg(unix)]
        assert!(read_config(Path::new("/dev/zero"))
            .unwrap_err()
            .contains("not a regular file"));
        let big = dir.join("big.toml");
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(MAX_CONFIG_BYTES + 1).unwrap();
        assert!(read_config(&big).unwrap_err().contains("16 MiB"));
        let ok = dir.join("ok.toml");
        std::fs::write(&ok, "name = 'x'\n").unwrap();
        assert_eq!(read_config(&ok).unwrap(), "name = 'x'\n");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
