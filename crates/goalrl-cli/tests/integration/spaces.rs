//! State spaces of one's own (docs/DEFINITIONS.md, "State spaces"): an experiment learns in a
//! space file or a space written in place, the report compares it with its default, and a bad
//! space is refused before any work, naming the file, the field and the fix.

use crate::common::{fresh, goalrl};
use std::path::Path;

/// A space file: Section 4's attributes with `bins` uniform bins for the wheels and θ.
fn space_file(dir: &Path, bins: u32) -> String {
    let mut t = format!("name = \"mine-{bins}\"\n");
    for a in ["wR", "wL", "theta"] {
        t += &format!(
            "[[attributes]]\nname = \"{a}\"\nbinning = {{ kind = \"uniform\", min = \"-pi\", max = \"pi\", bins = {bins} }}\nangle = {}\n",
            a == "theta"
        );
    }
    for s in ["sL", "sR", "sFL", "sFR", "sRL", "sRR"] {
        t += &format!("[[attributes]]\nname = \"{s}\"\nbinning = {{ kind = \"binary\" }}\n");
    }
    let name = format!("mine-{bins}.toml");
    std::fs::write(dir.join(&name), t).unwrap();
    name
}

/// Table 4's first goals in a space of `space` (a TOML value), against the default's seeds.
fn variant(dir: &Path, id: &str, space: &str) -> std::path::PathBuf {
    let f = dir.join(format!("{id}.toml"));
    std::fs::write(
        &f,
        format!(
            "extends = \"table4-achievement\"\nid = \"{id}\"\nsensitivity = true\nseeds_from = \"table4-achievement\"\n\
             only = [\"aG1\", \"aG2\", \"aG7\"]\nfigure = []\ndiscussion = \"In {{space}}: {{learned}} learned.\"\n\
             space = {space}\n[explain]\naG7 = \"\"\n"
        ),
    )
    .unwrap();
    f
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn a_space_file_and_a_written_space_run_and_are_compared_with_their_default() {
    let d = fresh("spaces-run");
    let file = variant(&d, "fine", &format!("\"{}\"", space_file(&d, 17)));
    let inline = variant(
        &d,
        "centred",
        "{ name = \"c\", attributes = [ { name = \"wR\", binning = { kind = \"centred\", min = \"-pi\", max = \"pi\", values = 9 } }, \
         { name = \"wL\", binning = { kind = \"centred\", min = \"-pi\", max = \"pi\", values = 9 } }, \
         { name = \"theta\", angle = true, binning = { kind = \"centred\", min = \"-pi\", max = \"pi\", values = 9 } }, \
         { name = \"sL\", binning = { kind = \"binary\" } }, { name = \"sR\", binning = { kind = \"binary\" } }, \
         { name = \"sFL\", binning = { kind = \"binary\" } }, { name = \"sFR\", binning = { kind = \"binary\" } }, \
         { name = \"sRL\", binning = { kind = \"binary\" } }, { name = \"sRR\", binning = { kind = \"binary\" } } ] }",
    );
    let out = d.join("out");
    let run = goalrl()
        .args(["run", "table4-achievement"])
        .arg(&file)
        .arg(&inline)
        .args(["--trials", "2", "--steps", "1500", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let r = json(&out.join("results.json"));
    let exps = r["experiments"].as_array().unwrap();
    let space = |i: usize| &exps[i]["space"];
    assert_eq!(space(0)["name"], "section4");
    assert_eq!(space(0)["states"], 46_656);
    assert_eq!(space(1)["name"], "mine-17");
    assert_eq!(space(1)["size"], "17 × 17 × 17 × 2^6");
    assert_eq!(space(1)["q_entries"], 17u64.pow(3) * 64 * 5);
    assert_eq!(space(2)["name"], "c");
    // Every learner row records the states it visited: at least one, at most one per step.
    for e in exps {
        for g in e["goals"].as_array().unwrap() {
            let v = g["states"]["values"].as_array().unwrap();
            assert_eq!(v.len(), 2);
            assert!(v.iter().all(|x| (1.0..=1501.0).contains(&x.as_f64().unwrap())), "{v:?}");
        }
    }
    // The prose's {space}, filled in the report.
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("In `mine-17`, 17 × 17 × 17 × 2^6 = 314,432 states:"),
        "{report}"
    );
    // One comparison: the default first, then by size (the centred space has the default's).
    let c = &r["spaces"][0];
    assert_eq!(c["base"], "table4-achievement");
    let ids: Vec<&str> = c["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["experiment"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["table4-achievement", "centred", "fine"]);
    let goals: Vec<&str> = c["members"][2]["goals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["goal"].as_str().unwrap())
        .collect();
    assert_eq!(goals, ["aG2", "aG7"], "the paper's granularity goals among the rows");
    assert!(
        report.contains("## State spaces compared")
            && report.contains("| fine | mine-17 (17 × 17 × 17 × 2^6) | 314,432 |"),
        "{report}"
    );
    for f in ["learned.svg", "learned.png", "seconds.svg", "seconds.png"] {
        assert!(out.join("figures/spaces").join(f).is_file(), "{f}");
    }
}

#[test]
fn a_bad_space_is_refused_before_any_work_naming_file_field_and_fix() {
    let d = fresh("spaces-bad");
    let bad = d.join("bad.toml");
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "name = \"b\"\n[[attributes]]\nname = \"wR\"\nbinning = { kind = \"edges\", edges = [0, 1, 1] }\n",
            "\"bad.toml\"",
            &[
                "bad.toml: field `attributes[0] (wR).binning.edges[2]`",
                "fix: give finite boundaries in strictly increasing order",
                "experiment.toml",
            ],
        ),
        (
            "",
            "\"section44\"",
            &["experiment.toml: field `space`", "did you mean `section4`?"],
        ),
        (
            "",
            "\"nowhere.toml\"",
            &["experiment.toml: field `space`", "nowhere.toml"],
        ),
        (
            "",
            "{ name = \"w\", attributes = [ { name = \"speed\", binning = { kind = \"binary\" } } ] }",
            &[
                "experiment.toml: field `space`",
                "field `attributes[0].name` `speed` is not something the e-puck observes",
                "fix: use one of wR, wL",
            ],
        ),
    ];
    for (space_text, space, wants) in cases {
        std::fs::write(&bad, space_text).unwrap();
        let exp = d.join("experiment.toml");
        std::fs::write(
            &exp,
            format!("extends = \"table4-achievement\"\nid = \"x\"\nsensitivity = true\nfigure = []\nspace = {space}\n"),
        )
        .unwrap();
        let out = d.join("out");
        let run = goalrl()
            .args(["run"])
            .arg(&exp)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2), "{space}");
        let err = String::from_utf8_lossy(&run.stderr);
        for w in wants {
            assert!(err.contains(w), "{space}: wanted {w}\n{err}");
        }
        assert!(!out.exists(), "nothing written for {space}");
    }
}
