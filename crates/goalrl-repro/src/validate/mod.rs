//! Validation: an experiment file becomes an [`Experiment`] here, one section at a time.
//!
//! The guarantee the runner relies on is that **everything that can be checked before the
//! trials is checked before the trials**: once `compile` returns, the run can only fail for
//! reasons outside the files (the disk, a signal). The shape of this module is that guarantee:
//! `compile` is a list of per-section checks, each of which either refuses its section with
//! the file, the field and the fix ([`Error::Invalid`]) or hands on what it compiled. A new
//! check goes into the section it concerns, so each has one obvious place:
//!
//! | section | function | checks |
//! |---|---|---|
//! | scalar fields | `header` | `id` (a file name), the words (SVG/HTML text), `trials`, `steps`, `curve_window` |
//! | `metrics` | `metrics` | names of M1–M7 |
//! | `space`, `actions` | `spaces` | known presets |
//! | `[action_speeds]` | `ActionSet::with_speeds` | the preset's kind of speeds, each > 0 |
//! | `[learner]`, `[reward_params]`, `[robot]` | `parameters` | ranges; σ, φ, q_init within what `f32` holds |
//! | `goals` | `catalog` | loads, fits the space |
//! | `[[row]]` / `only` | `row_specs`, `rows` | arenas, goals, rules, reward types, unique file-name names, labels |
//! | `[paper_values]`, `[explain]` | `paper_values` | keys name rows, values are `[mean, spread]` |
//! | `[[figure]]` | `figures` | unique file-name ids, captions, rows exist, kinds fit, one long run per row |
//! | budget | [`limits::budget`] | what can be allocated and finished (also after `--trials`/`--steps`) |
//!
//! Beside the experiment: `catalog_file` and `rules_file` check what the catalog and rules
//! loaders cannot see field by field (file-name ids, duplicates, an empty catalog, text), and
//! [`together`] checks the experiments of one run against each other (their output files share
//! folders). The simulator checks arena files the same way (`goalrl_sim::input`,
//! `ArenaSpec::validate`). Limits are in [`limits`] and `docs/LIMITS.md`.
//!
//! Two kinds of strings are checked, because they end up in two places: **ids** name output
//! files (`figures/<experiment>/<id>.svg`, `tables/<id>.csv`; [`crate::outputs`]) and must be plain file names
//! ([`goalrl_sim::input::check_id`]); **words** (titles, captions, labels, descriptions) are drawn
//! into SVG and HTML and must be XML text ([`goalrl_sim::input::check_text`]). Both are refused
//! at load, so that nothing fails after the trials.

pub mod limits;

use std::collections::BTreeMap;
use std::path::Path;

use goalrl_sim::{Arena, Simulator};

use crate::builtin::{is, one_of, Kind};
use crate::experiment::{Experiment, ExperimentSpec, FigureKind, Row, RowReward, RowSpec, Spread};
use goalrl::error::{Error, Result};
use goalrl::learn::env::ActionSet;
use goalrl::learn::goal::Catalog;
use goalrl::learn::metrics::NAMES;
use goalrl::learn::reward::compound::Compound;
use goalrl::learn::reward::Primitive;
use goalrl::learn::space::StateSpace;
use goalrl::rng::hash_str;

/// Checks every section of `spec` (read from `origin`; relative paths resolve against `base`)
/// and compiles it.
pub fn compile(spec: ExperimentSpec, origin: &str, base: Option<&Path>) -> Result<Experiment> {
    header(&spec, origin)?;
    metrics(&spec, origin)?;
    let (space, actions) = spaces(&spec, origin, base)?;
    let actions = actions.with_speeds(&spec.action_speeds, origin)?;
    parameters(&spec, origin, &space)?;
    let catalog = catalog(&spec, origin, base, &space)?;
    let row_specs = row_specs(&spec, origin, catalog.as_ref())?;
    let rows = rows(&spec, origin, base, &space, &actions, catalog.as_ref(), &row_specs)?;
    paper_values(&spec, origin, &rows, catalog.as_ref())?;
    figures(&spec, origin, &rows)?;
    let e = Experiment {
        origin: origin.to_string(),
        space,
        actions,
        rows,
        spec,
    };
    limits::budget(&e, &crate::experiment::BudgetOverrides::default())?;
    Ok(e)
}

