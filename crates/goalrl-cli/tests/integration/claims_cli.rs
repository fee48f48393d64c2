//! The paper's claims end to end (`goalrl_repro::claims`, the reports' section): a run holds the
//! claims whose experiments it has, tested, and names what would test the others; the report's
//! table says what `results.json` says; a run of one's own experiments has none; and a
//! `granularity-table4-<bins>` experiment beside Table 4 makes the granularity claim testable.

use std::path::Path;

use crate::common::{fresh, goalrl};

/// `goalrl run ARGS --quick --out OUT` (with `extra` flags), which must succeed; returns
/// `results.json`.
fn run(args: &[&str], extra: &[&str], out: &Path) -> serde_json::Value {
    let o = goalrl()
        .arg("run")
        .args(args)
        .arg("--quick")
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

fn claim<'a>(r: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    r["claims"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
}

#[test]
fn a_run_tests_the_claims_of_its_experiments_and_names_what_would_test_the_rest() {
    let d = fresh("claims-table1");
    let out = d.join("out");
    let r = run(&["table1-maintenance"], &[], &out);
    let claims = r["claims"].as_array().unwrap();
    assert!(claims.len() >= 20, "{}", claims.len());
    for c in claims {
        let needs: Vec<&str> = c["needs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        let verdict = c["verdict"].as_str().unwrap();
        let reason = c["reason"].as_str().unwrap();
        if needs == ["table1-maintenance"] {
            // The claims of Table 1 alone are tested at this budget (none needs more trials).
            assert_ne!(verdict, "not-testable", "{}: {reason}", c["id"]);
            assert!(!c["numbers"].as_array().unwrap().is_empty(), "{}", c["id"]);
        } else {
            assert_eq!(verdict, "not-testable", "{}", c["id"]);
            assert!(reason.starts_with("Not in this run: `"), "{reason}");
            let missing = needs.iter().find(|n| **n != "table1-maintenance").unwrap();
            assert!(reason.contains(&format!("`{missing}`")), "{reason}");
        }
        assert!(c["quote"].as_str().unwrap().len() > 20 && c["section"].as_str().unwrap().starts_with("Section"));
    }
    assert!(claim(&r, "granularity")["reason"]
        .as_str()
        .unwrap()
        .contains("granularity-table4-17"));
    // The report's table says what results.json says, claim by claim, after the summary.
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let at = |s: &str| md.find(s).unwrap_or_else(|| panic!("{s} not in report.md"));
    assert!(at("## Summary") < at("## The paper's claims") && at("## The paper's claims") < at("## Run details"));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    for c in claims {
        let words = match c["verdict"].as_str().unwrap() {
            "supported" => "supported",
            "not-supported" => "not supported",
            _ => "not testable here",
        };
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| **{}** (", c["id"].as_str().unwrap())))
            .unwrap();
        assert!(row.ends_with(&format!("| **{words}** |")), "{row}");
        assert!(
            html.contains(&format!("<tr id=\"claim-{}\">", c["id"].as_str().unwrap())),
            "{}",
            c["id"]
        );
    }
}

#[test]
fn a_run_of_ones_own_experiments_has_no_claims() {
    let d = fresh("claims-own");
    let file = d.join("mine.toml");
    std::fs::write(
        &file,
        "id = \"mine\"\narena = \"open-5m\"\ngoals = \"paper-table1\"\nonly = [\"G1\"]\nreward = \"maintenance\"\n",
    )
    .unwrap();
    let out = d.join("out");
    let r = run(&[file.to_str().unwrap()], &[], &out);
    assert!(r.get("claims").is_none(), "{}", r["claims"]);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(!md.contains("The paper's claims"));
}

#[test]
fn a_granularity_run_beside_table4_makes_the_granularity_claim_testable() {
    // A stand-in with Table 4's own bins and seeds (the real granularity runs change the bins):
    // found by its id, it makes the claim testable; its trials are Table 4's, so no goal is
    // achieved more often, and the claim is not supported.
    let d = fresh("claims-granularity");
    let file = d.join("granularity.toml");
    std::fs::write(
        &file,
        "extends = \"table4-achievement\"\nsensitivity = true\nseeds_from = \"table4-achievement\"\n\
         id = \"granularity-table4-17\"\ntitle = \"Stand-in: Table 4 under a granularity run's id\"\nfigure = []\n",
    )
    .unwrap();
    let out = d.join("out");
    // Four trials per row: two against two could not reach p < 0.05.
    let r = run(
        &["table4-achievement", file.to_str().unwrap()],
        &["--trials", "4"],
        &out,
    );
    let g = claim(&r, "granularity");
    assert_eq!(g["verdict"], "not-supported", "{}", g["reason"]);
    let reason = g["reason"].as_str().unwrap();
    assert!(reason.contains("with 17 (`granularity-table4-17`)"), "{reason}");
    assert!(reason.ends_with("significantly more: none."), "{reason}");
    let bins = g["numbers"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["name"] == "bins")
        .unwrap();
    assert_eq!(bins["value"], 17.0);
    // Table 1's claims are not testable in this run.
    assert_eq!(claim(&r, "maintenance-learned")["verdict"], "not-testable");
}
