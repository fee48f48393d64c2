//! Tests of `goalrl_repro::experiment` (`crates/goalrl-repro/src/experiment/mod.rs`).

use goalrl::learn::env::ActionSet;
use goalrl::learn::reward::GoalType;
use goalrl::learn::reward::RewardOn;
use goalrl_repro::experiment::*;
use goalrl_sim::RobotState;

const MINI: &str = "id = \"mini\"\narena = \"small-25cm\"\ngoals = \"paper-table1\"\nonly = [\"G1\", \"G2\"]\nreward = \"maintenance\"\ntrials = 3\nsteps = 200\n";

#[test]
fn a_misspelt_experiment_id_gets_a_suggestion_not_a_missing_file() {
    let e = Experiment::load("table1-maintanence").unwrap_err().to_string();
    assert!(
        e.starts_with("unknown experiment `table1-maintanence`: did you mean `table1-maintenance`?"),
        "{e}"
    );
    let e = Experiment::load("no/such/file.toml").unwrap_err().to_string();
    assert!(e.contains("cannot read") || e.contains("No such file"), "{e}");
}

#[test]
fn seeds_differ_by_row_and_trial_and_do_not_depend_on_order() {
    let e = Experiment::from_toml(MINI, "mini.toml", None).unwrap();
    let s = [
        e.trial_seed(0, TrialId::Chain(0)),
        e.trial_seed(0, TrialId::Chain(1)),
        e.trial_seed(1, TrialId::Chain(0)),
    ];
    assert!(s[0] != s[1] && s[0] != s[2] && s[1] != s[2]);
    // The same row under another position in the file keeps its seed (seeds hash names).
    let swapped = MINI.replace("[\"G1\", \"G2\"]", "[\"G2\", \"G1\"]");
    let f = Experiment::from_toml(&swapped, "mini.toml", None).unwrap();
    assert_eq!(f.trial_seed(1, TrialId::Chain(0)), e.trial_seed(0, TrialId::Chain(0)));
}

#[test]
fn a_trial_is_a_pure_function_of_its_coordinates_and_start() {
    let e = Experiment::from_toml(MINI, "mini.toml", None).unwrap();
    let a = e
        .run_row_trial(1, TrialId::Chain(2), 300, None, Recording::default(), Policy::Learner)
        .unwrap();
    let b = e
        .run_row_trial(1, TrialId::Chain(2), 300, None, Recording::default(), Policy::Learner)
        .unwrap();
    assert_eq!(a, b);
    let c = e
        .run_row_trial(
            1,
            TrialId::Chain(2),
            300,
            Some(&a.end),
            Recording::default(),
            Policy::Learner,
        )
        .unwrap();
    assert_ne!(a.end, c.end, "another start pose, another trial");
}

#[test]
fn unchained_trials_start_at_the_arenas_start_pose() {
    // Default: trial n starts where it is handed (trial n − 1's end, Section 4.1).
    let e = Experiment::from_toml(MINI, "mini.toml", None).unwrap();
    assert!(e.spec.chain_trials);
    let run = |e: &Experiment, start: Option<&RobotState>, policy| {
        e.run_row_trial(0, TrialId::Chain(1), 300, start, Recording::default(), policy)
            .unwrap()
    };
    let first = run(&e, None, Policy::Learner);
    assert_ne!(run(&e, Some(&first.end), Policy::Learner), first);
    // `chain_trials = false`: the start handed over is ignored, the learner's and the
    // random walk's alike, and the walk key (so the walks' seeds) is another.
    let u = Experiment::from_toml(&format!("{MINI}chain_trials = false\n"), "mini.toml", None).unwrap();
    assert!(!u.spec.chain_trials);
    let own = |r: TrialRecord| (r.metrics, r.end);
    for policy in [Policy::Learner, Policy::Random] {
        assert_eq!(
            own(run(&u, Some(&first.end), policy)),
            own(run(&u, None, policy)),
            "{policy:?}"
        );
    }
    assert_eq!(own(run(&u, None, Policy::Learner)), own(first));
    assert_ne!(u.rows[0].walk, e.rows[0].walk);
    assert_ne!(u.rows[0].fingerprint, e.rows[0].fingerprint);
    // Written out as the default, it is the default: the same keys.
    let t = Experiment::from_toml(&format!("{MINI}chain_trials = true\n"), "mini.toml", None).unwrap();
    assert_eq!(
        (t.rows[0].walk, t.rows[0].fingerprint),
        (e.rows[0].walk, e.rows[0].fingerprint)
    );
}

