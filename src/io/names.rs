//! Names that become file or directory names (run names, robot names in cache files): one plain
//! path component, so that no name can write outside the directory it is meant for.

use crate::error::{Error, Result};

/// What a usable name looks like, for error messages.
pub const VALID_NAME: &str =
    "a plain file name: not empty, at most 200 bytes, not starting with '.', without '/', '\\' or control characters";

/// Whether `name` is one plain path component (see [`VALID_NAME`]).
pub fn is_plain_file_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 200
        && !name.starts_with('.')
        && !name.chars().any(|c| matches!(c, '/' | '\\') || c.is_control())
}

/// Checks that `name` is one plain path component; `what` names it in the error
/// ("run name", "robot name").
pub fn check_file_name(what: &str, name: &str) -> Result<()> {
    if !is_plain_file_name(name) {
        return Err(Error::InvalidValue {
            what: what.to_owned(),
            value: format!("{name:?}"),
            valid: VALID_NAME.into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_components_pass() {
        for ok in ["panda-reach-a3", "run_1", "arm v2", "ü", "lr:3e-4"] {
            check_file_name("run name", ok).unwrap();
        }
        for bad in ["", ".", "..", "../../x", "/tmp/x", "a/b", "a\\b", ".hidden", "a\nb", &"x".repeat(201)] {
            assert!(check_file_name("run name", bad).is_err(), "{bad:?} accepted");
        }
    }
}
