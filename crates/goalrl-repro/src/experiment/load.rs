//! Loading experiments: an experiment file (or a built-in id) read, its `extends` chain laid
//! over its parents, and the result compiled and validated ([`crate::validate::compile`]).
//!
//! This sits above both the experiment types (the parent module) and validation, which produces
//! them: the types know nothing of how they are loaded, and validation imports only the types,
//! so no module imports back into one that imports it.

use std::collections::BTreeMap;
use std::path::Path;

use goalrl::error::{Error, Result};
use goalrl::learn::reward::RewardOn;

use super::{Experiment, ExperimentSpec, REPRODUCTION_VARIANTS};

impl Experiment {
    /// Parses and validates an experiment; relative paths are resolved against `base`.
    pub fn from_toml(text: &str, origin: &str, base: Option<&Path>) -> Result<Self> {
        let table: toml::Table = toml::from_str(text).map_err(|e: toml::de::Error| Error::Parse {
            origin: origin.to_string(),
            message: goalrl_sim::input::toml_message(origin, text, &e),
        })?;
        Self::from_table(table, origin, base, |_| Ok(()))
    }

    /// [`Experiment::from_toml`] from a parsed table, with `edit` applied to the table after
    /// `extends` is resolved and before it is read as an experiment (a sweep sets each point's
    /// id and seeds there, from what its parents say).
    pub(crate) fn from_table(
        table: toml::Table,
        origin: &str,
        base: Option<&Path>,
        edit: impl FnOnce(&mut toml::Table) -> Result<()>,
    ) -> Result<Self> {
        let mut origins = Origins::new();
        let mut table = with_parents(table, origin, base, 0, &mut origins)?;
        edit(&mut table)?;
        let spec: ExperimentSpec = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| Error::Parse {
                origin: origin.to_string(),
                message: with_field_origin(&goalrl_sim::input::toml_message(origin, "", &e), origin, &origins),
            })?;
        crate::validate::compile(spec, origin, base)
    }

    /// A built-in experiment by id, or an experiment file.
    pub fn load(name_or_path: &str) -> Result<Self> {
        if let Some((text, origin)) = crate::builtin::experiment(name_or_path) {
            return Self::from_toml(text, &origin, None);
        }
        let ids = crate::builtin::experiment_ids();
        if let Some(e) = goalrl::names::misspelt("experiment", name_or_path, &ids) {
            return Err(e);
        }
        let text = goalrl_sim::input::read_config(Path::new(name_or_path)).map_err(|e| Error::Io {
            file: goalrl_sim::input::excerpt(name_or_path),
            message: format!(
                "{e}; fix: give an experiment TOML file or a built-in id ({})",
                crate::builtin::experiment_ids().join(", ")
            ),
        })?;
        Self::from_toml(&text, name_or_path, Path::new(name_or_path).parent())
    }

    /// All the paper's experiments.
    pub fn builtin() -> Result<Vec<Self>> {
        crate::builtin::experiment_ids().into_iter().map(Self::load).collect()
    }

    /// The paper's experiments, then Tables 2 and 3 again with rewards computed on the other
    /// vector ([`Experiment::reward_on_variant`], [`REPRODUCTION_VARIANTS`]): what
    /// `goalrl reproduce` runs.
    pub fn reproduction() -> Result<Vec<Self>> {
        let paper = Self::builtin()?;
        let variants = paper
            .iter()
            .filter(|e| REPRODUCTION_VARIANTS.contains(&e.spec.id.as_str()))
            .map(|e| e.reward_on_variant())
            .collect::<Result<Vec<_>>>()?;
        Ok(paper.into_iter().chain(variants).collect())
    }

    /// The same experiment with rewards, events and M7 computed on the other vector
    /// ([`RewardOn`]): id `<id>-on-state-vector` (or `-on-learning-state`), the same trial seeds,
    /// no figures, no baseline, marked as a sensitivity run. The report sets its score beside
    /// the default's.
    pub fn reward_on_variant(&self) -> Result<Self> {
        let mut spec = self.spec.clone();
        let other = match spec.reward_params.on {
            RewardOn::LearningState => RewardOn::StateVector,
            RewardOn::StateVector => RewardOn::LearningState,
        };
        spec.reward_params.on = other;
        let words = other.as_str().replace('-', " ");
        spec.id = format!("{}-on-{}", spec.id, other.as_str());
        spec.title = format!("Sensitivity: {} with rewards on the {words}", self.spec.title);
        if !spec.paper.is_empty() {
            spec.paper = format!("{} (rewards on the {words})", spec.paper);
        }
        spec.discussion = String::new();
        spec.explain.clear();
        spec.paper_learned.clear();
        spec.paper_note = String::new();
        spec.figures.clear();
        spec.baseline = false;
        spec.sensitivity = true;
        spec.seeds_from = Some(self.spec.seeds_from.clone().unwrap_or_else(|| self.spec.id.clone()));
        let base = Path::new(&self.origin).parent().filter(|p| !p.as_os_str().is_empty());
        let base = if crate::builtin::experiment(&self.spec.id).is_some() {
            None
        } else {
            base
        };
        crate::validate::compile(spec, &self.origin, base)
    }
}

/// Which file each field of a merged experiment came from, by dotted path (`learner.epsilon`).
type Origins = BTreeMap<String, String>;

