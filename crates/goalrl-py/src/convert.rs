//! Python values into the core library's serde types and back, with no JSON text in between.
//!
//! A dict given for a state space, an action set, a motor model, reward or SART parameters is
//! read by [`pythonize`] straight into the core's own type (`StateSpace`, `ActionSet`, …), so a
//! Python dict means exactly what the same table in a TOML file means, and results come back as
//! dicts and lists. A serde error becomes a `goalrl.ConfigError` that names the argument and is
//! worded as the TOML files' errors are ([`goalrl_sim::input::value_message`]: an unknown field
//! gives the closest known one and the full list).
//!
//! Experiment and sweep dicts are the exception: they become TOML text ([`toml_text`]), because
//! the experiment loader reads text (its messages quote lines, its fingerprints hash the text)
//! and a sweep's workers receive the same text the driver compiled.

use pyo3::prelude::*;
use pyo3::types::PyString;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::errors::{config, OrPy};

/// `obj` (a dict, list, number, …) as a `T`; errors name `what` (the argument).
pub fn from_py<T: DeserializeOwned>(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<T> {
    pythonize::depythonize(obj).map_err(|e| {
        let msg = e.to_string();
        // pythonize reads None as serde's unit ("invalid type: unit value"); no field of the
        // core's types takes it.
        if msg.contains("unit value") {
            config(format!(
                "{what}: has a None value where a number, text, list or dict belongs; fix: leave the key out for its default"
            ))
        } else {
            config(format!("{what}: {}", goalrl_sim::input::value_message(&msg)))
        }
    })
}

/// `value` as Python dicts, lists and numbers.
pub fn to_py<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, value).map_err(|e| config(format!("cannot return the value to Python: {e}")))
}

/// A built-in's name (`str`, made by `preset`) or a dict of the type's fields.
pub fn preset_or<T: DeserializeOwned>(
    what: &str,
    obj: &Bound<'_, PyAny>,
    preset: fn(&str) -> goalrl::Result<T>,
) -> PyResult<T> {
    match obj.cast::<PyString>() {
        Ok(s) => preset(&s.to_cow()?).py(),
        Err(_) => from_py(what, obj),
    }
}

/// A dict from Python (the fields of an experiment or sweep file) as TOML text, for `origin`'s
/// messages.
pub fn toml_text(origin: &str, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    let v: toml::Table = pythonize::depythonize(obj).map_err(|e| {
        let msg = e.to_string();
        if msg.contains("unit value") {
            config(format!(
                "{origin}: has a None value, and a TOML file has no null; fix: leave such keys out"
            ))
        } else {
            config(format!(
                "{origin}: cannot be written as a TOML file: {}",
                goalrl_sim::input::value_message(&msg)
            ))
        }
    })?;
    toml::to_string(&v).map_err(|e| config(format!("{origin}: cannot be written as a TOML file: {e}")))
}
