//! A compiled rule of a compound reward: its condition on the current state and its primitive
//! reward. Conditions are parsed here; the compound reward ([`super::compound`]) tries the rules
//! in order, and the rule checker ([`super::rulecheck`]) reasons about their conditions. Both
//! read this module; neither imports the other's internals, so the checker can run at load
//! time without a cycle.

use super::Primitive;
use crate::learn::space::StateSpace;

/// A comparison operator.
#[derive(Debug, Clone, Copy, PartialEq)]
#[doc(hidden)] // public for tests/integration/learn_reward_rulecheck.rs only, not part of the API
pub enum Op {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

/// One comparison `attr op value`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[doc(hidden)] // public for tests/integration/learn_reward_rulecheck.rs only, not part of the API
pub struct Cmp {
    pub(crate) attr: usize,
    pub(crate) op: Op,
    pub(crate) value: f64,
}

impl Cmp {
    #[inline]
    fn holds(&self, x: f64) -> bool {
        match self.op {
            Op::Eq => x == self.value,
            Op::Ne => x != self.value,
            Op::Lt => x < self.value,
            Op::Le => x <= self.value,
            Op::Gt => x > self.value,
            Op::Ge => x >= self.value,
        }
    }
}

/// A condition in disjunctive normal form: any of the conjunctions holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    pub(crate) any: Vec<Vec<Cmp>>,
    text: String,
}

impl Condition {
    /// Parses a condition over the attributes of `space`.
    pub fn parse(text: &str, space: &StateSpace) -> std::result::Result<Self, String> {
        let norm = text.replace("&&", " and ").replace("||", " or ");
        let t = norm.trim();
        if t.eq_ignore_ascii_case("true") || t.eq_ignore_ascii_case("else") {
            return Ok(Condition {
                any: vec![vec![]],
                text: text.to_string(),
            });
        }
        let mut any = Vec::new();
        for disj in split_word(t, "or") {
            let mut all = Vec::new();
            for c in split_word(&disj, "and") {
                all.push(parse_cmp(c.trim(), space)?);
            }
            any.push(all);
        }
        Ok(Condition {
            any,
            text: text.to_string(),
        })
    }

    /// Whether the condition holds for the state `s`, its values read as they are (no [`View`](super::View)
    /// applied; [`Compound::rule_for`](super::compound::Compound::rule_for) reads the state through the compound's view).
    #[inline]
    pub fn holds(&self, s: &[f64]) -> bool {
        self.holds_by(|i| s[i])
    }

    /// Whether the condition holds for the state whose attribute `i` is `x(i)`.
    #[inline]
    pub fn holds_by(&self, x: impl Fn(usize) -> f64) -> bool {
        self.any.iter().any(|all| all.iter().all(|c| c.holds(x(c.attr))))
    }

    /// The condition as written, before `&&` and `||` are read as `and` and `or`.
    pub fn text(&self) -> &str {
        &self.text
    }
}

fn split_word(s: &str, word: &str) -> Vec<String> {
    let mut parts = vec![String::new()];
    for tok in s.split_whitespace() {
        if tok.eq_ignore_ascii_case(word) {
            parts.push(String::new());
        } else {
            let last = parts.last_mut().expect("non-empty");
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(tok);
        }
    }
    parts
}

fn parse_cmp(c: &str, space: &StateSpace) -> std::result::Result<Cmp, String> {
    const OPS: [(&str, Op); 6] = [
        ("==", Op::Eq),
        ("!=", Op::Ne),
        ("<=", Op::Le),
        (">=", Op::Ge),
        ("<", Op::Lt),
        (">", Op::Gt),
    ];
    for (sym, op) in OPS {
        if let Some((lhs, rhs)) = c.split_once(sym) {
            let name = lhs.trim();
            let attr = space.position(name).ok_or_else(|| {
                format!(
                    "`{name}` is not an attribute of `{}` ({})",
                    space.name,
                    space.names().join(", ")
                )
            })?;
            let value: f64 = rhs
                .trim()
                .parse()
                .map_err(|_| format!("`{}` in `{c}` is not a number", rhs.trim()))?;
            if !value.is_finite() {
                return Err(format!("`{c}` compares with a non-finite number"));
            }
            return Ok(Cmp { attr, op, value });
        }
    }
    Err(format!("`{c}` is not a comparison like `sL == 1`"))
}

/// A compiled rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// When the rule applies: a condition on the current state `S_t`.
    pub condition: Condition,
    /// The primitive reward paid while the rule applies: its goal type and goal, with the
    /// attributes the goal leaves free out of the distance ([`Primitive::with_free`]).
    pub reward: Primitive,
    /// The goal's id, as the rules file names it.
    pub goal_id: String,
}
