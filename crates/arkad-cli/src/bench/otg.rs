//! `arkad bench --otg-problems FILE`: the time-optimal generator timed on exactly the problems
//! Ruckig's peer harness times (`tests/data/peers/README.md`, the Ruckig section), so that both
//! figures come from the same problems in the same run.
//!
//! A problem file has one problem a line; for each joint the nine numbers
//! `p0 v0 a0 pT vT aT vmax amax jmax`, joint after joint (any joint count, the same on every
//! line). The figure is the one the peer harness prints: every problem solved once per loop,
//! `reps` loops after one untimed pass, the median loop's mean ns per `calculate`.

use std::path::Path;
use std::time::Instant;

use arkad::trajectory::otg::{KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory};

/// Numbers per joint on a problem line.
const PER_JOINT: usize = 9;

/// The timing of one problem file.
#[derive(Clone, Debug)]
pub struct FileTiming {
    /// The file as given.
    pub file: String,
    /// Problems in it.
    pub problems: usize,
    /// Joints per problem.
    pub dofs: usize,
    /// Median over the loops of the mean ns per `calculate`.
    pub ns_per_call: f64,
}

/// One problem line as an [`OtgInput`]; errors name the element (1-based).
fn parse_line(text: &str) -> Result<OtgInput, String> {
    let mut xs = Vec::with_capacity(7 * PER_JOINT);
    for (i, w) in text.split_whitespace().enumerate() {
        let x: f64 = w
            .parse()
            .map_err(|_| format!("number {}: '{w}' is not a number", i + 1))?;
        xs.push(x);
    }
    if xs.is_empty() || xs.len() % PER_JOINT != 0 {
        return Err(format!(
            "{} numbers, expected a positive multiple of {PER_JOINT} (p0 v0 a0 pT vT aT vmax \
             amax jmax per joint)",
            xs.len()
        ));
    }
    let mut inp = OtgInput::default();
    let (cur, tgt) = (&mut inp.current, &mut inp.target);
    for d in xs.chunks_exact(PER_JOINT) {
        push_state(cur, d[0], d[1], d[2]);
        push_state(tgt, d[3], d[4], d[5]);
        inp.max_velocity.push(d[6]);
        inp.max_acceleration.push(d[7]);
        inp.max_jerk.push(d[8]);
    }
    inp.validate().map_err(|e| e.to_string())?;
    Ok(inp)
}

fn push_state(s: &mut KinematicState, p: f64, v: f64, a: f64) {
    s.position.push(p);
    s.velocity.push(v);
    s.acceleration.push(a);
}

/// Reads a problem file; errors name `file:line`.
pub fn load(path: &Path) -> Result<Vec<OtgInput>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out: Vec<OtgInput> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let at = || format!("{}:{}", path.display(), i + 1);
        let inp = parse_line(line).map_err(|e| format!("{}: {e}", at()))?;
        if let Some(first) = out.first() {
            if first.dofs() != inp.dofs() {
                return Err(format!(
                    "{}: {} joints, the earlier lines have {}",
                    at(),
                    inp.dofs(),
                    first.dofs()
                ));
            }
        }
        out.push(inp);
    }
    if out.is_empty() {
        return Err(format!("{}: no problem in the file", path.display()));
    }
    Ok(out)
}

/// Times `calculate` on every problem of `path`: one untimed pass (which also checks that
/// every problem is solved), then `reps` timed passes; the median pass's mean.
pub fn time_file(path: &Path, reps: usize) -> Result<FileTiming, String> {
    let problems = load(path)?;
    let n = problems[0].dofs();
    let mut otg = Otg::new(n);
    let mut traj = OtgTrajectory::new(n);
    for (i, inp) in problems.iter().enumerate() {
        match otg.calculate(inp, &mut traj) {
            Ok(OtgStatus::Solved) => {}
            Ok(OtgStatus::Failed { joint }) => {
                return Err(format!(
                    "{}: problem {}: joint {}: no profile found",
                    path.display(),
                    i + 1,
                    joint + 1
                ))
            }
            Err(e) => return Err(format!("{}: problem {}: {e}", path.display(), i + 1)),
        }
    }
    let mut loops: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let start = Instant::now();
            for inp in &problems {
                // Every problem was solved above: the result is only kept alive here.
                let _ = std::hint::black_box(otg.calculate(std::hint::black_box(inp), &mut traj));
            }
            start.elapsed().as_nanos() as f64 / problems.len() as f64
        })
        .collect();
    loops.sort_by(f64::total_cmp);
    Ok(FileTiming {
        file: path.display().to_string(),
        problems: problems.len(),
        dofs: n,
        ns_per_call: loops[loops.len() / 2],
    })
}