/// Parses an experiment's TOML and, when it says `extends = "<id or file>"`, lays it over its
/// parent: tables merge key by key, everything else (arrays included) replaces the parent's.
/// A table that names a different `kind` than its parent's (ε from `linear` to `constant`)
/// replaces the parent's table whole, since the old kind's fields mean nothing to the new one.
/// A sensitivity run is then a few lines: `extends = "table2-approach"`, a new `id`, and the
/// changed fields. Relative paths resolve against the file that wrote them: a parent's
/// `arena`, `goals`, rows' `arena` and `rules` and its own `extends` against the parent's folder
/// ([`rebase`]), the extending file's against its own. `origins` records which
/// file each field came from, so that an error in a merged field names the file to fix.
fn with_parents(
    mut table: toml::Table,
    origin: &str,
    base: Option<&Path>,
    depth: u32,
    origins: &mut Origins,
) -> Result<toml::Table> {
    let Some(parent) = table.remove("extends") else {
        record(origins, "", &table, origin);
        return Ok(table);
    };
    let fix = "name a built-in experiment id (e.g. `table2-approach`) or an experiment file";
    let name = parent
        .as_str()
        .ok_or_else(|| Error::invalid(origin, "extends", "is not a string", fix))?
        .to_string();
    if depth >= 8 {
        return Err(Error::invalid(
            origin,
            "extends",
            "goes more than 8 files deep (a cycle?)",
            "extend an experiment that does not extend this one",
        ));
    }
    let (ptext, porigin, file) = match crate::builtin::experiment(&name) {
        Some((t, origin)) => (t.to_string(), origin, false),
        None => {
            let path = goalrl::resolve_path(base, &name, false);
            let t = goalrl_sim::input::read_config(Path::new(&path))
                .map_err(|e| Error::invalid(origin, "extends", format!("`{path}` {e}"), fix))?;
            (t, path, true)
        }
    };
    let ptable: toml::Table = toml::from_str(&ptext).map_err(|e: toml::de::Error| Error::Parse {
        message: goalrl_sim::input::toml_message(&porigin, &ptext, &e),
        origin: porigin.clone(),
    })?;
    // The parent's own relative paths (its `extends`, `arena`, `goals`, rows' `arena` and
    // `rules`) are relative to the parent's folder: resolved there, then written relative to
    // this file's folder, against which every path of the merged experiment resolves.
    let pbase = if file { Path::new(&porigin).parent() } else { base };
    let mut merged = with_parents(ptable, &porigin, pbase, depth + 1, origins)?;
    if let Some(dir) = Path::new(&name).parent().filter(|d| file && !d.as_os_str().is_empty()) {
        rebase(&mut merged, dir);
    }
    merge(&mut merged, table, "", origin, origins);
    Ok(merged)
}

/// Writes the relative paths of an experiment table (`arena`, `goals`, and each row's `arena`
/// and `rules`; built-in names are not paths) as relative to the folder that holds `dir`.
fn rebase(table: &mut toml::Table, dir: &Path) {
    use goalrl::builtin::Kind;
    let fix = |t: &mut toml::Table, key: &str, kind: Kind| {
        if let Some(toml::Value::String(v)) = t.get_mut(key) {
            if !crate::builtin::is(kind, v) && Path::new(v.as_str()).is_relative() {
                *v = dir.join(v.as_str()).display().to_string();
            }
        }
    };
    fix(table, "arena", Kind::Arena);
    fix(table, "goals", Kind::Catalog);
    if let Some(toml::Value::Array(rows)) = table.get_mut("row") {
        for row in rows.iter_mut().filter_map(toml::Value::as_table_mut) {
            fix(row, "arena", Kind::Arena);
            fix(row, "rules", Kind::Rules);
        }
    }
}

/// `a.b` under `prefix`.
fn dotted(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// Records `file` as the origin of every field of `table` (and of its sub-tables) under
/// `prefix`.
fn record(origins: &mut Origins, prefix: &str, table: &toml::Table, file: &str) {
    for (k, v) in table {
        let path = dotted(prefix, k);
        if let toml::Value::Table(t) = v {
            record(origins, &path, t, file);
        }
        origins.insert(path, file.to_string());
    }
}

/// Lays `over` (from `file`) over `into`, key by key; see [`with_parents`].
fn merge(into: &mut toml::Table, over: toml::Table, prefix: &str, file: &str, origins: &mut Origins) {
    for (k, v) in over {
        let path = dotted(prefix, &k);
        match (into.get_mut(&k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) if same_kind(a, &b) => {
                origins.insert(path.clone(), file.to_string());
                merge(a, b, &path, file, origins)
            }
            (_, v) => {
                origins.retain(|p, _| !p.starts_with(&format!("{path}.")));
                if let toml::Value::Table(t) = &v {
                    record(origins, &path, t, file);
                }
                origins.insert(path, file.to_string());
                into.insert(k, v);
            }
        }
    }
}

/// Whether two tables may merge: unless both name a `kind` (a tagged enum such as ε's schedule)
/// and the kinds differ.
fn same_kind(a: &toml::Table, b: &toml::Table) -> bool {
    match (a.get("kind"), b.get("kind")) {
        (Some(x), Some(y)) => x == y,
        _ => true,
    }
}

/// A parse error of a merged experiment, with the file each field it names came from when that
/// is not the file being loaded (a field inherited through `extends`).
fn with_field_origin(message: &str, origin: &str, origins: &Origins) -> String {
    let mut notes: Vec<String> = Vec::new();
    for name in message.split('`').skip(1).step_by(2) {
        for (path, file) in origins {
            let last = path.rsplit('.').next().unwrap_or(path);
            let note = format!("`{path}` comes from {file}");
            if last == name && file != origin && !notes.contains(&note) {
                notes.push(note);
            }
        }
    }
    if notes.is_empty() {
        message.to_string()
    } else {
        format!("{message} ({})", notes.join("; "))
    }
}
