//! Joint vectors in JSON, the one place that reads them: a list in configuration order, or
//! an object keyed by joint name (issue 17, "Inputs the way ROS hands them over": a ROS
//! `JointState` is a list of names beside a list of values, easily zipped into an object).

use std::path::Path;

use arkad::io::{JointHeadings, Table};
use arkad::Model;
use serde_json::Value;

/// Reads the joint vector `key` of a JSON request for `model`: a list of `nq` numbers, or an
/// object `{"joint name": value, …}` naming every configuration joint exactly once. Unknown
/// and missing names are an error naming them.
pub fn joint_vector(model: &Model, key: &str, value: &Value) -> Result<Vec<f64>, String> {
    let n = model.nq();
    match value {
        Value::Array(list) => {
            let values: Option<Vec<f64>> = list.iter().map(Value::as_f64).collect();
            let values = values.ok_or_else(|| shape_error(key))?;
            if values.len() != n {
                return Err(format!(
                    "\"{key}\": expected {n} values, got {}",
                    values.len()
                ));
            }
            Ok(values)
        }
        Value::Object(map) => {
            let names = model.dof_names();
            let unknown: Vec<&str> = map
                .keys()
                .map(String::as_str)
                .filter(|k| !names.contains(k))
                .collect();
            if !unknown.is_empty() {
                return Err(format!(
                    "\"{key}\": unknown joint name{} {} (the joints are {})",
                    if unknown.len() == 1 { "" } else { "s" },
                    quoted(&unknown),
                    quoted(&names)
                ));
            }
            let missing: Vec<&str> = names
                .iter()
                .copied()
                .filter(|n| !map.contains_key(*n))
                .collect();
            if !missing.is_empty() {
                return Err(format!(
                    "\"{key}\": missing joint name{} {}",
                    if missing.len() == 1 { "" } else { "s" },
                    quoted(&missing)
                ));
            }
            names
                .iter()
                .map(|name| {
                    map[*name].as_f64().ok_or_else(|| {
                        format!("\"{key}\": the value of \"{name}\" must be a number")
                    })
                })
                .collect()
        }
        _ => Err(shape_error(key)),
    }
}

fn shape_error(key: &str) -> String {
    format!("\"{key}\" must be a list of numbers or an object of numbers keyed by joint name")
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `--names`: the JSON outputs key their joint arrays by joint name, and the CSV files head
/// their joint columns `q:NAME`, `qd:NAME`, … instead of `q1`, `qd1`, ….
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct JointNames {
    /// Key the joint arrays of the JSON output by joint name ({"joint": value, …}) instead of
    /// listing them in configuration order, and head the joint columns of CSV files by name
    /// (q:NAME, qd:NAME, …) instead of number (q1, qd1, …).
    #[arg(long)]
    pub names: bool,
}

impl JointNames {
    /// The headings of the CSV joint columns for the joints `names` (configuration order,
    /// as `Model::dof_names`): by name with `--names`, by number without.
    pub fn headings<'a>(&self, names: &'a [&'a str]) -> JointHeadings<'a> {
        if self.names {
            JointHeadings::Named(names)
        } else {
            JointHeadings::Numbered(names.len())
        }
    }

    /// With `--names`, [`key_by_name`]; without, `value` as it is.
    pub fn apply(&self, model: &Model, value: &mut Value, keys: &[&str]) {
        if self.names {
            key_by_name(model, value, keys);
        }
    }
}

/// Reads a CSV file whose joint columns are headed `q1…qn` or `q:NAME` (any order) for the
/// joints `names` (configuration order); the named ones come back under their numbered
/// heading ([`Table::with_joint_names`]). The one reader of joint tables on the command line.
pub fn read_joint_table(path: &Path, names: &[&str]) -> arkad::Result<Table> {
    Table::read_file(path)?.with_joint_names(names)
}

/// [`read_joint_table`] of `text`, named `source` in errors.
pub fn joint_table_from_text(text: &str, source: &str, names: &[&str]) -> arkad::Result<Table> {
    Table::from_text(text, source)?.with_joint_names(names)
}

/// With `--names`: replaces every joint array of `value` under one of `keys` (at any depth,
/// also inside lists of objects) by an object keyed by joint name. An array that is not one
/// number per configuration joint is left as it is.
pub fn key_by_name(model: &Model, value: &mut Value, keys: &[&str]) {
    key_by_names(&model.dof_names(), value, keys);
}

/// [`key_by_name`] for the joints `names` (configuration order).
pub fn key_by_names(names: &[&str], value: &mut Value, keys: &[&str]) {
    match value {
        Value::Object(map) => {
            for (k, v) in map.iter_mut() {
                let is_joint_array = matches!(&*v, Value::Array(a)
                    if a.len() == names.len() && a.iter().all(Value::is_number));
                if keys.contains(&k.as_str()) && is_joint_array {
                    if let Value::Array(a) = std::mem::take(v) {
                        *v = Value::Object(names.iter().map(|n| n.to_string()).zip(a).collect());
                    }
                } else {
                    key_by_names(names, v, keys);
                }
            }
        }
        Value::Array(items) => {
            for item in items {
                key_by_names(names, item, keys);
            }
        }
        _ => {}
    }
}