use goalrl::input::{name as id, text};

/// The scalar fields: the id and the budget.
fn header(spec: &ExperimentSpec, origin: &str) -> Result<()> {
    id(origin, "id", &spec.id)?;
    for (field, value) in [
        ("title", &spec.title),
        ("paper", &spec.paper),
        ("paper_note", &spec.paper_note),
        ("discussion", &spec.discussion),
    ] {
        text(origin, field, value)?;
    }
    for (key, value) in &spec.explain {
        text(origin, format!("explain.{key}"), value)?;
    }
    // Counted before any row is compiled (20,000 rows took more than a minute to compile).
    if spec.rows.len() > limits::MAX_ROWS {
        return Err(Error::invalid(
            origin,
            "row",
            format!(
                "lists {} rows, more than the {} an experiment may have",
                spec.rows.len(),
                limits::MAX_ROWS
            ),
            "split the experiment into several files",
        ));
    }
    if spec.trials == 0 {
        return Err(Error::invalid(origin, "trials", "is 0", "run at least one trial"));
    }
    if spec.steps == 0 {
        return Err(Error::invalid(origin, "steps", "is 0", "run at least one step"));
    }
    if spec.curve_window == 0 {
        return Err(Error::invalid(
            origin,
            "curve_window",
            "is 0",
            "use a window of at least one step, e.g. 1000",
        ));
    }
    Ok(())
}

/// `metrics`: the report's columns.
fn metrics(spec: &ExperimentSpec, origin: &str) -> Result<()> {
    for (i, m) in spec.metrics.iter().enumerate() {
        if !NAMES.contains(&m.as_str()) {
            return Err(Error::invalid(
                origin,
                format!("metrics[{i}]"),
                format!("`{m}` is not a metric"),
                "use M1 … M7",
            ));
        }
        // Issue 24, item 6: a metric named twice gave the tables duplicate columns.
        if let Some(j) = spec.metrics[..i].iter().position(|x| x == m) {
            return Err(Error::invalid(
                origin,
                format!("metrics[{i}]"),
                format!("`{m}` is listed already, as metrics[{j}]"),
                "name each metric once",
            ));
        }
    }
    Ok(())
}

/// `space` (a built-in, a space file relative to the experiment, or written in place) and
/// `actions` (a preset).
fn spaces(spec: &ExperimentSpec, origin: &str, base: Option<&Path>) -> Result<(StateSpace, ActionSet)> {
    let space = spec.space.resolve(base).map_err(|e| {
        let fix = format!(
            "use {}, a space file or a `space = {{ name, attributes }}` table",
            one_of(Kind::Space)
        );
        match e {
            // A built-in misspelt, or a file that is not there: the experiment's own field.
            Error::Misspelt { .. } | Error::Io { .. } => Error::invalid(
                origin,
                "space",
                format!(
                    "{} is neither a built-in state space nor a readable space file ({e})",
                    spec.space.describe()
                ),
                fix,
            ),
            e => e.within(
                origin,
                "space",
                &format!("the state space {}", spec.space.describe()),
                &fix,
            ),
        }
    })?;
    // The robot must observe every attribute it learns from; the error names the space file,
    // or the experiment for a space written in it.
    let space_origin = spec.space.file(base).unwrap_or_else(|| origin.to_string());
    space.check_observed(&space_origin).map_err(|e| {
        e.within(
            origin,
            "space",
            &format!("the state space {}", spec.space.describe()),
            "use attributes the e-puck observes",
        )
    })?;
    let actions = ActionSet::preset(&spec.actions).map_err(|_| {
        Error::invalid(
            origin,
            "actions",
            format!("`{}` is not a known action set", spec.actions),
            format!("use {}", one_of(Kind::ActionSet)),
        )
    })?;
    Ok((space, actions))
}

