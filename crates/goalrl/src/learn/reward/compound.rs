//! Compound rewards: ordered if-then rules over primitive rewards (the paper's Section 5).
//!
//! Each rule has a condition on the *current* state and a primitive reward (a goal type and a
//! goal); the first rule whose condition holds gives the step's reward. When no rule holds the
//! step earns φ. Rules are data:
//!
//! ```toml
//! name = "wall-following"
//! space = "section5"
//! goals = ["section5-goals", "section5-events"]   # catalogs: built-in names or paths
//!
//! [[rule]]
//! when = "sL == 1 and sFL == 0"    # comparisons joined by `and` / `or` (`and` binds tighter)
//! type = "achievement"
//! goal = "turn-left"
//! paper = "if obstacle on the left: aG17 - achieve turning left"   # optional note
//! ```
//!
//! A condition is `true`, or comparisons `attribute op number` with `op` one of
//! `== != < <= > >=`, joined by `and`/`or` (`&&`/`||` also read). Conditions and rewards read
//! the state the same way: the learning state or the state vector (`RewardParams::on`).
//!
//! Every rule set is checked when it loads ([`crate::learn::reward::rulecheck`]): a rule whose goal cannot be
//! rewarded in any state its condition admits, or that earlier rules always shadow, is refused
//! with the rule's index, the attribute that blocks it and the fix.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::{Error, Result};
use crate::learn::goal::Catalog;
use crate::learn::reward::{GoalType, Outcome, Primitive, RewardFunction, RewardOn, RewardParams, View};
use crate::learn::space::StateSpace;
use crate::names::{self, keys, Kind};

pub use super::rule::{Condition, Rule};

/// The paper's three compound rule sets (Section 5, Functions 1–3), as TOML.
pub const RULES: [(&str, &str); 3] = [
    ("wall-following", include_str!("../../../rules/wall-following.toml")),
    (
        "obstacle-avoidance",
        include_str!("../../../rules/obstacle-avoidance.toml"),
    ),
    ("track-following", include_str!("../../../rules/track-following.toml")),
];

/// One rule as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleSpec {
    /// The condition on the current state, e.g. `sL == 1 and sFL == 0`, or `true`
    /// ([`Condition::parse`]).
    pub when: String,
    /// The goal type of the rule's reward (`type` in the file): which of Equations 4–7 it pays.
    #[serde(rename = "type")]
    pub ty: GoalType,
    /// The id of the rule's goal in one of the catalogs of [`RulesSpec::goals`]: an event goal
    /// for achievement, a state goal for the other types.
    pub goal: String,
    /// An optional note, e.g. the paper's wording of the rule; the reward does not read it.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub paper: String,
}

/// A rules file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RulesSpec {
    /// The rule set's name, e.g. `wall-following`; it names rows and so files, so it must be a
    /// plain file name.
    pub name: String,
    /// What the rule set does, in words (optional), e.g. "Follow a wall (the paper's Function 1)".
    #[serde(default)]
    pub description: String,
    /// The state space the conditions and goals are written in, a preset name (`section4`,
    /// `section4-lr` or `section5`; the paper's rule sets use `section5`).
    pub space: String,
    /// The goal catalogs the rules' goals come from: built-in names or paths relative to the rules
    /// file, in that space; no goal id may be in two of them.
    pub goals: Vec<String>,
    /// The rules (`[[rule]]` in the file), in the order they are tried.
    #[serde(rename = "rule")]
    pub rules: Vec<RuleSpec>,
}

/// An ordered list of rules: the first whose condition holds gives the reward.
#[derive(Debug, Clone, PartialEq)]
pub struct Compound {
    /// The rule set's name ([`RulesSpec::name`]).
    pub name: String,
    /// The compiled rules, in order: the first whose condition holds gives the step's reward, and
    /// a step where none holds earns φ.
    pub rules: Vec<Rule>,
    phi: f64,
    /// Conditions read the state as the rewards do (`RewardParams::on`).
    view: View,
}

