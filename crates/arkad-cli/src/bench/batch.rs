//! The batched entries of `arkad bench` and of the report's timing section (`fk_batch`,
//! `jacobian_batch`, `rnea_batch`, `crba_batch`, `aba_batch`): ns per configuration of
//! `arkad::batch` on the machine's best instruction set, over the same pools as the single
//! calls, in groups of [`GROUP`] configurations per call (the figure is the median loop's time
//! divided by the configurations it computed).

use std::hint::black_box;

use arkad::batch::{self, BatchData};
use arkad::dynamics::DynamicsOptions;
use arkad::kinematics::ReferenceFrame;
use arkad::Model;

/// Configurations per batched call.
pub const GROUP: usize = 100;

const OK: &str = "pool states are valid";

/// The pool's rows joined in groups of [`GROUP`] (the last group may be shorter).
fn groups(rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    rows.chunks(GROUP).map(|c| c.concat()).collect()
}

/// The four `N × nq` blocks of a group: q, qd, qdd, tau.
fn parts(x: &[f64]) -> [&[f64]; 4] {
    let n = x.len() / 4;
    [&x[..n], &x[n..2 * n], &x[2 * n..3 * n], &x[3 * n..]]
}

/// Median ns per configuration of `f` over the groups.
fn time(iters: usize, reps: usize, groups: &[Vec<f64>], f: impl FnMut(&Vec<f64>)) -> f64 {
    let calls = (iters / GROUP).max(1);
    super::median_ns(100, calls, reps, groups, f) / GROUP as f64
}

/// The batched timings of `model`: `pool` holds configurations, `states` the dynamics pool's
/// `[q; qd; qdd; tau]` rows (empty for a model without dynamics).
pub fn measure(
    model: &Model,
    pool: &[Vec<f64>],
    states: &[Vec<f64>],
    iters: usize,
    reps: usize,
) -> Vec<(&'static str, &'static str, f64)> {
    // Whole groups only, so that every call computes GROUP configurations.
    let whole = |rows: &[Vec<f64>]| rows.len() / GROUP * GROUP;
    let pool = &pool[..whole(pool).max(pool.len().min(GROUP))];
    let nq = model.nq();
    let mut b = BatchData::new(model);
    b.reserve_all();
    let qs = groups(pool);
    let mut out = vec![0.0; GROUP * 16.max(6 * nq).max(nq * nq)];
    let mut results = Vec::new();
    let fk = time(iters, reps, &qs, |q| {
        let o = &mut out[..q.len() / nq.max(1) * 16];
        batch::fk(model, &mut b, q, o).expect(OK);
        black_box(o);
    });
    results.push((
        "fk_batch",
        "end-effector pose, batched (per configuration)",
        fk,
    ));
    let jac = time(iters, reps, &qs, |q| {
        let o = &mut out[..q.len() * 6];
        batch::jacobian(model, &mut b, q, ReferenceFrame::LocalWorldAligned, o).expect(OK);
        black_box(o);
    });
    results.push((
        "jacobian_batch",
        "end-effector Jacobian, world-aligned, FK included, batched (per configuration)",
        jac,
    ));
    if states.is_empty() {
        return results;
    }
    let states = &states[..whole(states).max(states.len().min(GROUP))];
    // Each group as four N × nq blocks: q, qd, qdd, tau.
    let split: Vec<Vec<f64>> = states
        .chunks(GROUP)
        .map(|c| {
            (0..4)
                .flat_map(|part| {
                    c.iter()
                        .flat_map(move |x| x[part * nq..(part + 1) * nq].iter().copied())
                })
                .collect()
        })
        .collect();
    let r = DynamicsOptions::RIGID;
    let rnea = time(iters, reps, &split, |x| {
        let [q, qd, qdd, _] = parts(x);
        let o = &mut out[..q.len()];
        batch::rnea(model, &mut b, [q, qd, qdd], &r, o).expect(OK);
        black_box(o);
    });
    results.push((
        "rnea_batch",
        "inverse dynamics, batched (per configuration)",
        rnea,
    ));
    let crba = time(iters, reps, &split, |x| {
        let q = parts(x)[0];
        let o = &mut out[..q.len() * nq];
        batch::crba(model, &mut b, q, &r, o).expect(OK);
        black_box(o);
    });
    results.push((
        "crba_batch",
        "joint-space inertia M, batched (per configuration)",
        crba,
    ));
    let aba = time(iters, reps, &split, |x| {
        let [q, qd, _, tau] = parts(x);
        let o = &mut out[..q.len()];
        batch::aba(model, &mut b, [q, qd, tau], &r, o).expect(OK);
        black_box(o);
    });
    results.push((
        "aba_batch",
        "forward dynamics, articulated bodies, batched (per configuration)",
        aba,
    ));
    results
}
