//! Goal generation: experience gathering, SART clustering, screening and descriptions (the
//! paper's Section 3, after Merrick, Siddique & Rano 2016).
//!
//! 1. **Gathering** ([`gather`]): a uniformly random policy drives the robot for N steps; every
//!    state vector `S_t` and every event `E_t = S_t − S_{t−1}` is recorded.
//! 2. **Clustering**: states and events are clustered separately with [`Sart`]. States are
//!    normalised over the state space's own ranges (`[-π, π]` for speeds and θ, `[0, 1]` for
//!    binary sensors); events over `[-b, b]` with `b` the largest change one step can cause
//!    ([`EventBounds`]: ~1.57 rad/s for a wheel, ~0.16 rad for θ, 1 for a sensor), so that
//!    the vigilance means the same fraction of what one action can do. Angle changes are
//!    wrapped (turning across ±π is a small event; [`StateSpace::event`] — rewards wrap them
//!    only with the angle-aware distance, as [`crate::learn::space`] explains).
//! 3. **Centres**: a centre is the mean of its cluster; binary attributes are then shifted to the
//!    nearest valid value (0/1 for states, −1/0/1 for events) and continuous ones rounded to
//!    0.1, as the paper prints them — the paper's suggested fix for hybrid centroids
//!    (Section 4.4: "shift the cluster centroids to the nearest valid attribute value").
//! 4. **Screening** ([`Screen`]), going beyond the paper: a goal is flagged invalid, with the
//!    reason, when its cluster is below a minimum size; when an event is larger than one action
//!    can cause in one step ([`EventBounds`], measured from the action set and the motor model by
//!    driving the simulated wheels through every pattern of held actions); or when a state's
//!    sensor pattern cannot be read anywhere in the arena ([`crate::goals::opportunity`], checked by
//!    placing the simulated robot).
//! 5. **Descriptions** ([`describe`]): words from the attributes, as the paper wrote them by hand.
//!
//! Gathering, clustering and screening work on the **state vector** (continuous speeds and
//! angle), whatever an experiment's `RewardParams::on` says: a cluster centre on the learning
//! state would be a bin representative, and the paper's goals (Tables 1 and 4) are clearly not
//! (G1's 2.5 and 1.8 are no bin centres of 9 bins over [-π, π]). A generated catalog records
//! this in its `generation` table (`on = "state-vector"`).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use goalrl_sim::memo::Memo;
use goalrl_sim::Simulator;

use crate::error::{Error, Result};
use crate::goals::opportunity::pattern_found;
use crate::goals::sart::{Sart, SartParams};
use crate::learn::env::{ActionSet, Environment, EpuckEnv};
use crate::learn::goal::{Catalog, Goal, GoalKind, SpaceRef};
use crate::learn::space::StateSpace;
use crate::rng::{below, rng};

/// The most clusters one clustering of [`generate`] may make.
pub const MAX_CLUSTERS: usize = 2_000;
// Every catalog generated can be loaded (catalogs hold at most `goal::MAX_GOALS` goals).
const _: () = assert!(MAX_CLUSTERS <= crate::learn::goal::MAX_GOALS);

/// Goal generation's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GenerateParams {
    /// Random-policy steps (default 100,000: four of the paper's trials).
    pub steps: u64,
    /// Seed of the random experience.
    pub seed: u64,
    /// SART's parameters.
    pub sart: SartParams,
    /// The vigilance for events, when it should differ from the states' (default: the same).
    /// Sensor events are rare, so a vigilance fine enough for states splits them into clusters
    /// too small to pass the minimum size.
    pub event_vigilance: Option<f64>,
    /// Clusters with fewer experiences than this are flagged (default 0.02% of the steps, at
    /// least 2 — 20 in 100,000 — the paper's suggested threshold (Section 4.4), whose value it
    /// does not give; 0 here means that default).
    pub min_cluster: u64,
    /// Orientation samples per cell for the geometry check (default 8).
    pub geometry_samples: u32,
}

impl Default for GenerateParams {
    fn default() -> Self {
        Self {
            steps: 100_000,
            seed: 1,
            sart: SartParams::default(),
            event_vigilance: None,
            min_cluster: 0,
            geometry_samples: 8,
        }
    }
}

