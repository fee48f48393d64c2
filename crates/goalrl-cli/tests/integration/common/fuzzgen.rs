//! Generators of hostile-but-fair input files for the fuzz harness: the four file kinds
//! (experiments, arenas, catalogs, rules) as TOML built from a valid seed by overriding,
//! removing and adding fields with values drawn from a list of edge cases, or by mutating a
//! seed's bytes. Structure-aware generation reaches validation and the run; byte mutation
//! reaches the parsers.

#![allow(dead_code)]

use proptest::prelude::*;
use std::collections::BTreeMap;

/// Where an absolute path in a generated file points; the harness checks nothing appears there.
pub fn escape_dir() -> std::path::PathBuf {
    std::env::temp_dir().join(format!("goalrl-fuzz-escape-{}", std::process::id()))
}

/// Numbers at the edges: zero, negatives, beyond f32 and f64, i64's ends, NaN and infinities.
pub const NUMBERS: &[&str] = &[
    "0",
    "1",
    "2",
    "-1",
    "0.5",
    "0.9",
    "3",
    "25",
    "100",
    "200",
    "1e39",
    "-1e39",
    "1e308",
    "-1e308",
    "1e15",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967296",
    "4294967295",
    "2001",
    "0.0001",
    "-0.0",
    "1e-320",
    "1000",
    "1001",
    "100000001",
];

/// Strings: ids that try to leave `--out`, control characters, built-in names, special files.
pub fn strings() -> Vec<String> {
    let esc = escape_dir().join("x").display().to_string();
    let mut v: Vec<String> = [
        "G1",
        "G2",
        "aG17",
        "../../x",
        "../x",
        "a\\u0000b",
        "\\u0001",
        "",
        " ",
        ".hidden",
        "x.y",
        "curves-mini",
        "paper-table1",
        "paper-table4",
        "section5-goals",
        "section5-events",
        "small-25cm",
        "open-5m",
        "maze",
        "/dev/zero",
        "maintenance",
        "approach",
        "avoidance",
        "achievement",
        "section4",
        "section5",
        "state",
        "event",
        "trajectory",
        "opportunity",
        "curve",
        "wall-following",
        "obstacle-avoidance",
        "mini",
        "arena.toml",
        "cat.toml",
        "rules.toml",
        "exp.toml",
        "table2-approach",
        "true",
        "sL == 1 and sFL == 0",
        "sL == nan",
        "sL ==",
        "wR > 1e309",
        "and or",
        "M1",
        "M9",
        "linear",
        "constant",
        "euclidean",
        "angle-aware",
        "weighted",
        "<b>&amp;</b>",
        "\\u007f",
        "\\ufffe",
        "line\\nbreak",
        "sd",
        "ci95",
    ]
    .iter()
    .map(|s| format!("\"{s}\""))
    .collect();
    v.push(format!("\"{esc}\""));
    v.push(format!("\"{}\"", "x".repeat(70)));
    v.push(format!("\"{}\"", "w".repeat(3000)));
    v
}

/// Arrays and inline tables.
pub const COMPOUND: &[&str] = &[
    "[]",
    "[1, 2, 3]",
    "[0, 0, 0, 0, 0, 0, 0, 0, 0]",
    "[2.5, 2.5, 1.8, 0, 0, 0, 0, 0, 0]",
    "[1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]",
    "[\"G1\", \"G1\"]",
    "[\"G1\", \"G2\"]",
    "[\"M1\", \"M2\"]",
    "[\"section5-goals\", \"section5-events\"]",
    "[\"section5-goals\", \"section5-goals\"]",
    "[[0, 0], [1, 1]]",
    "[[0, 0]]",
    "[0.5, 0.5]",
    "[1e308, -1e308]",
    "[nan, 0]",
    "[-0.1, -0.1]",
    "[0.2, 0.2]",
    "{}",
    "{ kind = \"linear\", start = 0.3, end = 0.05 }",
    "{ kind = \"constant\", value = 2 }",
    "{ kind = \"weighted\", weights = [1, 2] }",
    "{ kind = \"first-order\", tau = 0 }",
    "{ M1 = [37, 8], M2 = [nan] }",
    "{ M1 = [1, 2, 3] }",
    "true",
    "false",
];

pub fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(NUMBERS).prop_map(str::to_string),
        4 => prop::sample::select(strings()),
        2 => prop::sample::select(COMPOUND).prop_map(str::to_string),
    ]
}

/// A TOML document: top-level keys, then `[section]` tables, then `[[array]]` tables.
#[derive(Debug, Clone, Default)]
pub struct Doc {
    pub top: BTreeMap<String, String>,
    pub tables: BTreeMap<String, BTreeMap<String, String>>,
    pub arrays: Vec<(String, BTreeMap<String, String>)>,
}

