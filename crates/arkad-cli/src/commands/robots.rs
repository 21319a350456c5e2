//! `arkad robots`: the built-in robots.

use arkad::model::robots::{builtin, BUILTINS};
use serde_json::json;

use crate::args::OutputFormat;
use crate::output::print_json;
use crate::CliResult;

/// Options of `arkad robots`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    output: OutputFormat,
}

/// Lists the built-ins with their kind (serial, stewart, delta), joint or actuator count and
/// end effector.
pub fn run(args: Args) -> CliResult {
    let mut rows = Vec::new();
    for b in BUILTINS {
        let m = builtin(b.name)?;
        let ee = &m.frames()[m.ee_frame()].name;
        rows.push((b.name, m.nq(), ee.clone(), b.description, "serial"));
    }
    // Parallel robots are models of their own (arkad::parallel); n counts their actuators.
    for b in arkad::parallel::robots::PARALLEL_BUILTINS {
        rows.push((
            b.name,
            b.kind.actuators(),
            "platform".to_string(),
            b.description,
            b.kind.name(),
        ));
    }
    if args.output.json {
        let list: Vec<_> = rows
            .iter()
            .map(|(n, nq, ee, d, k)| {
                json!({"name": n, "kind": k, "nq": nq, "ee": ee, "description": d})
            })
            .collect();
        return print_json(&json!({ "robots": list }));
    }
    outln!(
        "{:<12} {:<8} {:>2}  {:<16} description",
        "name",
        "kind",
        "n",
        "end effector"
    )?;
    for (n, nq, ee, d, k) in rows {
        outln!("{n:<12} {k:<8} {nq:>2}  {ee:<16} {d}")?;
    }
    Ok(())
}