/// `[learner]`, `[reward_params]` and `[robot]`.
fn parameters(spec: &ExperimentSpec, origin: &str, space: &StateSpace) -> Result<()> {
    spec.learner.validate(origin)?;
    spec.reward_params.validate(origin, space.len())?;
    limits::reward_number(origin, "reward_params.sigma", spec.reward_params.sigma)?;
    limits::reward_number(origin, "reward_params.phi", spec.reward_params.phi)?;
    limits::reward_number(origin, "learner.q_init", spec.learner.q_init)?;
    if spec.learner.planning_steps > limits::MAX_PLANNING_STEPS {
        return Err(Error::invalid(
            origin,
            "learner.planning_steps",
            format!(
                "is {}, more than the {} planning updates a step may take",
                spec.learner.planning_steps,
                limits::MAX_PLANNING_STEPS
            ),
            "plan fewer updates a step (the paper: n = 25)",
        ));
    }
    spec.robot.check().map_err(|(field, problem)| {
        Error::invalid(
            origin,
            format!("robot.{field}"),
            problem,
            "see `EpuckParams` for valid values",
        )
    })
}

/// `goals`: the catalog, which must be written in the experiment's space.
fn catalog(spec: &ExperimentSpec, origin: &str, base: Option<&Path>, space: &StateSpace) -> Result<Option<Catalog>> {
    let Some(g) = &spec.goals else {
        return Ok(None);
    };
    let builtin = is(Kind::Catalog, g);
    let c = Catalog::load(&goalrl::resolve_path(base, g, builtin)).map_err(|e| {
        e.within(
            origin,
            "goals",
            &format!("cannot load `{g}`"),
            "name a built-in catalog or a catalog file",
        )
    })?;
    let fits = if spec.relabel_goals {
        c.state_space().len() == space.len()
    } else {
        c.state_space().names() == space.names()
    };
    if !fits {
        return Err(Error::invalid(
            origin,
            "goals",
            format!(
                "catalog `{}` is in space `{}`, the experiment in `{}`",
                c.name,
                c.state_space().name,
                space.name
            ),
            "use a catalog written in the experiment's state space \
             (or `relabel_goals = true` for one of the same length)",
        ));
    }
    Ok(Some(c))
}

/// The rows as written, or one per goal of the catalog (`only` picks some).
fn row_specs(spec: &ExperimentSpec, origin: &str, catalog: Option<&Catalog>) -> Result<Vec<RowSpec>> {
    if !spec.rows.is_empty() {
        return Ok(spec.rows.clone());
    }
    let Some(c) = catalog else {
        return Err(Error::invalid(
            origin,
            "goals",
            "is missing and there are no [[row]] tables",
            "name a goal catalog (`goals = \"paper-table1\"`) or write [[row]] tables",
        ));
    };
    let ids: Vec<String> = if spec.only.is_empty() {
        c.goals.iter().map(|g| g.id.clone()).collect()
    } else {
        spec.only.clone()
    };
    Ok(ids
        .into_iter()
        .map(|id| RowSpec {
            goal: Some(id),
            ..RowSpec::default()
        })
        .collect())
}

fn load_arena(base: Option<&Path>, name: &str, origin: &str, field: &str, body: f64) -> Result<Arena> {
    let builtin = is(Kind::Arena, name);
    Arena::load(&goalrl::resolve_path(base, name, builtin), body).map_err(|e| {
        Error::Sim(e).within(
            origin,
            field,
            &format!("cannot load arena `{name}`"),
            "name a preset (`goalrl arena list`) or an arena TOML file",
        )
    })
}

/// What determines results (and what a trial records): the spec without its words and the
/// paper's numbers, so that editing an explanation keeps the journal valid.
fn results_json(spec: &ExperimentSpec) -> String {
    let mut s = spec.clone();
    s.title.clear();
    s.paper.clear();
    s.paper_note.clear();
    s.discussion.clear();
    s.explain.clear();
    s.paper_values.clear();
    s.paper_learned.clear();
    s.metrics.clear();
    s.spread = Spread::default();
    for f in &mut s.figures {
        f.caption.clear();
    }
    serde_json::to_string(&s).expect("specs serialise")
}

