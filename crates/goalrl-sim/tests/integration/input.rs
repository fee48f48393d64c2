//! Tests of `goalrl_sim::input` (`crates/goalrl-sim/src/input.rs`).

use goalrl_sim::input::*;
use std::path::Path;

#[test]
fn a_misspelt_name_is_told_from_a_missing_file() {
    assert_eq!(misspelt("open5m", &["open-5m", "maze"]), Some("open-5m"));
    assert_eq!(misspelt("moon", &["open-5m", "maze"]), None);
    // An existing file is never a misspelling, however close its name.
    let d = std::env::temp_dir().join(format!("goalrl-misspelt-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("maze");
    std::fs::write(&f, "").unwrap();
    let close = f.display().to_string();
    assert_eq!(misspelt(&close, &[close.trim_end_matches('e')]), None);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_value_message_gives_the_closest_field_and_all_of_them() {
    let m = value_message("unknown field `tua`, expected `tau`");
    assert_eq!(
        m,
        "unknown field `tua`; fix: did you mean `tau`? (the fields here: tau)"
    );
    let m = value_message("unknown variant `first-ordr`, expected one of `instantaneous`, `first-order`");
    assert!(
        m.contains("did you mean `first-order`?") && m.contains("instantaneous, first-order"),
        "{m}"
    );
    let m = value_message("invalid type: string \"x\", expected f64");
    assert!(m.contains("fix: write it as a number"), "{m}");
}

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Spec {
    trials: u32,
    steps: u64,
    #[serde(default)]
    title: String,
}

fn err(text: &str, origin: &str) -> String {
    let e = toml::from_str::<Spec>(text).unwrap_err();
    toml_message(origin, text, &e)
}

#[test]
fn toml_errors_say_where_what_and_the_fix() {
    let m = err("trials = 1.5\nsteps = 10\n", "e.toml");
    assert!(
        m.contains("line 1") && m.contains("write `trials` as an integer, e.g. `trials = 10`"),
        "{m}"
    );
    let m = err("trails = 3\nsteps = 10\n", "e.toml");
    assert!(
        m.contains("unknown field `trails`") && m.contains("did you mean `trials`?"),
        "{m}"
    );
    assert!(m.contains("trials, steps, title"), "the whole list: {m}");
    let m = err("steps = 10\n", "e.toml");
    assert!(
        m.contains("missing field `trials`") && m.contains("add `trials = …`"),
        "{m}"
    );
    let m = err("trials = [1\n", "e.toml");
    assert!(
        m.contains("line 1") && m.contains("| trials = [1") && m.contains("fix: correct the TOML"),
        "{m}"
    );
}

#[test]
fn a_file_that_is_not_toml_is_not_quoted() {
    let secret = "root:$6$secret-hash:20228:0:99999:7:::\nSECRET=s3cr3t\n";
    let d = std::env::temp_dir().join(format!("goalrl-quote-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let named = d.join("secret");
    std::fs::write(&named, "x").unwrap();
    let named = named.display().to_string();
    for origin in [named.as_str(), "/proc/self/environ"] {
        let m = err(secret, origin);
        assert!(
            !m.contains("secret-hash") && !m.contains("s3cr3t") && !m.contains("root"),
            "{m}"
        );
        assert!(
            m.contains("line 1") && m.contains("not quoted") && m.contains("fix: name a TOML file"),
            "{m}"
        );
    }
    // Nor are its values or keys, when it parses.
    let m = err("trials = \"hunter2\"\nsteps = 1\n", &named);
    assert!(!m.contains("hunter2") && m.contains("wrong kind (expected u32)"), "{m}");
    let m = err("password = 1\n", &named);
    assert!(!m.contains("password") && m.contains("does not have"), "{m}");
    // Text of no file (a Python dict) names its keys.
    let m = err("trails = 1\nsteps = 1\n", "<dict>");
    assert!(m.contains("did you mean `trials`"), "{m}");
    // A TOML file's line is quoted, escaped and cut.
    let long = format!("trials = \u{7}{}\n", "x".repeat(500));
    let m = err(&long, "e.toml");
    assert!(m.contains("\\u{7}") && m.chars().count() < 400, "{m}");
}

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
