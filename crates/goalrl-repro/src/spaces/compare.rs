//! The comparisons of state spaces computed from a run's experiments ([`compare`]; the rules of
//! a group are in the parent module's documentation).

use crate::results::ExperimentResult;

use super::{GoalAt, SpaceComparison, SpaceMember, GRANULARITY_GOALS};

/// The comparisons among `experiments` (see the module docs), in the order of their defaults.
pub fn compare(experiments: &[ExperimentResult]) -> Vec<SpaceComparison> {
    experiments
        .iter()
        .filter(|b| b.seeds_from.is_none())
        .filter_map(|b| {
            let mut variants: Vec<&ExperimentResult> = experiments
                .iter()
                .filter(|e| e.seeds_from.as_deref() == Some(b.id.as_str()))
                .filter(|e| e.reward_on == b.reward_on && e.space != b.space)
                .collect();
            if variants.is_empty() {
                return None;
            }
            variants.sort_by(|x, y| (x.space.states, &x.id).cmp(&(y.space.states, &y.id)));
            Some(SpaceComparison {
                base: b.id.clone(),
                paper: b.paper.clone(),
                members: std::iter::once(b).chain(variants).map(member).collect(),
            })
        })
        .collect()
}

fn member(e: &ExperimentResult) -> SpaceMember {
    let visited: Vec<f64> = e
        .goals
        .iter()
        .filter_map(|g| g.states.as_ref().map(|s| s.mean))
        .collect();
    let mean =
        |m: &std::collections::BTreeMap<String, goalrl::learn::metrics::Summary>| m.get("M2").map_or(0.0, |s| s.mean);
    SpaceMember {
        experiment: e.id.clone(),
        space: e.space.clone(),
        pattern: e.agreement.pattern,
        numbers: e.agreement.numbers,
        learned: e.agreement.learned,
        states_visited: if visited.is_empty() {
            0.0
        } else {
            visited.iter().sum::<f64>() / visited.len() as f64
        },
        goals: GRANULARITY_GOALS
            .iter()
            .filter_map(|id| e.goals.iter().find(|g| g.goal == *id))
            .map(|g| GoalAt {
                goal: g.goal.clone(),
                m2: mean(&g.metrics),
                random_m2: mean(&g.baseline),
                learned: g.learned.learned,
            })
            .collect(),
    }
}