/// Each row: its arena, its reward (a goal of the catalog, or a rules file), a unique name, and
/// the fingerprint the journal keys its trials by.
fn rows(
    spec: &ExperimentSpec,
    origin: &str,
    base: Option<&Path>,
    space: &StateSpace,
    actions: &goalrl::learn::env::ActionSet,
    catalog: Option<&Catalog>,
    row_specs: &[RowSpec],
) -> Result<Vec<Row>> {
    let mut arenas: BTreeMap<String, Arena> = BTreeMap::new();
    let spec_json = results_json(spec);
    let mut rows = Vec::new();
    for (i, r) in row_specs.iter().enumerate() {
        let field = |f: &str| format!("row[{i}].{f}");
        let arena_name = row_arena(spec, origin, base, r, i, &mut arenas)?;
        let sim = Simulator::new(arenas[&arena_name].clone(), spec.robot.clone())?;
        let reward = match &r.rules {
            Some(rules) => rules_reward(spec, origin, base, space, r, rules, i)?,
            None => goal_reward(spec, origin, space, catalog, r, i)?,
        };
        let CompiledReward {
            name,
            label,
            goal,
            reward,
            goal_meta,
        } = reward;
        id(
            origin,
            if r.name.is_some() {
                field("name")
            } else if r.rules.is_some() {
                field("rules (its `name`)")
            } else {
                field("goal")
            },
            &name,
        )?;
        text(origin, field("label"), &label)?;
        text(origin, field("arena"), &arena_name)?;
        distinct(origin, i, &rows, &name, &reward)?;
        // The arena as written, its words left out: editing an arena file's geometry between a
        // run and its resume must not reuse the old trials; editing its description need not.
        let mut arena_spec = sim.arena().spec.clone();
        arena_spec.description.clear();
        let fingerprint = key_hash(&RowKey {
            version: RESULTS_VERSION,
            experiment: &spec_json,
            row: &name,
            arena: &arena_name,
            arena_spec: &arena_spec,
            space,
            reward: RewardKey::of(&reward),
        });
        let walk = key_hash(&WalkKey {
            version: WALK_KEY_VERSION,
            arena_spec: &arena_spec,
            robot: &spec.robot,
            space,
            actions,
            seed: spec.seed,
            chain_trials: spec.chain_trials,
        });
        rows.push(Row {
            name,
            label,
            arena: arena_name,
            goal,
            goal_meta,
            sim,
            reward,
            behaviour: r.behaviour,
            fingerprint,
            walk,
        });
    }
    Ok(rows)
}

/// A row's reward as compiled, with the names it gives the row.
struct CompiledReward {
    name: String,
    label: String,
    goal: Option<Vec<f64>>,
    reward: RowReward,
    goal_meta: Option<(goalrl::learn::goal::GoalKind, Option<bool>)>,
}

/// Row `i`'s arena (its own or the experiment's), loaded once per name into `arenas`.
fn row_arena(
    spec: &ExperimentSpec,
    origin: &str,
    base: Option<&Path>,
    r: &RowSpec,
    i: usize,
    arenas: &mut BTreeMap<String, Arena>,
) -> Result<String> {
    let field = |f: &str| format!("row[{i}].{f}");
    let arena_name = r.arena.clone().or_else(|| spec.arena.clone()).ok_or_else(|| {
        Error::invalid(
            origin,
            field("arena"),
            "no arena is given",
            "set `arena` at the top or in the row",
        )
    })?;
    if !arenas.contains_key(&arena_name) {
        let f = if r.arena.is_some() {
            field("arena")
        } else {
            "arena".into()
        };
        let arena = load_arena(base, &arena_name, origin, &f, spec.robot.body_radius)?;
        arenas.insert(arena_name.clone(), arena);
    }
    Ok(arena_name)
}