impl GenerateParams {
    /// The smallest cluster kept valid: `min_cluster`, or 0.02% of the steps when 0.
    pub fn min_cluster(&self) -> u64 {
        if self.min_cluster > 0 {
            self.min_cluster
        } else {
            (self.steps / 5000).max(2)
        }
    }
}

/// Recorded experience: flat rows of `dim` values.
#[derive(Debug, Clone, PartialEq)]
pub struct Experience {
    /// Length of a state vector.
    pub dim: usize,
    /// The states, `dim` values each, one after another.
    pub states: Vec<f64>,
    /// The events (state differences), `dim` values each.
    pub events: Vec<f64>,
}

/// Runs a uniformly random policy for `steps` steps and records states and events.
pub fn gather(env: &mut EpuckEnv, steps: u64, seed: u64) -> Experience {
    let dim = env.space().len();
    let mut r = rng(seed);
    let mut states = Vec::with_capacity(steps as usize * dim);
    let mut events = Vec::with_capacity(steps as usize * dim);
    let mut prev = env.observation().to_vec();
    let n = env.num_actions() as u32;
    for _ in 0..steps {
        env.step(below(&mut r, n) as usize);
        let cur = env.observation();
        states.extend_from_slice(cur);
        // An angle's change is wrapped: turning across ±π is a small event, not a 2π one.
        events.extend(env.space().event(&prev, cur));
        prev.copy_from_slice(cur);
    }
    Experience { dim, states, events }
}

/// The range of each attribute of `space`.
fn ranges(space: &StateSpace) -> Vec<(f64, f64)> {
    space.attributes.iter().map(|a| a.binning.range()).collect()
}

/// Snaps a centre to valid values: binary attributes to the nearest of 0/1 (states) or
/// −1/0/1 (events), the rest to 0.1.
fn snap(space: &StateSpace, kind: GoalKind, c: &[f64]) -> Vec<f64> {
    c.iter()
        .zip(&space.attributes)
        .map(|(&v, a)| match (a.is_binary(), kind) {
            (true, GoalKind::State) => v.round().clamp(0.0, 1.0),
            (true, GoalKind::Event) => v.round().clamp(-1.0, 1.0),
            (false, _) => {
                let r = (v * 10.0).round() / 10.0;
                if r == 0.0 {
                    0.0
                } else {
                    r
                }
            }
        })
        .collect()
}

/// The largest one-step change of each attribute that the action set and motor model allow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventBounds {
    /// Per attribute of the space; binary attributes have 1.
    pub max_change: Vec<f64>,
}

impl EventBounds {
    /// Measures the bounds by driving the simulated robot (in free space, far from walls)
    /// through every sequence "hold action a (40 steps), hold b (40 steps), hold c (10 steps)"
    /// and recording the largest one-step change of every continuous attribute, plus one
    /// encoder count per control period of measurement slack.
    ///
    /// The bounds depend on the robot's parameters, the space and the action set only, and a
    /// run asks for the same ones many times (each experiment's screening, each sweep point's
    /// goal generation: a 2,000-point sweep spent about a third of its set-up measuring the one
    /// robot again); the process keeps what it measured, by those three written out exactly.
    pub fn measure(sim: &Simulator, space: &StateSpace, actions: ActionSet) -> Result<Self> {
        static MEASURED: Memo<String, EventBounds> = Memo::new(16);
        // serde_json writes every f64 so that it reads back to the same bits: equal keys are
        // equal inputs.
        let key = serde_json::to_string(&(sim.params(), space, actions)).map_err(|e| Error::Parse {
            origin: "event bounds".to_string(),
            message: e.to_string(),
        })?;
        MEASURED.get_or_try(key, || Self::measure_once(sim, space, actions))
    }