impl Doc {
    pub fn text(&self) -> String {
        let mut s = String::new();
        for (k, v) in &self.top {
            s.push_str(&format!("{k} = {v}\n"));
        }
        for (name, t) in &self.tables {
            s.push_str(&format!("[{name}]\n"));
            for (k, v) in t {
                s.push_str(&format!("{k} = {v}\n"));
            }
        }
        for (name, t) in &self.arrays {
            s.push_str(&format!("[[{name}]]\n"));
            for (k, v) in t {
                s.push_str(&format!("{k} = {v}\n"));
            }
        }
        s
    }
}

fn kv(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
}

/// The four kinds, each with its valid seed, the keys it knows (where `section.key` is in a
/// `[section]` and `*array.key` in an `[[array]]`), and where mutations go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Experiment,
    Arena,
    Catalog,
    Rules,
}

pub const KINDS: [Kind; 4] = [Kind::Experiment, Kind::Arena, Kind::Catalog, Kind::Rules];

impl Kind {
    pub fn file(self) -> &'static str {
        match self {
            Kind::Experiment => "exp.toml",
            Kind::Arena => "arena.toml",
            Kind::Catalog => "cat.toml",
            Kind::Rules => "rules.toml",
        }
    }

    pub fn seed(self) -> Doc {
        match self {
            Kind::Experiment => Doc {
                top: kv(&[
                    ("id", "\"mini\""),
                    ("arena", "\"small-25cm\""),
                    ("goals", "\"paper-table1\""),
                    ("only", "[\"G1\", \"G2\"]"),
                    ("reward", "\"maintenance\""),
                    ("trials", "2"),
                    ("steps", "100"),
                    ("curve_window", "50"),
                ]),
                tables: BTreeMap::new(),
                arrays: vec![(
                    "figure".into(),
                    kv(&[("id", "\"f\""), ("kind", "\"trajectory\""), ("row", "\"G1\"")]),
                )],
            },
            Kind::Arena => Doc {
                top: kv(&[("name", "\"fuzz\"")]),
                tables: [(
                    "start".to_string(),
                    kv(&[("x", "0.5"), ("y", "0.5"), ("theta_deg", "0")]),
                )]
                .into(),
                arrays: vec![
                    ("rectangle".into(), kv(&[("min", "[0, 0]"), ("max", "[1, 1]")])),
                    ("cylinder".into(), kv(&[("center", "[0.2, 0.2]"), ("radius", "0.05")])),
                ],
            },
            Kind::Catalog => Doc {
                top: kv(&[("name", "\"fuzz\""), ("kind", "\"state\""), ("space", "\"section4\"")]),
                tables: BTreeMap::new(),
                arrays: vec![
                    (
                        "goal".into(),
                        kv(&[("id", "\"G1\""), ("values", "[2.5, 2.5, 1.8, 0, 0, 0, 0, 0, 0]")]),
                    ),
                    (
                        "goal".into(),
                        kv(&[("id", "\"G2\""), ("values", "[0, 0, 0, 0, 0, 0, 0, 0, 0]")]),
                    ),
                ],
            },
            Kind::Rules => Doc {
                top: kv(&[
                    ("name", "\"fuzz-rules\""),
                    ("space", "\"section5\""),
                    ("goals", "[\"section5-goals\", \"section5-events\"]"),
                ]),
                tables: BTreeMap::new(),
                arrays: vec![
                    (
                        "rule".into(),
                        kv(&[
                            ("when", "\"sL == 1\""),
                            ("type", "\"achievement\""),
                            ("goal", "\"turn-left\""),
                        ]),
                    ),
                    (
                        "rule".into(),
                        kv(&[
                            ("when", "\"true\""),
                            ("type", "\"maintenance\""),
                            ("goal", "\"forward\""),
                        ]),
                    ),
                ],
            },
        }
    }

    pub fn keys(self) -> &'static [&'static str] {
        match self {
            Kind::Experiment => &[
                "id",
                "title",
                "paper",
                "paper_note",
                "discussion",
                "arena",
                "space",
                "actions",
                "goals",
                "relabel_goals",
                "chain_trials",
                "action_speeds.delta",
                "action_speeds.turn",
                "reward",
                "avoidance",
                "only",
                "trials",
                "steps",
                "seed",
                "curve_window",
                "metrics",
                "spread",
                "extends",
                "reward_params.rho",
                "reward_params.sigma",
                "reward_params.phi",
                "reward_params.distance",
                "learner.alpha",
                "learner.gamma",
                "learner.planning_steps",
                "learner.epsilon",
                "learner.q_init",
                "learner.planning",
                "robot.body_radius",
                "robot.dt",
                "robot.wheel_radius",
                "robot.axle_length",
                "robot.motor",
                "paper_values.G1",
                "explain.G1",
                "*figure.id",
                "*figure.kind",
                "*figure.row",
                "*figure.steps",
                "*figure.caption",
                "*row.name",
                "*row.label",
                "*row.goal",
                "*row.rules",
                "*row.arena",
                "*row.reward",
            ],
            Kind::Arena => &[
                "name",
                "description",
                "start.x",
                "start.y",
                "start.theta_deg",
                "*rectangle.min",
                "*rectangle.max",
                "*wall.points",
                "*wall.closed",
                "*cylinder.center",
                "*cylinder.radius",
                "*box.center",
                "*box.size",
                "*box.angle_deg",
                "*track.points",
                "*track.width",
                "*track.closed",
                "*ring.center",
                "*ring.radius",
                "*ring.width",
                "*enclosure.center",
                "*enclosure.radius",
            ],
            Kind::Catalog => &[
                "name",
                "kind",
                "space",
                "source",
                "*goal.id",
                "*goal.values",
                "*goal.meaning",
                "*goal.valid",
                "*goal.note",
                "*goal.cluster_size",
                "goal",
            ],
            Kind::Rules => &[
                "name",
                "description",
                "space",
                "goals",
                "*rule.when",
                "*rule.type",
                "*rule.goal",
                "*rule.paper",
                "rule",
            ],
        }
    }
}