/// A compound row: its rule set, which must be written in the experiment's state space.
fn rules_reward(
    spec: &ExperimentSpec,
    origin: &str,
    base: Option<&Path>,
    space: &StateSpace,
    r: &RowSpec,
    rules: &str,
    i: usize,
) -> Result<CompiledReward> {
    let field = |f: &str| format!("row[{i}].{f}");
    let (c, rules_space) = load_rules(base, rules, &spec.reward_params).map_err(|e| match e {
        // A rules file that was read but is wrong names its own file, field and fix.
        Error::Invalid { .. } | Error::Parse { .. } => e,
        e => Error::invalid(
            origin,
            field("rules"),
            format!("cannot load `{rules}`: {e}"),
            format!("name a built-in rule set ({}) or a rules file", one_of(Kind::Rules)),
        ),
    })?;
    // The rules read the experiment's state vector: they must be written in its space.
    if rules_space.as_ref().map(|s| s.names()) != Some(space.names()) {
        return Err(Error::invalid(
            origin,
            field("rules"),
            format!(
                "rule set `{}` is written in space `{}`, the experiment runs in `{}`",
                c.name,
                rules_space.map_or("?".to_string(), |s| s.name),
                space.name
            ),
            "set the experiment's `space` (and `actions`) to the rules' space, e.g. `space = \"section5\"`",
        ));
    }
    Ok(CompiledReward {
        name: r.name.clone().unwrap_or_else(|| c.name.clone()),
        label: r.label.clone().unwrap_or_else(|| c.name.clone()),
        goal: None,
        reward: RowReward::Compound(c),
        goal_meta: None,
    })
}

/// A goal row: the catalog's goal with the row's (or the experiment's) goal type, which must
/// suit the catalog's kind (events for achievement, states for the others).
fn goal_reward(
    spec: &ExperimentSpec,
    origin: &str,
    space: &StateSpace,
    catalog: Option<&Catalog>,
    r: &RowSpec,
    i: usize,
) -> Result<CompiledReward> {
    let field = |f: &str| format!("row[{i}].{f}");
    let Some(goal_id) = &r.goal else {
        return Err(Error::invalid(
            origin,
            field("goal"),
            "the row names neither a goal nor rules",
            "give the row `goal = \"G1\"` or `rules = \"wall-following\"`",
        ));
    };
    let Some(c) = catalog else {
        return Err(Error::invalid(
            origin,
            "goals",
            "is missing but rows name goals",
            "name the goal catalog with `goals = ...`",
        ));
    };
    let g = c.get(goal_id).ok_or_else(|| {
        Error::invalid(
            origin,
            if spec.rows.is_empty() {
                format!("only[{i}]")
            } else {
                field("goal")
            },
            format!("`{goal_id}` is not in catalog `{}`", c.name),
            format!(
                "use one of: {}",
                c.goals.iter().map(|g| g.id.as_str()).collect::<Vec<_>>().join(", ")
            ),
        )
    })?;
    let ty = r.reward.or(spec.reward).ok_or_else(|| {
        Error::invalid(
            origin,
            "reward",
            "is missing",
            "set `reward = \"maintenance\"` (or approach, avoidance, achievement)",
        )
    })?;
    let want = ty.goal_kind();
    if c.kind != want {
        return Err(Error::invalid(
            origin,
            "reward",
            format!(
                "a {} reward needs {:?} goals but `{}` holds {:?} goals",
                ty.as_str(),
                want,
                c.name,
                c.kind
            ),
            "achievement takes event catalogs (paper-table4); the others state catalogs (paper-table1)",
        ));
    }
    let p = Primitive::new(ty, g.values.clone(), spec.reward_params.clone(), space)?
        .with_free(&g.free_mask(space))
        .with_avoidance(spec.avoidance);
    Ok(CompiledReward {
        name: r.name.clone().unwrap_or_else(|| g.id.clone()),
        label: r.label.clone().unwrap_or_else(|| g.meaning.clone()),
        goal: Some(g.values.clone()),
        reward: RowReward::Primitive(p),
        goal_meta: Some((c.kind, g.valid)),
    })
}

/// Row `i` against the rows before it: a unique name, and no two different rule sets under
/// one name (their tables and figures would be confused).
fn distinct(origin: &str, i: usize, rows: &[Row], name: &str, reward: &RowReward) -> Result<()> {
    let field = |f: &str| format!("row[{i}].{f}");
    if let RowReward::Compound(c) = reward {
        let clash = rows
            .iter()
            .find(|x| matches!(&x.reward, RowReward::Compound(d) if d.name == c.name && d != c));
        if let Some(x) = clash {
            return Err(Error::invalid(
                origin,
                field("rules"),
                format!(
                    "names a rule set `{}` unlike the one of row `{}` of the same name",
                    c.name, x.name
                ),
                "give different rule sets different `name`s in their files",
            ));
        }
    }
    if rows.iter().any(|x| x.name == name) {
        return Err(Error::invalid(
            origin,
            field("name"),
            format!("row `{name}` appears twice"),
            "give every row a unique name",
        ));
    }
    Ok(())
}