#[test]
fn action_speeds_replace_the_presets_and_are_checked_at_load() {
    let e = Experiment::from_toml(MINI, "mini.toml", None).unwrap();
    assert_eq!(e.actions, ActionSet::section4());
    let quarter = format!("{MINI}[action_speeds]\ndelta = 0.7853981633974483\n");
    let q = Experiment::from_toml(&quarter, "mini.toml", None).unwrap();
    assert_eq!(
        q.actions,
        ActionSet::WheelIncrements {
            delta: std::f64::consts::FRAC_PI_4,
            limit: std::f64::consts::PI
        }
    );
    assert_ne!(q.rows[0].walk, e.rows[0].walk, "another action set, another walk");
    // An empty table is the preset: the same keys.
    let empty = Experiment::from_toml(&format!("{MINI}[action_speeds]\n"), "mini.toml", None).unwrap();
    assert_eq!(
        (empty.rows[0].walk, empty.rows[0].fingerprint),
        (e.rows[0].walk, e.rows[0].fingerprint)
    );
    for (bad, field) in [
        ("forward = 1.0", "action_speeds.forward"),
        ("delta = -1.0", "action_speeds.delta"),
        ("speed = 1.0", "speed"),
    ] {
        let err = Experiment::from_toml(&format!("{MINI}[action_speeds]\n{bad}\n"), "mini.toml", None)
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("mini.toml") && err.contains(field), "{bad}: {err}");
    }
}

#[test]
fn extends_merges_tables_and_replaces_the_rest() {
    let child =
        "extends = \"table2-approach\"\nid = \"t2-short\"\nsteps = 100\nonly = [\"G3\"]\n[reward_params]\nrho = 0.5\n";
    let e = Experiment::from_toml(child, "child.toml", None).unwrap();
    assert_eq!(e.spec.id, "t2-short");
    assert_eq!(e.spec.steps, 100);
    assert_eq!(e.spec.trials, 10, "inherited");
    assert_eq!(e.rows.len(), 1);
    assert_eq!(e.spec.reward_params.rho, 0.5);
    assert_eq!(e.spec.reward_params.sigma, 1.0, "the rest of the table is inherited");
    assert_eq!(e.spec.reward, Some(GoalType::Approach));
    let err = Experiment::from_toml("extends = 3\nid = \"x\"\n", "c.toml", None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("extends") && err.contains("built-in experiment id"),
        "{err}"
    );
}

