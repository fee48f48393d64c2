//! Tests of `goalrl_repro::validate` (`crates/goalrl-repro/src/validate/mod.rs`).

use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::compound::Compound;
use goalrl_repro::experiment::BudgetOverrides;
use goalrl_repro::experiment::Experiment;
use goalrl_repro::validate::*;

const MINI: &str = "id = \"mini\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\", \"G2\"]\nreward = \"maintenance\"\ntrials = 2\nsteps = 100\n";

fn err(text: &str) -> String {
    Experiment::from_toml(text, "x.toml", None).unwrap_err().to_string()
}

fn figure(id: &str) -> String {
    format!("[[figure]]\nid = \"{id}\"\nkind = \"trajectory\"\nrow = \"G1\"\n")
}

#[test]
fn ids_that_name_files_are_plain_names() {
    for bad in ["../../x", "/abs/x", "a\\u0000b", ".hidden", "a b"] {
        let e = err(&format!("{MINI}{}", figure(bad)));
        assert!(
            e.contains("figure[0].id") && e.contains("fix: use a short name"),
            "{bad}: {e}"
        );
        let e = err(&MINI.replace("id = \"mini\"", &format!("id = \"{bad}\"")));
        assert!(e.contains("field `id`"), "{bad}: {e}");
    }
    let rows = "id = \"r\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nreward = \"maintenance\"\n[[row]]\ngoal = \"G1\"\nname = \"../up\"\n";
    assert!(err(rows).contains("row[0].name"), "{}", err(rows));
    Experiment::from_toml(&format!("{MINI}{}", figure("fig-2a.v1")), "x.toml", None).unwrap();
}

#[test]
fn a_metric_named_twice_is_refused() {
    let e = err(&format!("{MINI}metrics = [\"M1\", \"M2\", \"M1\"]\n"));
    assert!(
        e.contains("metrics[2]") && e.contains("metrics[0]") && e.contains("fix"),
        "{e}"
    );
    Experiment::from_toml(&format!("{MINI}metrics = [\"M1\", \"M2\"]\n"), "x.toml", None).unwrap();
}

#[test]
fn duplicates_are_refused_at_load() {
    let e = err(&format!("{MINI}{}{}", figure("f"), figure("f")));
    assert!(e.contains("figure[1].id") && e.contains("figure[0]"), "{e}");
    let rows = "id = \"r\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nreward = \"maintenance\"\n\
                [[row]]\ngoal = \"G1\"\n[[row]]\ngoal = \"G2\"\nname = \"G1\"\n";
    assert!(
        err(rows).contains("row[1].name") && err(rows).contains("twice"),
        "{}",
        err(rows)
    );
    let cat = "name='x'\nkind='state'\nspace='section4'\n[[goal]]\nid='G1'\nvalues=[0,0,0,0,0,0,0,0,0]\n\
               [[goal]]\nid='G1'\nvalues=[1,0,0,0,0,0,0,0,0]\n";
    let e = Catalog::from_toml(cat, "c.toml").unwrap_err().to_string();
    assert!(e.contains("goal[1].id") && e.contains("twice"), "{e}");
    let rules = "name = \"twice\"\nspace = \"section5\"\ngoals = [\"section5-goals\", \"section5-goals\"]\n\
                 [[rule]]\nwhen = \"true\"\ntype = \"maintenance\"\ngoal = \"forward\"\n";
    let spec = goalrl::learn::reward::compound::parse_rules(rules, "r.toml").unwrap();
    let e = Compound::from_spec(&spec, "r.toml", None, &Default::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("goals[1]") && e.contains("ambiguous"), "{e}");
    // Across the experiments of one run: figures live under their experiment's id, so two
    // experiments may share a figure id (as `extends` makes them), but two ids that name
    // the same files (equal, or equal but for case) are refused, naming both files.
    let a = Experiment::from_toml(&format!("{MINI}{}", figure("f")), "a.toml", None).unwrap();
    let b_text = MINI.replace("id = \"mini\"", "id = \"other\"");
    let b = Experiment::from_toml(&format!("{b_text}{}", figure("f")), "b.toml", None).unwrap();
    together(&[a.clone(), b]).unwrap();
    let c_text = MINI.replace("id = \"mini\"", "id = \"Mini\"");
    let c = Experiment::from_toml(&c_text, "c.toml", None).unwrap();
    let e = together(&[a.clone(), c]).unwrap_err().to_string();
    assert!(
        e.contains("a.toml") && e.contains("c.toml") && e.contains("another `id`"),
        "{e}"
    );
    assert!(together(&[a.clone(), a]).is_err());
}