    /// [`EventBounds::measure`] without the memo.
    #[doc(hidden)] // public for tests/integration/goals_generate.rs only, not part of the API
    pub fn measure_once(sim: &Simulator, space: &StateSpace, actions: ActionSet) -> Result<Self> {
        let arena = goalrl_sim::Arena::preset("open-5m")?;
        let free = Simulator::new(arena, sim.params().clone())?;
        let n = actions.len();
        let dim = space.len();
        let mut max = vec![0.0_f64; dim];
        for a in 0..n {
            for b in 0..n {
                for c in 0..n {
                    let mut env = EpuckEnv::new(free.clone(), space.clone(), actions, 0)?;
                    let mut prev = env.observation().to_vec();
                    for (act, k) in [(a, 40), (b, 40), (c, 10)] {
                        for _ in 0..k {
                            env.step(act);
                            let cur = env.observation();
                            for (m, d) in max.iter_mut().zip(space.event(&prev, cur)) {
                                *m = m.max(d.abs());
                            }
                            prev.copy_from_slice(cur);
                        }
                    }
                }
            }
        }
        let p = sim.params();
        // One encoder count over the period, rad/s; none when the speed is not quantised
        // (`encoder_steps_per_rev = 0`), which gave an infinite slack before.
        let count = match p.motor.encoder_steps_per_rev {
            0 => 0.0,
            steps => std::f64::consts::TAU / steps as f64 / p.dt,
        };
        let max_change = max
            .iter()
            .zip(&space.attributes)
            .map(|(&m, a)| {
                if a.is_binary() {
                    1.0
                } else if a.is_wheel_speed() {
                    m + count
                } else {
                    m * 1.05
                }
            })
            .collect();
        Ok(EventBounds { max_change })
    }
}

/// What screening checks goals against.
#[derive(Debug, Clone, Copy)]
pub struct Screen<'a> {
    /// The simulator of the arena.
    pub sim: &'a Simulator,
    /// The state space.
    pub space: &'a StateSpace,
    /// What one step can change (event bounds).
    pub bounds: &'a EventBounds,
    /// Clusters smaller than this are flagged.
    pub min_cluster: u64,
    /// Orientation samples per cell for the geometry check.
    pub samples: u32,
}

impl Screen<'_> {
    /// Why a goal cannot be valid, if it cannot.
    pub fn check(&self, kind: GoalKind, values: &[f64], cluster: u64) -> Option<String> {
        screen(self, kind, values, &[], cluster)
    }

    /// [`Screen::check`] for a goal that leaves the attributes with `free[i]` free: they are
    /// neither bounded (events) nor required of the geometry (states).
    pub fn check_free(&self, kind: GoalKind, values: &[f64], free: &[bool], cluster: u64) -> Option<String> {
        screen(self, kind, values, free, cluster)
    }
}

/// The space and values without the attributes for which `drop(i)` holds.
fn restrict(space: &StateSpace, v: &[f64], drop: impl Fn(usize) -> bool) -> (StateSpace, Vec<f64>) {
    let keep: Vec<usize> = (0..space.len()).filter(|&i| !drop(i)).collect();
    (
        StateSpace {
            name: space.name.clone(),
            attributes: keep.iter().map(|&i| space.attributes[i].clone()).collect(),
        },
        keep.iter().map(|&i| v[i]).collect(),
    )
}

fn screen(sc: &Screen, kind: GoalKind, values: &[f64], free: &[bool], cluster: u64) -> Option<String> {
    let (sim, bounds, min_cluster, samples) = (sc.sim, sc.bounds, sc.min_cluster, sc.samples);
    let is_free = |i: usize| free.get(i).copied().unwrap_or(false);
    let space = sc.space;
    if cluster < min_cluster {
        return Some(format!(
            "cluster of {cluster} experiences, below the minimum of {min_cluster}"
        ));
    }
    match kind {
        GoalKind::Event => {
            for (i, (&v, &b)) in values.iter().zip(&bounds.max_change).enumerate() {
                if v.abs() > b && !is_free(i) {
                    return Some(format!(
                        "a change of {v} in {} is larger than one step allows (at most {b:.2})",
                        space.attributes[i].name
                    ));
                }
            }
            None
        }
        GoalKind::State => {
            // The attributes the geometry is asked about: the constrained ones, without θ (the
            // geometric map samples every orientation).
            let theta = |i: usize| space.attributes[i].is_heading();
            let (space, values) = &restrict(space, values, |i| is_free(i) || theta(i));
            let any_sensor = space.attributes.iter().any(|a| a.is_sensor());
            if !any_sensor {
                return None;
            }
            (!pattern_found(sim, space, values, samples)).then(|| {
                format!(
                    "the sensor pattern ({}) cannot be read anywhere in arena `{}`",
                    sensor_words(space, values).unwrap_or_else(|| "no obstacle".into()),
                    sim.arena().name
                )
            })
        }
    }
}

