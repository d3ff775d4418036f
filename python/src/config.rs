//! A training config from Python: an optional TOML file (or a shipped config's name) and keyword
//! keys by their dotted paths (`robot="panda"`, `{"env.reward.velocity": 0.0}`), read and
//! checked exactly as `reachrl train --config FILE --set KEY=VALUE` reads them.

use std::path::{Path, PathBuf};

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use reachrl::config::overrides::Assignment;
use reachrl::config::TrainConfig;

use crate::arrays::to_py;

/// A Python value as a TOML value.
fn to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    Ok(if v.is_instance_of::<PyBool>() {
        toml::Value::Boolean(v.extract()?)
    } else if v.is_instance_of::<PyInt>() {
        toml::Value::Integer(v.extract()?)
    } else if v.is_instance_of::<PyFloat>() {
        toml::Value::Float(v.extract()?)
    } else if v.is_instance_of::<PyString>() {
        toml::Value::String(v.extract()?)
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        toml::Value::Array(items.iter().map(|x| to_toml(key, x)).collect::<PyResult<_>>()?)
    } else if let Ok(d) = v.downcast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            t.insert(k.extract()?, to_toml(key, &x)?);
        }
        toml::Value::Table(t)
    } else if let Ok(f) = v.call_method0("item") {
        // numpy scalars
        return to_toml(key, &f);
    } else {
        return Err(PyTypeError::new_err(format!(
            "config key '{key}': {} is not a bool, number, string, list or dict",
            v.get_type().name()?
        )));
    })
}

/// The config `file` names (none: an empty one) with `keys` set, checked; named `python` where
/// neither names it.
pub fn read(file: Option<PathBuf>, keys: Option<&Bound<'_, PyDict>>) -> PyResult<TrainConfig> {
    let mut set = Vec::new();
    if let Some(keys) = keys {
        for (k, v) in keys.iter() {
            let key: String = k.extract()?;
            set.push(Assignment::new(key.clone(), to_toml(&key, &v)?));
        }
    }
    match &file {
        Some(path) => TrainConfig::load_with(path, None, &set).map_err(to_py),
        None => {
            let shown = Path::new("<python keys>");
            let text = reachrl::config::overrides::apply_to_text("", &set, shown).map_err(to_py)?;
            let mut cfg = TrainConfig::parse(&text, shown).map_err(to_py)?;
            if cfg.name.is_empty() {
                cfg.name = "python".into();
            }
            Ok(cfg)
        }
    }
}