#[test]
fn numbers_the_f32_table_cannot_hold_are_refused() {
    for (section, field, v) in [
        ("reward_params", "sigma", "1e39"),
        ("reward_params", "phi", "-1e39"),
        ("learner", "q_init", "1e39"),
        ("learner", "q_init", "-1e39"),
        ("reward_params", "sigma", "1e30"),
    ] {
        let e = err(&format!("{MINI}[{section}]\n{field} = {v}\n"));
        assert!(
            e.contains(&format!("{section}.{field}")) && e.contains("f32"),
            "{field} {v}: {e}"
        );
    }
    let e = err(&format!("{MINI}[learner]\nplanning_steps = 4000000000\n"));
    assert!(e.contains("learner.planning_steps"), "{e}");
    Experiment::from_toml(
        &format!("{MINI}[reward_params]\nsigma = 1e20\nphi = -1e20\n"),
        "x.toml",
        None,
    )
    .unwrap();
}

#[test]
fn budgets_that_cannot_be_allocated_or_finished_are_refused_with_the_limit() {
    let e = err(&MINI.replace("steps = 100", "steps = 1000000000000000"));
    assert!(e.contains("field `steps`") && e.contains("100000000"), "{e}");
    let e = err(&MINI.replace("trials = 2", "trials = 4000000000"));
    assert!(e.contains("field `trials`") && e.contains("10000"), "{e}");
    let e = err(&format!(
        "{}curve_window = 1\n",
        MINI.replace("steps = 100", "steps = 10000000")
    ));
    assert!(e.contains("curve_window") && e.contains("100000"), "{e}");
    let e = err(&format!(
        "{MINI}[[figure]]\nid = \"long\"\nkind = \"trajectory\"\nrow = \"G1\"\nsteps = 9223372036854775807\n"
    ));
    assert!(e.contains("figure[0].steps"), "{e}");
    // The overrides are checked the same way, and named as parameters (each front end words
    // them: `--steps`, `steps=`).
    let x = Experiment::from_toml(MINI, "x.toml", None).unwrap();
    let b = BudgetOverrides {
        steps: Some(1_000_000_000_000_000),
        ..BudgetOverrides::default()
    };
    let err = limits::budget(&x, &b).unwrap_err();
    let e = err.to_string();
    assert!(
        e.starts_with("steps: ") && e.contains("fix") && !e.contains("--"),
        "{e}"
    );
    let cli = err.worded(|name, _| format!("--{name}"));
    assert!(
        cli.starts_with("--steps: ") && cli.ends_with(e.split_once(": ").unwrap().1),
        "{cli}"
    );
    let b = BudgetOverrides {
        trials: Some(9_000),
        steps: Some(90_000_000),
        ..BudgetOverrides::default()
    };
    let e = limits::budget(&x, &b).unwrap_err().to_string();
    assert!(e.contains("in all"), "{e}");
    limits::budget(&x, &BudgetOverrides::default()).unwrap();
}

#[test]
fn text_that_svg_cannot_hold_is_refused_at_load() {
    for extra in [
        "title = \"a\\u0001b\"\n".to_string(),
        "discussion = \"\\u0000\"\n".to_string(),
        "[explain]\nG1 = \"x\\u0007\"\n".to_string(),
        "[[figure]]\nid = \"f\"\nkind = \"trajectory\"\nrow = \"G1\"\ncaption = \"c\\u001b[31m\"\n".to_string(),
    ] {
        let e = err(&format!("{MINI}{extra}"));
        assert!(e.contains("control character"), "{extra}: {e}");
    }
    let rows = "id = \"r\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nreward = \"maintenance\"\n\
                [[row]]\ngoal = \"G1\"\nlabel = \"\\u0002\"\n";
    assert!(err(rows).contains("row[0].label"), "{}", err(rows));
    let cat = "name='x'\nkind='state'\nspace='section4'\n[[goal]]\nid='G1'\nvalues=[0,0,0,0,0,0,0,0,0]\nmeaning=\"\\u0003\"\n";
    let e = Catalog::from_toml(cat, "c.toml").unwrap_err().to_string();
    assert!(e.contains("(G1).meaning"), "{e}");
}

#[test]
fn rules_must_be_written_in_the_experiments_space() {
    // Before: the section5 rules ran on section4's 9 attributes and panicked indexing the 10th.
    let e = err("id = \"r\"\narena = \"maze\"\n[[row]]\nrules = \"wall-following\"\n");
    assert!(
        e.contains("row[0].rules") && e.contains("section5") && e.contains("section4"),
        "{e}"
    );
    Experiment::load("table5-compound").unwrap();
}

#[test]
fn an_empty_catalog_is_refused() {
    let e = Catalog::from_toml("name='x'\nkind='state'\nspace='section4'\ngoal = []\n", "c.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("c.toml") && e.contains("no goals") && e.contains("fix"),
        "{e}"
    );
}

#[cfg(unix)]
#[test]
fn endless_files_are_refused_not_read() {
    let e = err("extends = \"/dev/zero\"\nid = \"z\"\n");
    assert!(e.contains("extends") && e.contains("not a regular file"), "{e}");
    let e = err(&MINI.replace("\"paper-table1\"", "\"/dev/zero\""));
    assert!(e.contains("goals") && e.contains("not a regular file"), "{e}");
    let e = Catalog::load("/dev/zero").unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
    let e = Experiment::load("/dev/zero").unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}