/// The space without its orientation (so the geometry check samples all orientations).
const PLACES: [(&str, &str); 9] = [
    ("sL", "on the left"),
    ("sR", "on the right"),
    ("sFL", "in front on the left"),
    ("sFR", "in front on the right"),
    ("sRL", "behind on the left"),
    ("sRR", "behind on the right"),
    ("gL", "under the left ground sensor"),
    ("gC", "under the centre ground sensor"),
    ("gR", "under the right ground sensor"),
];

fn value_of<'a>(space: &StateSpace, v: &'a [f64], name: &str) -> Option<&'a f64> {
    space.position(name).and_then(|i| v.get(i))
}

/// "the left and front left" for the sensors at `want` (1 or −1).
fn places(space: &StateSpace, v: &[f64], want: f64) -> Vec<&'static str> {
    let mut p: Vec<&'static str> = PLACES
        .iter()
        .filter(|(n, _)| value_of(space, v, n).is_some_and(|x| (*x - want).abs() < 0.5))
        .map(|(_, p)| *p)
        .collect();
    // Both front (or both rear) sensors read as one place.
    for (a, b, both) in [
        ("in front on the left", "in front on the right", "in front"),
        ("behind on the left", "behind on the right", "behind"),
    ] {
        if let (Some(i), Some(j)) = (p.iter().position(|x| *x == a), p.iter().position(|x| *x == b)) {
            p[i] = both;
            p.remove(j);
        }
    }
    p
}