/// One change to a document.
#[derive(Debug, Clone)]
pub enum Edit {
    Set { key: usize, value: String, which: usize },
    Remove { key: usize, which: usize },
}

pub fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        5 => (any::<usize>(), value(), any::<usize>()).prop_map(|(key, value, which)| Edit::Set { key, value, which }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(key, which)| Edit::Remove { key, which }),
    ]
}

/// Applies `edits` to `kind`'s seed.
pub fn build(kind: Kind, edits: &[Edit]) -> Doc {
    let mut d = kind.seed();
    let keys = kind.keys();
    for e in edits {
        let (k, which) = match e {
            Edit::Set { key, which, .. } | Edit::Remove { key, which } => (keys[key % keys.len()], *which),
        };
        let value = match e {
            Edit::Set { value, .. } => Some(value.clone()),
            Edit::Remove { .. } => None,
        };
        if let Some(path) = k.strip_prefix('*') {
            let (array, field) = path.split_once('.').expect("array.field");
            let slots: Vec<usize> = (0..d.arrays.len()).filter(|&i| d.arrays[i].0 == array).collect();
            // Edit one of the array's tables, or (one time in four) add a new one.
            let i = if slots.is_empty() || which % 4 == 0 {
                d.arrays.push((array.to_string(), BTreeMap::new()));
                d.arrays.len() - 1
            } else {
                slots[which % slots.len()]
            };
            match value {
                Some(v) => d.arrays[i].1.insert(field.to_string(), v),
                None => d.arrays[i].1.remove(field),
            };
        } else if let Some((table, field)) = k.split_once('.') {
            let t = d.tables.entry(table.to_string()).or_default();
            match value {
                Some(v) => t.insert(field.to_string(), v),
                None => t.remove(field),
            };
        } else {
            match value {
                Some(v) => d.top.insert(k.to_string(), v),
                None => d.top.remove(k),
            };
        }
    }
    d
}

/// A byte-level mutation of a text: replace, insert or delete at a position.
#[derive(Debug, Clone)]
pub enum ByteEdit {
    Replace(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
}

pub fn byte_edit() -> impl Strategy<Value = ByteEdit> {
    let interesting = prop::sample::select(vec![
        b"\x00".to_vec(),
        b"\"".to_vec(),
        b"[".to_vec(),
        b"]]".to_vec(),
        b"\n[[goal]]\n".to_vec(),
        b"=".to_vec(),
        b"\xff\xfe".to_vec(),
        b"1e999".to_vec(),
        b"\n".to_vec(),
        b"'''".to_vec(),
    ]);
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| ByteEdit::Replace(i, b)),
        (any::<usize>(), interesting).prop_map(|(i, b)| ByteEdit::Insert(i, b)),
        (any::<usize>(), 1usize..20).prop_map(|(i, n)| ByteEdit::Delete(i, n)),
    ]
}

pub fn mutate(text: &str, edits: &[ByteEdit]) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    for e in edits {
        let n = b.len().max(1);
        match e {
            ByteEdit::Replace(i, x) => {
                if !b.is_empty() {
                    b[i % n] = *x;
                }
            }
            ByteEdit::Insert(i, x) => {
                let at = i % (b.len() + 1);
                b.splice(at..at, x.iter().copied());
            }
            ByteEdit::Delete(i, k) => {
                if !b.is_empty() {
                    let at = i % n;
                    let end = (at + k).min(b.len());
                    b.drain(at..end);
                }
            }
        }
    }
    b
}
