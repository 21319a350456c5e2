//! Built-in robots.

use super::Model;
use crate::error::{Error, Result};

/// A built-in robot by name.
pub fn builtin(name: &str) -> Result<Model> {
    Err(Error::UnknownName { kind: "robot", name: name.to_string(), candidates: vec![] })
}