fn list(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [a] => a.to_string(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

fn sensor_words(space: &StateSpace, v: &[f64]) -> Option<String> {
    let p = places(space, v, 1.0);
    (!p.is_empty()).then(|| format!("obstacle {}", list(&p)))
}

fn speed_word(s: f64) -> &'static str {
    match s.abs() {
        x if x < 0.8 => "low",
        x if x < 1.8 => "moderate",
        _ => "high",
    }
}

/// Describes a goal in words from its attributes.
pub fn describe(space: &StateSpace, kind: GoalKind, v: &[f64]) -> String {
    let wr = value_of(space, v, "wR").copied();
    let wl = value_of(space, v, "wL").copied();
    let (dr, dl) = (
        value_of(space, v, "wR_dir").copied(),
        value_of(space, v, "wL_dir").copied(),
    );
    match kind {
        GoalKind::State => {
            let motion = match (wr, wl, dr, dl) {
                (Some(r), Some(l), _, _) => {
                    let still = 0.25;
                    if r.abs() < still && l.abs() < still {
                        "stopped".to_string()
                    } else if r > still && l > still && (r - l).abs() < 0.5 {
                        format!("move forward at {} speed", speed_word((r + l) / 2.0))
                    } else if r < -still && l < -still && (r - l).abs() < 0.5 {
                        format!("move backward at {} speed", speed_word((r + l) / 2.0))
                    } else if r > 0.0 && l < 0.0 || r < 0.0 && l > 0.0 {
                        format!("spin {}", if r > l { "left" } else { "right" })
                    } else {
                        let dir = if r + l >= 0.0 { "forward" } else { "backward" };
                        let side = if (r > l) == (r + l >= 0.0) { "left" } else { "right" };
                        format!("turn {side} moving {dir}")
                    }
                }
                (_, _, Some(r), Some(l)) => match (r >= 0.5, l >= 0.5) {
                    (true, true) => "move forward".into(),
                    (false, false) => "move backward".into(),
                    (true, false) => "turn left".into(),
                    (false, true) => "turn right".into(),
                },
                _ => "be".into(),
            };
            match sensor_words(space, v) {
                Some(s) => format!("{motion} with an {s}"),
                None => format!("{motion} in free space"),
            }
        }
        GoalKind::Event => {
            let mut parts = Vec::new();
            if let (Some(r), Some(l)) = (wr, wl) {
                let t = 0.25;
                if r > t && l > t {
                    parts.push("speed up both wheels".to_string());
                } else if r < -t && l < -t {
                    parts.push("slow down both wheels".to_string());
                } else if r - l > t {
                    parts.push("turn left".to_string());
                } else if l - r > t {
                    parts.push("turn right".to_string());
                }
            }
            let gained = places(space, v, 1.0);
            if !gained.is_empty() {
                parts.push(format!("detect an obstacle {}", list(&gained)));
            }
            let lost = places(space, v, -1.0);
            if !lost.is_empty() {
                parts.push(format!("lose the obstacle {}", list(&lost)));
            }
            if parts.is_empty() {
                "no change".into()
            } else {
                parts.join(", ")
            }
        }
    }
}

/// Generates, screens and describes state goals (maintenance) and event goals (achievement).
pub fn generate(
    sim: &Simulator,
    space: &StateSpace,
    actions: ActionSet,
    p: &GenerateParams,
) -> Result<(Catalog, Catalog)> {
    p.sart.validate("goals generate")?;
    let event_sart = SartParams {
        vigilance: p.event_vigilance.unwrap_or(p.sart.vigilance),
        ..p.sart.clone()
    };
    event_sart.validate("goals generate (events)")?;
    let mut env = EpuckEnv::new(sim.clone(), space.clone(), actions, p.seed)?;
    let exp = gather(&mut env, p.steps, p.seed);
    let bounds = EventBounds::measure(sim, space, actions)?;
    let state_ranges = ranges(space);
    let event_ranges: Vec<(f64, f64)> = bounds.max_change.iter().map(|&b| (-b, b)).collect();
    let generation = generation_record(sim, actions, p, event_sart.vigilance);
    let screen = Screen {
        sim,
        space,
        bounds: &bounds,
        min_cluster: p.min_cluster(),
        samples: p.geometry_samples,
    };
    let mut out = Vec::new();
    for (kind, data, rng, prefix, name, params) in [
        (GoalKind::State, &exp.states, &state_ranges, "G", "maintenance", &p.sart),
        (
            GoalKind::Event,
            &exp.events,
            &event_ranges,
            "aG",
            "achievement",
            &event_sart,
        ),
    ] {
        let clusters = cluster(kind, data, rng, params, name, space, p)?;
        out.push(Catalog {
            name: format!("generated-{name}"),
            kind,
            space: SpaceRef::Inline(space.clone()),
            source: format!("goalrl goals generate: SART over {} random-policy steps", p.steps),
            generation: generation.clone(),
            goals: goals_of(&clusters, kind, prefix, &screen),
        });
    }
    let events = out.pop().expect("two catalogs");
    let states = out.pop().expect("two catalogs");
    Ok((states, events))
}

/// How a generated catalog was made (its `generation` table): the arena, the experience, the
/// clustering's parameters (`event_vigilance` the one used), the policy, the actions, the motor.
fn generation_record(
    sim: &Simulator,
    actions: ActionSet,
    p: &GenerateParams,
    event_vigilance: f64,
) -> BTreeMap<String, toml::Value> {
    let mut generation = BTreeMap::new();
    generation.insert("arena".to_string(), toml::Value::from(sim.arena().name.clone()));
    generation.insert("steps".to_string(), toml::Value::from(p.steps as i64));
    generation.insert("seed".to_string(), toml::Value::from(p.seed as i64));
    generation.insert("on".to_string(), toml::Value::from("state-vector"));
    generation.insert("vigilance".to_string(), toml::Value::from(p.sart.vigilance));
    generation.insert("event_vigilance".to_string(), toml::Value::from(event_vigilance));
    generation.insert(
        "similarity".to_string(),
        toml::Value::from(format!("{:?}", p.sart.similarity)),
    );
    generation.insert("update".to_string(), toml::Value::from(format!("{:?}", p.sart.update)));
    generation.insert("min_cluster".to_string(), toml::Value::from(p.min_cluster() as i64));
    generation.insert("policy".to_string(), toml::Value::from("uniformly random actions"));
    generation.insert("actions".to_string(), toml::Value::from(format!("{actions:?}")));
    generation.insert(
        "motor".to_string(),
        toml::Value::from(format!("{:?}", sim.params().motor.model)),
    );
    generation
}

/// SART over the rows of `data` (states or events, of spans `ranges`) with `params`: the
/// clusters' centres and sizes, largest first. `name` names the clustering in the error.
fn cluster(
    kind: GoalKind,
    data: &[f64],
    ranges: &[(f64, f64)],
    params: &SartParams,
    name: &str,
    space: &StateSpace,
    p: &GenerateParams,
) -> Result<Vec<(Vec<f64>, u64)>> {
    let mut sart = Sart::new(params.clone(), ranges)?;
    // Every input is compared with every cluster, and every cluster is screened: a vigilance
    // so high that nearly every step makes its own cluster would not finish. Stop at
    // MAX_CLUSTERS, with the fix.
    for row in data.chunks_exact(space.len()) {
        sart.present(row);
        if sart.len() > MAX_CLUSTERS {
            let param = if kind == GoalKind::State || p.event_vigilance.is_none() {
                "vigilance"
            } else {
                "event_vigilance"
            };
            return Err(Error::parameter_value(
                param,
                params.vigilance,
                format!("the {name} clustering made more than {MAX_CLUSTERS} clusters (each is compared with every step and screened, so this would not finish)"),
                "lower it (the documented runs use 0.85-0.93)",
            ));
        }
    }
    let mut clusters: Vec<(Vec<f64>, u64)> = sart.centres().into_iter().zip(sart.counts().iter().copied()).collect();
    clusters.sort_by_key(|c| std::cmp::Reverse(c.1));
    Ok(clusters)
}

/// The goals of `clusters` (largest first): ids `prefix1`, `prefix2`, …, values snapped,
/// screened by `screen` and described.
fn goals_of(clusters: &[(Vec<f64>, u64)], kind: GoalKind, prefix: &str, screen: &Screen) -> Vec<Goal> {
    let space = screen.space;
    clusters
        .iter()
        .enumerate()
        .map(|(i, (c, n))| {
            let values = snap(space, kind, c);
            let why = screen.check(kind, &values, *n);
            Goal {
                id: format!("{prefix}{}", i + 1),
                meaning: describe(space, kind, &values),
                valid: Some(why.is_none()),
                note: why.unwrap_or_default(),
                cluster_size: Some(*n),
                values,
                free: Vec::new(),
            }
        })
        .collect()
}

/// A reference goal's id and its nearest candidate `(id, distance)`, if any is valid.
pub type GoalMatch = (String, Option<(String, f64)>);

/// For each goal of `reference`, the nearest valid goal of `candidates` and the Euclidean
/// distance between their values, over the attributes both goals constrain (see
/// [`Goal::free`]): how a generated catalog compares with the paper's.
pub fn match_goals(reference: &Catalog, candidates: &Catalog) -> Result<Vec<GoalMatch>> {
    let (rs, cs) = (reference.state_space(), candidates.state_space());
    if rs.names() != cs.names() || reference.kind != candidates.kind {
        return Err(crate::error::Error::invalid(
            &candidates.name,
            "space",
            format!(
                "holds {:?} goals over ({}) but `{}` holds {:?} goals over ({})",
                candidates.kind,
                cs.names().join(", "),
                reference.name,
                reference.kind,
                rs.names().join(", ")
            ),
            "compare catalogs of the same kind in the same state space",
        ));
    }
    Ok(reference
        .goals
        .iter()
        .map(|r| {
            let best = candidates
                .goals
                .iter()
                .filter(|c| c.valid != Some(false))
                .map(|c| {
                    let d = (0..rs.len())
                        .filter(|&i| r.constrains(&rs, i) && c.constrains(&cs, i))
                        .map(|i| (r.values[i] - c.values[i]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    (c.id.clone(), d)
                })
                .min_by(|a, b| a.1.total_cmp(&b.1));
            (r.id.clone(), best)
        })
        .collect())
}

// The tests of this module: tests/integration/goals_generate.rs.