/// A rule set (built-in name or file, relative to `base`) and the state space it is written in.
fn load_rules(
    base: Option<&Path>,
    name: &str,
    params: &goalrl::learn::reward::RewardParams,
) -> Result<(Compound, Option<StateSpace>)> {
    let builtin = crate::builtin::text(Kind::Rules, name);
    let is_builtin = builtin.is_some();
    let (text, origin) = match builtin {
        Some((t, origin)) => (t.to_string(), origin),
        None => {
            let path = goalrl::resolve_path(base, name, false);
            (Error::read_config(&path)?, path)
        }
    };
    let spec = goalrl::learn::reward::compound::parse_rules(&text, &origin)?;
    // As `Compound::load`: a file's catalogs resolve against its folder.
    let dir = (!is_builtin).then(|| Path::new(&origin).parent()).flatten();
    let c = Compound::from_spec(&spec, &origin, dir, params)?;
    Ok((c, StateSpace::preset(&spec.space).ok()))
}

/// The program's version in the journal's keys, with the results epoch: raised whenever the
/// program deliberately computes other numbers from the same settings, so that a journal written
/// by an earlier build is not resumed into a run of this one (`r2`: the simulator's step carries
/// its heading and multiplies by precomputed constants, docs/PERFORMANCE.md, 2026-12-17).
const RESULTS_VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "+r2");

/// The `version` of every [`WalkKey`]: fixed, not the package's version, because the walk key
/// also seeds the baseline walks ([`Experiment::walk_seed`]), and a release must not redraw every
/// baseline. (It was the package version, 0.1.0, when the walks were first shared; the journal
/// tells builds apart by the rows' fingerprints, which carry [`RESULTS_VERSION`].)
///
/// [`Experiment::walk_seed`]: crate::experiment::Experiment::walk_seed
const WALK_KEY_VERSION: &str = "0.1.0";

/// What determines a row's results, serialised (JSON) and hashed into the fingerprint the
/// journal keys its trials by. Built from the compiled row's own fields, never from `Debug`
/// output, so that renaming a type or a field of the code does not silently invalidate (or
/// worse, collide) journals; a new field here deliberately does.
#[derive(serde::Serialize)]
struct RowKey<'a> {
    /// The program's version: a new version may compute differently.
    version: &'a str,
    /// The experiment's settings, words and paper values left out ([`results_json`]).
    experiment: &'a str,
    row: &'a str,
    arena: &'a str,
    /// The arena's geometry and start pose, as its file (or preset) gives them.
    arena_spec: &'a goalrl_sim::ArenaSpec,
    /// The state space as compiled: a space file's content, not only its name.
    space: &'a StateSpace,
    reward: RewardKey<'a>,
}

/// What a row's random-policy walk depends on, serialised and hashed into [`Row::walk`]: the
/// environment (arena, robot, state space, action set) and the experiment's seed; not the goal,
/// the reward or the learner. Rows with the same walk key (and steps) share their baseline walks
/// (docs/DEFINITIONS.md, "The random baseline").
///
/// [`Row::walk`]: crate::experiment::Row::walk
#[derive(serde::Serialize)]
struct WalkKey<'a> {
    version: &'a str,
    arena_spec: &'a goalrl_sim::ArenaSpec,
    robot: &'a goalrl_sim::EpuckParams,
    space: &'a StateSpace,
    actions: &'a goalrl::learn::env::ActionSet,
    seed: u64,
    /// Left out when true (the default), so that the walks of experiments that do not set it
    /// keep their keys, and so their seeds.
    #[serde(skip_serializing_if = "is_true")]
    chain_trials: bool,
}

fn is_true(b: &bool) -> bool {
    *b
}

