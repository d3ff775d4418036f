//! Writing figures as JSON (`--json FILE` on every command that prints figures).

use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};

/// Writes `value` as pretty JSON to `path`, atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::BadData { path: path.to_owned(), message: format!("cannot encode JSON: {e}") })?;
    super::write_atomic(path, format!("{text}\n").as_bytes())
}
