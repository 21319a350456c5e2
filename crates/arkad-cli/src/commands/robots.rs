//! `arkad robots`: the built-in robots.

use arkad::model::robots::{builtin, BUILTINS};
use serde_json::json;

use crate::output::print_json;
use crate::CliResult;

/// Options of `arkad robots`.
#[derive(clap::Args)]
pub struct Args {
    /// Machine-readable output.
    #[arg(long)]
    json: bool,
}

/// Lists the built-ins with their joint count and end effector.
pub fn run(args: Args) -> CliResult {
    let mut rows = Vec::new();
    for b in BUILTINS {
        let m = builtin(b.name)?;
        let ee = &m.frames()[m.ee_frame()].name;
        rows.push((b.name, m.nq(), ee.clone(), b.description));
    }
    if args.json {
        let list: Vec<_> = rows
            .iter()
            .map(|(n, nq, ee, d)| json!({"name": n, "nq": nq, "ee": ee, "description": d}))
            .collect();
        return print_json(&json!({ "robots": list }));
    }
    outln!(
        "{:<10} {:>2}  {:<16} description",
        "name", "n", "end effector"
    )?;
    for (n, nq, ee, d) in rows {
        outln!("{n:<10} {nq:>2}  {ee:<16} {d}")?;
    }
    Ok(())
}