#[test]
fn extends_replaces_a_table_whose_kind_changes() {
    // table1's ε is `linear` with a `start`; a constant ε must not inherit that `start`.
    let child = "extends = \"table1-maintenance\"\nid = \"t1-const\"\n[learner]\nepsilon = { kind = \"constant\", value = 0.1 }\n";
    let e = Experiment::from_toml(child, "child.toml", None).unwrap();
    assert_eq!(
        e.spec.learner.epsilon,
        goalrl::learn::dynaq::Epsilon::Constant { value: 0.1 }
    );
    // The same kind still merges field by field.
    let child =
        "extends = \"table1-maintenance\"\nid = \"t1-end\"\n[learner]\nepsilon = { kind = \"linear\", end = 0.05 }\n";
    let e = Experiment::from_toml(child, "child.toml", None).unwrap();
    match e.spec.learner.epsilon {
        goalrl::learn::dynaq::Epsilon::Linear { start, end, .. } => assert_eq!((start, end), (0.15, 0.05)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_error_in_an_inherited_field_names_the_file_it_came_from() {
    let dir = std::env::temp_dir().join(format!("goalrl-extends-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let parent = dir.join("parent.toml");
    std::fs::write(
        &parent,
        "extends = \"table1-maintenance\"\nid = \"p\"\n[learner]\nepsilon = { kind = \"linear\", start = 0.1, stop = 0.0 }\n",
    )
    .unwrap();
    let child = format!("extends = \"{}\"\nid = \"c\"\nsteps = 100\n", parent.display());
    let err = Experiment::from_toml(&child, "child.toml", None)
        .unwrap_err()
        .to_string();
    std::fs::remove_dir_all(&dir).ok();
    assert!(err.starts_with("child.toml"), "{err}");
    assert!(
        err.contains("`learner.epsilon.stop` comes from") && err.contains("parent.toml"),
        "{err}"
    );
}

#[test]
fn words_do_not_change_the_fingerprint_but_settings_do() {
    let e = Experiment::from_toml(MINI, "mini.toml", None).unwrap();
    let worded = format!("{MINI}title = \"Mine\"\ndiscussion = \"Agrees.\"\n");
    let w = Experiment::from_toml(&worded, "mini.toml", None).unwrap();
    assert_eq!(e.rows[0].fingerprint, w.rows[0].fingerprint);
    let other = MINI.replace("steps = 200", "steps = 201");
    let o = Experiment::from_toml(&other, "mini.toml", None).unwrap();
    assert_ne!(e.rows[0].fingerprint, o.rows[0].fingerprint);
}

#[test]
fn an_arena_files_geometry_changes_the_fingerprint_but_its_words_do_not() {
    let dir = std::env::temp_dir().join(format!("goalrl-arena-key-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let arena = |max: f64, description: &str| {
        let text = format!(
            "name = \"box\"\ndescription = \"{description}\"\n[[rectangle]]\nmin = [0.0, 0.0]\nmax = [{max}, {max}]\n\
             [start]\nx = 0.1\ny = 0.1\ntheta_deg = 0.0\n"
        );
        std::fs::write(dir.join("box.toml"), text).unwrap();
        let exp = MINI.replace("arena = \"small-25cm\"", "arena = \"box.toml\"");
        Experiment::from_toml(&exp, "mini.toml", Some(&dir)).unwrap().rows[0].fingerprint
    };
    let (a, b, c) = (arena(0.3, "a box"), arena(0.3, "another word"), arena(0.31, "a box"));
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(a, b, "the description is words");
    assert_ne!(a, c, "the walls moved");
}

#[test]
fn a_row_has_one_long_run() {
    let two = format!(
        "{MINI}[[figure]]\nid = \"a\"\nkind = \"trajectory\"\nrow = \"G1\"\nsteps = 1000\n\
         [[figure]]\nid = \"b\"\nkind = \"trajectory\"\nrow = \"G1\"\nsteps = 2000\n"
    );
    let err = Experiment::from_toml(&two, "mini.toml", None).unwrap_err().to_string();
    assert!(err.contains("figure[1].steps") && err.contains("same `steps`"), "{err}");
    let same = two.replace("steps = 2000", "steps = 1000");
    let e = Experiment::from_toml(&same, "mini.toml", None).unwrap();
    assert_eq!(
        e.long_runs(&BudgetOverrides::default()),
        vec![(0, 1000, "a".to_string())]
    );
}

#[test]
fn figure_ids_are_plain_unique_file_names() {
    let fig = |id: &str| format!("[[figure]]\nid = \"{id}\"\nkind = \"curve\"\nrow = \"G1\"\n");
    let load = |figs: &str| Experiment::from_toml(&format!("{MINI}{figs}"), "mini.toml", None);
    assert!(load(&(fig("fig2a") + &fig("fig2b"))).is_ok());
    for (figs, want) in [
        (fig("fig2a") + &fig("Fig2A"), "names another figure too"),
        (fig("Curves"), "learning-curve chart"),
        (fig("../up"), "not a plain file name"),
        (fig("a b"), "not a plain file name"),
    ] {
        let err = load(&figs).unwrap_err().to_string();
        assert!(
            err.contains("mini.toml") && err.contains("figure[") && err.contains(want),
            "{err}"
        );
    }
    for id in ["..", "a/b", ""] {
        let err = Experiment::from_toml(&MINI.replace("\"mini\"", &format!("\"{id}\"")), "mini.toml", None)
            .unwrap_err()
            .to_string();
        assert!(err.contains("field `id`") && err.contains("plain file name"), "{err}");
    }
}

#[test]
fn the_reward_on_variant_flips_the_vector_and_nothing_that_decides_the_rows() {
    let e = Experiment::load("table2-approach").unwrap();
    assert_eq!(e.spec.reward_params.on, RewardOn::LearningState);
    let v = e.reward_on_variant().unwrap();
    assert_eq!(v.spec.id, "table2-approach-on-state-vector");
    assert_eq!(v.spec.reward_params.on, RewardOn::StateVector);
    assert!(v.spec.sensitivity && !v.spec.baseline && v.spec.figures.is_empty());
    assert_eq!(v.rows.len(), e.rows.len());
    assert_eq!(
        v.spec.paper_values, e.spec.paper_values,
        "compared with the same numbers"
    );
    assert_eq!(v.spec.seed, e.spec.seed);
    assert_ne!(v.rows[0].fingerprint, e.rows[0].fingerprint);
    assert_eq!(
        v.trial_seed(3, TrialId::Chain(2)),
        e.trial_seed(3, TrialId::Chain(2)),
        "the same random numbers"
    );
    let all = Experiment::reproduction().unwrap();
    let ids: Vec<&str> = all.iter().map(|e| e.spec.id.as_str()).collect();
    assert_eq!(all.len(), goalrl_repro::builtin::EXPERIMENTS.len() + 2, "{ids:?}");
    assert!(ids.contains(&"table3-avoidance-on-state-vector"));
    assert_eq!(
        all[goalrl_repro::builtin::EXPERIMENTS.len()].spec.trials,
        10,
        "the paper's budget, as the default's"
    );
}

#[test]
fn the_baseline_acts_at_random_and_the_behaviour_is_measured() {
    let e = Experiment::load("table5-compound").unwrap();
    let row = e.row_index("obstacle-avoidance").unwrap();
    let steps = 3000;
    let trial = |policy| {
        e.run_row_trial(row, TrialId::Chain(0), steps, None, Recording::default(), policy)
            .unwrap()
    };
    let rnd = trial(Policy::Random);
    let learn = trial(Policy::Learner);
    assert_eq!((rnd.policy, learn.policy), (Policy::Random, Policy::Learner));
    assert_ne!(rnd.metrics, learn.metrics);
    let b = rnd.behaviour;
    assert!(
        b.contacts > 0 && b.contacts <= steps,
        "a random walk meets walls: {b:?}"
    );
    assert!(b.distance > 0.0 && b.distance < steps as f64 * 0.01, "{b:?}");
    // Each step is in exactly one rule or in none; rewarded steps are active steps.
    let active: u64 = rnd.rule_steps.iter().map(|r| r[0]).sum();
    assert!(active <= steps && active > 0);
    assert!(rnd.rule_steps.iter().all(|r| r[1] <= r[0]));
    assert_eq!(rnd.rule_steps.len(), 5);
    // Deterministic.
    let again = trial(Policy::Random);
    assert_eq!(again, rnd);
    // A trial without a wall beside the robot has no forward-along-wall steps: the open arena.
    let t1 = Experiment::load("table1-maintenance").unwrap();
    let open = t1
        .run_row_trial(0, TrialId::Chain(0), 500, None, Recording::default(), Policy::Random)
        .unwrap();
    assert_eq!(open.behaviour.forward_along_wall, 0);
    assert_eq!(
        BehaviourMeasure::Contacts.of(&b, steps),
        1000.0 * b.contacts as f64 / steps as f64
    );
}

#[test]
fn the_budget_overrides_the_files() {
    let e = Experiment::from_toml(MINI, "mini.toml", None).unwrap();
    let b = BudgetOverrides {
        trials: Some(1),
        steps: Some(50),
        long_steps: None,
    };
    assert_eq!((e.trials(&b), e.steps(&b)), (1, 50));
    assert_eq!(
        (
            e.trials(&BudgetOverrides::default()),
            e.steps(&BudgetOverrides::default())
        ),
        (3, 200)
    );
}