/// A reward's settings: every field of a compiled [`Primitive`] that its value depends on.
#[derive(serde::Serialize)]
struct PrimitiveKey<'a> {
    goal_type: goalrl::learn::reward::GoalType,
    avoidance: goalrl::learn::reward::AvoidanceMode,
    goal: &'a [f64],
    /// The attributes the goal constrains (the others are free).
    active: &'a [usize],
    params: &'a goalrl::learn::reward::RewardParams,
}

impl<'a> PrimitiveKey<'a> {
    fn of(p: &'a Primitive) -> Self {
        PrimitiveKey {
            goal_type: p.ty,
            avoidance: p.avoidance,
            goal: &p.goal,
            active: p.active(),
            params: &p.params,
        }
    }
}

#[derive(serde::Serialize)]
enum RewardKey<'a> {
    Goal(PrimitiveKey<'a>),
    /// Per rule, in order: its condition as written, its goal's id and its reward.
    Compound {
        name: &'a str,
        rules: Vec<(&'a str, &'a str, PrimitiveKey<'a>)>,
    },
}

impl<'a> RewardKey<'a> {
    fn of(r: &'a RowReward) -> Self {
        match r {
            RowReward::Primitive(p) => RewardKey::Goal(PrimitiveKey::of(p)),
            RowReward::Compound(c) => RewardKey::Compound {
                name: &c.name,
                rules: c
                    .rules
                    .iter()
                    .map(|r| (r.condition.text(), r.goal_id.as_str(), PrimitiveKey::of(&r.reward)))
                    .collect(),
            },
        }
    }
}

/// The hash of a key ([`RowKey`], [`WalkKey`]): of its JSON text.
fn key_hash(key: &impl serde::Serialize) -> u64 {
    hash_str(&serde_json::to_string(key).expect("keys serialise"))
}

/// `[paper_values]` and `[explain]`: a key must name a row, or a goal of the catalog that `only`
/// left out (so that a subset of a paper experiment keeps the paper's values for the goals it
/// runs).
fn paper_values(spec: &ExperimentSpec, origin: &str, rows: &[Row], catalog: Option<&Catalog>) -> Result<()> {
    let in_catalog = |k: &str| catalog.is_some_and(|c| c.get(k).is_some());
    for key in spec
        .paper_values
        .keys()
        .chain(spec.explain.keys())
        .chain(&spec.paper_learned)
    {
        if !rows.iter().any(|r| &r.name == key) && !in_catalog(key) {
            return Err(Error::invalid(
                origin,
                format!("paper_values / explain / paper_learned `{key}`"),
                format!("`{key}` is neither a row of this experiment nor a goal of its catalog"),
                "key the paper's values by row name (the goal id)",
            ));
        }
    }
    // The prose's placeholders (crate::prose): their syntax, and goals that are rows or goals of
    // the catalog (a subset of a paper experiment keeps its discussion).
    let mut goals: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
    if let Some(c) = catalog {
        goals.extend(c.goals.iter().map(|g| g.id.as_str()));
    }
    let texts = std::iter::once(("discussion".to_string(), &spec.discussion))
        .chain(spec.explain.iter().map(|(k, v)| (format!("explain.{k}"), v)));
    for (field, text) in texts {
        if let Err(problem) = crate::prose::check(text, &goals) {
            return Err(Error::invalid(
                origin,
                field,
                problem,
                "write measured numbers as placeholders such as {aG5.M2} or {pattern} (docs/DEFINITIONS.md, \
                 \"Prose that follows the numbers\"), and `{{` for a brace",
            ));
        }
    }
    for (row, vals) in &spec.paper_values {
        for (m, v) in vals {
            if !NAMES.contains(&m.as_str()) || v.is_empty() || v.len() > 2 || v.iter().any(|x| !x.is_finite()) {
                return Err(Error::invalid(
                    origin,
                    format!("paper_values.{row}.{m}"),
                    format!("{v:?} is not `[mean]` or `[mean, spread]` of a metric M1…M7"),
                    "write e.g. `M1 = [37, 8]`",
                ));
            }
        }
    }
    Ok(())
}

/// `[[figure]]`: each draws a row of this experiment, opportunity maps draw goal rows, and a row
/// has at most one long run (the journal keys it by row), so its figures agree on its length.
fn figures(spec: &ExperimentSpec, origin: &str, rows: &[Row]) -> Result<()> {
    for (i, f) in spec.figures.iter().enumerate() {
        figure_id(spec, origin, i)?;
        if let Some(s) = f.steps.filter(|s| *s > limits::MAX_STEPS) {
            return Err(Error::invalid(
                origin,
                format!("figure[{i}].steps"),
                format!("is {s}, more than the {} steps a run may have", limits::MAX_STEPS),
                "give the long run fewer steps",
            ));
        }
        figure_row(origin, i, f, rows)?;
        figure_long_run(spec, origin, i)?;
    }
    Ok(())
}

/// Figure `i`'s id and caption. The figure's id names its files (crate::outputs): unique in the
/// experiment (ignoring case, as case-insensitive file systems do), and not the learning
/// curves' name.
fn figure_id(spec: &ExperimentSpec, origin: &str, i: usize) -> Result<()> {
    let f = &spec.figures[i];
    id(origin, format!("figure[{i}].id"), &f.id)?;
    text(origin, format!("figure[{i}].caption"), &f.caption)?;
    if f.id.to_lowercase() == crate::outputs::CURVES {
        return Err(Error::invalid(
            origin,
            format!("figure[{i}].id"),
            format!("`{}` is the name of the experiment's learning-curve chart", f.id),
            format!(
                "give the figure another id (every experiment writes figures/<id>/{}.svg)",
                crate::outputs::CURVES
            ),
        ));
    }
    if let Some(j) = spec.figures[..i]
        .iter()
        .position(|g| g.id.to_lowercase() == f.id.to_lowercase())
    {
        return Err(Error::invalid(
            origin,
            format!("figure[{i}].id"),
            format!(
                "`{}` names another figure too (figure[{j}], `{}`; case does not count: both would write figures/{}/{}.svg)",
                f.id, spec.figures[j].id, spec.id, f.id
            ),
            "give every figure of the experiment its own id",
        ));
    }
    Ok(())
}

/// Figure `i` (`f`) draws a row of the experiment, and an opportunity map a goal row.
fn figure_row(origin: &str, i: usize, f: &crate::experiment::FigureSpec, rows: &[Row]) -> Result<()> {
    if !rows.iter().any(|r| r.name == f.row) {
        return Err(Error::invalid(
            origin,
            format!("figure[{i}].row"),
            format!("`{}` is not a row of this experiment", f.row),
            "name a row (the goal id, or the row's name)",
        ));
    }
    if f.kind == FigureKind::Opportunity && !rows.iter().any(|r| r.name == f.row && r.goal.is_some()) {
        return Err(Error::invalid(
            origin,
            format!("figure[{i}].kind"),
            "an opportunity map needs a state goal",
            "draw opportunity maps for goal rows only",
        ));
    }
    Ok(())
}

/// Figure `i`'s long run: of some steps, and of the same length as the earlier figures' of its
/// row (a row has at most one long run).
fn figure_long_run(spec: &ExperimentSpec, origin: &str, i: usize) -> Result<()> {
    let f = &spec.figures[i];
    if f.steps == Some(0) {
        return Err(Error::invalid(
            origin,
            format!("figure[{i}].steps"),
            "is 0",
            "omit it or give a positive count",
        ));
    }
    if let Some(steps) = f.steps {
        if let Some(g) = spec.figures[..i]
            .iter()
            .find(|g| g.row == f.row && g.steps.is_some_and(|s| s != steps))
        {
            return Err(Error::invalid(
                origin,
                format!("figure[{i}].steps"),
                format!(
                    "is {steps} but figure `{}` asks row `{}` for a long run of {} steps",
                    g.id,
                    f.row,
                    g.steps.unwrap_or(0)
                ),
                "give the long trajectories of one row the same `steps`",
            ));
        }
    }
    Ok(())
}

/// Checks the experiments of one run against each other before any work: no two write the
/// same output file ([`crate::outputs::check`]: figures live under their experiment's id, so
/// experiments that share figures through `extends` do not clash; two ids equal but for case
/// do).
pub fn together(exps: &[Experiment]) -> Result<()> {
    crate::outputs::check(exps)
}

// The tests of this module: tests/integration/validate.rs.