impl Compound {
    /// Compiles a rules spec. Catalog names are built-in names or paths relative to `base`.
    pub fn from_spec(spec: &RulesSpec, origin: &str, base: Option<&Path>, params: &RewardParams) -> Result<Self> {
        let mut catalogs = Vec::new();
        for (i, g) in spec.goals.iter().enumerate() {
            let path = names::resolve_path(base, g, keys(&crate::learn::goal::CATALOGS).contains(&g.as_str()));
            let c = Catalog::load(&path).map_err(|e| {
                e.within(
                    origin,
                    format!("goals[{i}]"),
                    &format!("cannot load `{g}`"),
                    "name a built-in catalog or a catalog file",
                )
            })?;
            catalogs.push(c);
        }
        Self::from_catalogs(spec, origin, &catalogs, params)
    }

    /// Compiles a rules spec whose goal catalogs are already loaded (in the order of
    /// [`RulesSpec::goals`]), e.g. catalogs generated in memory ([`crate::goals::rulegen`]); the same
    /// checks as [`Compound::from_spec`], the rule checker included.
    pub fn from_catalogs(spec: &RulesSpec, origin: &str, catalogs: &[Catalog], params: &RewardParams) -> Result<Self> {
        let space = StateSpace::preset(&spec.space).map_err(|_| {
            Error::invalid(
                origin,
                "space",
                format!("`{}` is not a known state space", spec.space),
                format!("use {}", names::one_of_names(&keys(&crate::learn::space::SPACES))),
            )
        })?;
        params.validate(origin, space.len())?;
        check_catalog_spaces(origin, catalogs, &space)?;
        check_rules_file(spec, origin, catalogs)?;
        if spec.rules.is_empty() {
            return Err(Error::invalid(
                origin,
                "rule",
                "has no rules",
                "add at least one [[rule]]",
            ));
        }
        let rules = spec
            .rules
            .iter()
            .enumerate()
            .map(|(i, r)| compile_rule(origin, i, r, catalogs, params, &space))
            .collect::<Result<Vec<_>>>()?;
        let compound = Compound {
            name: spec.name.clone(),
            rules,
            phi: params.phi,
            view: View::new(params.on, &space),
        };
        // Load-time guarantee: every rule can fire and can reward (crate::learn::reward::rulecheck).
        let report = super::rulecheck::check(&compound.rules, compound.view.on(), &space);
        if let Some((i, why, fix)) = report.first_problem() {
            return Err(Error::invalid(origin, format!("rule[{i}]"), why, fix));
        }
        Ok(compound)
    }

    /// Loads a built-in rule set by name, or a rules file.
    pub fn load(name_or_path: &str, params: &RewardParams) -> Result<Self> {
        if let Some((text, origin)) = names::text(&RULES, Kind::Rules, name_or_path) {
            let spec = parse_rules(text, &origin)?;
            return Self::from_spec(&spec, &origin, None, params);
        }
        if let Some(e) = names::misspelt(Kind::Rules.noun(), name_or_path, &keys(&RULES)) {
            return Err(e);
        }
        let text = Error::read_config(name_or_path)?;
        let spec = parse_rules(&text, name_or_path)?;
        Self::from_spec(&spec, name_or_path, Path::new(name_or_path).parent(), params)
    }

    /// A rule set of already compiled rules over `space`, without a rules file: what the Python
    /// package builds for rules of one's own. `phi` is the reward when no rule holds and `on`
    /// says how conditions read the state. The same load-time check as [`Compound::from_spec`]
    /// runs ([`crate::learn::reward::rulecheck`]): a rule that can never fire or never reward is refused, with
    /// `origin` and the rule's index in the error.
    pub fn from_rules(
        origin: &str,
        name: String,
        rules: Vec<Rule>,
        phi: f64,
        on: RewardOn,
        space: &StateSpace,
    ) -> Result<Self> {
        let compound = Compound {
            name,
            rules,
            phi,
            view: View::new(on, space),
        };
        let report = super::rulecheck::check(&compound.rules, compound.view.on(), space);
        if let Some((i, why, fix)) = report.first_problem() {
            return Err(Error::invalid(origin, format!("rule[{i}]"), why, fix));
        }
        Ok(compound)
    }

    /// The index of the rule that applies to `state`.
    #[inline]
    pub fn rule_for(&self, state: &[f64]) -> Option<usize> {
        let v = &self.view;
        self.rules
            .iter()
            .position(|r| r.condition.holds_by(|i| v.get(state, i)))
    }

    /// How conditions and rewards read the state.
    pub fn view(&self) -> &View {
        &self.view
    }
}

