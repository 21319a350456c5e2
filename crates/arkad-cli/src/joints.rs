//! Joint vectors in JSON, the one place that reads them: a list in configuration order, or
//! an object keyed by joint name (issue 17, "Inputs the way ROS hands them over": a ROS
//! `JointState` is a list of names beside a list of values, easily zipped into an object).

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

/// `--names`: the JSON outputs key their joint arrays by joint name.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct JointNames {
    /// Key the joint arrays of the JSON output by joint name ({"joint": value, …}) instead of
    /// listing them in configuration order.
    #[arg(long)]
    pub names: bool,
}

/// With `--names`: replaces every joint array of `value` under one of `keys` (at any depth,
/// also inside lists of objects) by an object keyed by joint name. An array that is not one
/// number per configuration joint is left as it is.
pub fn key_by_name(model: &Model, value: &mut Value, keys: &[&str]) {
    match value {
        Value::Object(map) => {
            for (k, v) in map.iter_mut() {
                let is_joint_array = matches!(&*v, Value::Array(a)
                    if a.len() == model.nq() && a.iter().all(Value::is_number));
                if keys.contains(&k.as_str()) && is_joint_array {
                    if let Value::Array(a) = std::mem::take(v) {
                        *v = Value::Object(
                            model
                                .dof_names()
                                .into_iter()
                                .map(str::to_string)
                                .zip(a)
                                .collect(),
                        );
                    }
                } else {
                    key_by_name(model, v, keys);
                }
            }
        }
        Value::Array(items) => {
            for item in items {
                key_by_name(model, item, keys);
            }
        }
        _ => {}
    }
}
