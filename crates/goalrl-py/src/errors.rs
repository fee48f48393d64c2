//! The library's errors as Python exceptions.
//!
//! The classes live in Python (`goalrl/errors.py`), so that each can derive from both
//! `goalrl.GoalrlError` and the built-in exception a Python user expects (`ValueError` for bad
//! configuration, `OSError` for files): `except ValueError` and `except goalrl.ConfigError` both
//! catch a bad argument. The message is the library's own (file, field and fix).

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyType;

/// Raises the Python exception class `name` of `goalrl.errors` with `msg`.
pub fn raise(name: &str, msg: impl Into<String>) -> PyErr {
    let msg = msg.into();
    Python::attach(|py| {
        match py
            .import("goalrl.errors")
            .and_then(|m| m.getattr(name))
            .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from))
        {
            Ok(cls) => PyErr::from_type(cls, msg),
            // The package is always imported through goalrl/__init__.py; should the module be
            // missing anyway, keep the message.
            Err(_) => PyRuntimeError::new_err(msg),
        }
    })
}

/// `goalrl.ConfigError`: a bad argument, file content or field.
pub fn config(msg: impl Into<String>) -> PyErr {
    raise("ConfigError", msg)
}

/// The library's error as the matching Python exception; a parameter is named as Python passes
/// it (`steps=10: …`, where the command line says `--steps 10: …`).
pub fn from_lib(e: goalrl::Error) -> PyErr {
    let name = match &e {
        goalrl::Error::Io { .. } => "FileError",
        goalrl::Error::Sim(goalrl_sim::SimError::Io { .. }) => "FileError",
        _ => "ConfigError",
    };
    raise(name, e.worded(|name, value| format!("{name}={}", value.unwrap_or(""))))
}

/// A simulator error as the matching Python exception.
pub fn from_sim(e: goalrl_sim::SimError) -> PyErr {
    from_lib(goalrl::Error::Sim(e))
}

/// Extension: `?` on the library's results inside `#[pyfunction]`s.
pub trait OrPy<T> {
    /// The library's error as a Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> OrPy<T> for goalrl::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(from_lib)
    }
}

impl<T> OrPy<T> for Result<T, goalrl_sim::SimError> {
    fn py(self) -> PyResult<T> {
        self.map_err(from_sim)
    }
}