/// Parses a rules file's text.
pub fn parse_rules(text: &str, origin: &str) -> Result<RulesSpec> {
    toml::from_str(text).map_err(|e| Error::Parse {
        origin: origin.to_string(),
        message: goalrl_sim::input::toml_message(origin, text, &e),
    })
}

impl RewardFunction for Compound {
    #[inline]
    fn evaluate(&self, prev: &[f64], cur: &[f64]) -> Outcome {
        match self.rule_for(cur) {
            Some(i) => {
                let o = self.rules[i].reward.evaluate(prev, cur);
                Outcome { within: false, ..o }
            }
            None => Outcome {
                reward: self.phi,
                success: false,
                within: false,
            },
        }
    }
}

/// Every catalog of a rules file is in the rules' state space.
fn check_catalog_spaces(origin: &str, catalogs: &[Catalog], space: &StateSpace) -> Result<()> {
    if let Some((i, c)) = catalogs
        .iter()
        .enumerate()
        .find(|(_, c)| c.state_space().names() != space.names())
    {
        return Err(Error::invalid(
            origin,
            format!("goals[{i}]"),
            format!(
                "catalog `{}` is in space `{}`, the rules in `{}`",
                c.name,
                c.state_space().name,
                space.name
            ),
            "use goals written in the rules' state space",
        ));
    }
    Ok(())
}

/// Compiles rule `i` of a rules file, `r`: its condition, and its goal (found in `catalogs`,
/// of the kind its goal type takes) as a primitive reward.
fn compile_rule(
    origin: &str,
    i: usize,
    r: &RuleSpec,
    catalogs: &[Catalog],
    params: &RewardParams,
    space: &StateSpace,
) -> Result<Rule> {
    let condition = Condition::parse(&r.when, space).map_err(|m| {
        Error::invalid(
            origin,
            format!("rule[{i}].when"),
            m,
            "write comparisons like `sL == 1 and sFL == 0`",
        )
    })?;
    let (cat, goal) = catalogs
        .iter()
        .find_map(|c| c.get(&r.goal).map(|g| (c, g)))
        .ok_or_else(|| {
            Error::invalid(
                origin,
                format!("rule[{i}].goal"),
                format!("`{}` is in none of the goal catalogs", r.goal),
                "name a goal id from the catalogs listed in `goals`",
            )
        })?;
    let want = r.ty.goal_kind();
    if cat.kind != want {
        return Err(Error::invalid(
            origin,
            format!("rule[{i}].goal"),
            format!(
                "`{}` is a {:?} goal but a {} reward needs a {:?} goal",
                r.goal,
                cat.kind,
                r.ty.as_str(),
                want
            ),
            "achievement rules take event goals; the others take state goals",
        ));
    }
    Ok(Rule {
        condition,
        reward: Primitive::new(r.ty, goal.values.clone(), params.clone(), space)?.with_free(&goal.free_mask(space)),
        goal_id: r.goal.clone(),
    })
}

/// What a rules file's compiler does not see rule by rule: the set's name names rows (and so
/// files), its words are drawn, and the goal a rule names is found in exactly one of its
/// catalogs.
fn check_rules_file(spec: &RulesSpec, origin: &str, catalogs: &[Catalog]) -> Result<()> {
    crate::input::name(origin, "name", &spec.name)?;
    crate::input::text(origin, "description", &spec.description)?;
    for (i, r) in spec.rules.iter().enumerate() {
        crate::input::text(origin, format!("rule[{i}].paper"), &r.paper)?;
        crate::input::text(origin, format!("rule[{i}].when"), &r.when)?;
    }
    let mut owner: std::collections::BTreeMap<&str, usize> = std::collections::BTreeMap::new();
    for (k, c) in catalogs.iter().enumerate() {
        for g in &c.goals {
            if let Some(j) = owner.insert(g.id.as_str(), k) {
                return Err(Error::invalid(
                    origin,
                    format!("goals[{k}]"),
                    format!(
                        "catalog `{}` holds goal `{}`, which goals[{j}] (`{}`) holds too: a rule naming it would be ambiguous",
                        c.name, g.id, catalogs[j].name
                    ),
                    "list each catalog once, and use catalogs whose goal ids differ",
                ));
            }
        }
    }
    Ok(())
}

// The tests of this module: tests/integration/learn_reward_compound.rs.
