//! The identification entries of `arkad bench` and of the report's timing section:
//! `regressor`, the single [`Regressor::compute`] (ns per sample), and `regressor_batch`,
//! [`batch::regressor`] on the machine's best instruction set in groups of [`GROUP`] samples
//! (ns per sample: the median loop's time divided by the samples it computed). Both with the
//! drive columns ([`DynamicsOptions::FULL`]), over the dynamics pool's states.

use std::hint::black_box;

use arkad::batch::{self, BatchData};
use arkad::dynamics::DynamicsOptions;
use arkad::identification::Regressor;
use arkad::Model;

/// Samples per batched call (as a log is stacked, `identification::Observations::build`).
pub const GROUP: usize = 64;

const OK: &str = "pool states are valid";

/// The two regressor timings of `model` over `states` (`[q; qd; qdd; tau]` rows). A regressor
/// costs some ten RNEA calls, so the loops run a tenth of `iters` samples.
pub fn measure(
    model: &Model,
    states: &[Vec<f64>],
    iters: usize,
    reps: usize,
) -> Vec<(&'static str, &'static str, f64)> {
    let nq = model.nq();
    let o = DynamicsOptions::FULL;
    let mut reg = Regressor::new(model, o).expect(OK);
    let iters = (iters / 10).max(1);
    let single = super::median_ns(10, iters, reps, states, |x| {
        let y = reg
            .compute(model, &x[..nq], &x[nq..2 * nq], &x[2 * nq..3 * nq])
            .expect(OK);
        black_box(y);
    });
    // Each group as three GROUP × nq blocks: q, qd, qdd.
    let groups: Vec<Vec<f64>> = states
        .chunks_exact(GROUP)
        .map(|c| {
            (0..3)
                .flat_map(|part| {
                    c.iter()
                        .flat_map(move |x| x[part * nq..(part + 1) * nq].iter().copied())
                })
                .collect()
        })
        .collect();
    let mut results = vec![(
        "regressor",
        "identification regressor Y(q, qd, qdd) with drive columns (per sample)",
        single,
    )];
    if groups.is_empty() {
        return results;
    }
    let mut b = BatchData::new(model);
    let mut out = vec![0.0; GROUP * nq * reg.n_params()];
    let calls = (iters / GROUP).max(1);
    let per_call = super::median_ns(1, calls, reps, &groups, |x| {
        let n = x.len() / 3;
        let (q, qd, qdd) = (&x[..n], &x[n..2 * n], &x[2 * n..]);
        batch::regressor(model, &mut b, [q, qd, qdd], &o, &mut out).expect(OK);
        black_box(&out);
    });
    results.push((
        "regressor_batch",
        "identification regressor with drive columns, batched (per sample)",
        per_call / GROUP as f64,
    ));
    results
}
