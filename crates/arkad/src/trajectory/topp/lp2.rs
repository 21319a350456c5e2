//! The two-variable linear programs of TOPP-RA, solved exactly.
//!
//! At grid point `i` the state is `x = ṡ²` and the control `u = s̈`; every constraint is a
//! half-plane `a·u + b·x ≤ g` ([`HalfPlane`]). TOPP-RA needs two kinds of problem (Pham &
//! Pham 2018, §IV): the range of `x` over the polygon (the one-step set, both ends), and the
//! largest `u` for a given `x` (the greedy forward step).
//!
//! The range of `x` is the projection of the polygon onto the `x` axis, computed here by
//! eliminating `u` (Fourier–Motzkin): a half-plane with `a = 0` bounds `x` directly; each pair
//! of a lower bound on `u` (row `l`, `a_l < 0`) and an upper bound (row `r`, `a_r > 0`) gives,
//! after adding `a_r`·(row `l`) and `−a_l`·(row `r`), both positive multiples,
//!
//! ```text
//! (a_r·b_l − a_l·b_r)·x ≤ a_r·g_l − a_l·g_r                                   (E1)
//! ```
//!
//! and the polygon's projection is exactly the set of `x` satisfying every (E1) and every
//! `a = 0` row. No division by a small `a` occurs, so a nearly vertical edge costs no accuracy.
//! With `m` rows this is `O(m²)` multiply-adds — a few hundred for a 7-joint robot, cheaper
//! than Seidel's randomised algorithm's bookkeeping at this size, and without its
//! randomness: the answer is the exact vertex `x`, up to rounding.

/// The half-plane `a·u + b·x ≤ g` in the plane of `(u, x) = (s̈, ṡ²)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    /// Coefficient of `u = s̈`.
    pub a: f64,
    /// Coefficient of `x = ṡ²`.
    pub b: f64,
    /// Right-hand side.
    pub g: f64,
}

/// Slack allowed, relative to the magnitude of the terms compared, before a constraint
/// counts as violated: rounding in the (E1) products, not a modelling tolerance.
const ROUNDING: f64 = 1e-12;

/// The interval of `x` over the polygon `rows ∩ {x_lo ≤ x ≤ x_hi}`, or `None` when it is
/// empty. Eq. (E1) of the module docs, over every pair of rows.
pub fn x_range(rows: &[HalfPlane], x_lo: f64, x_hi: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (x_lo, x_hi);
    for (k, r) in rows.iter().enumerate() {
        if r.a == 0.0 {
            bound_x(r.b, r.g, r.g.abs(), &mut lo, &mut hi)?;
            continue;
        }
        // Pair every row with each later row of the opposite sign of `a`.
        for l in &rows[k + 1..] {
            if l.a == 0.0 || (l.a > 0.0) == (r.a > 0.0) {
                continue;
            }
            let (up, low) = if r.a > 0.0 { (r, l) } else { (l, r) };
            let coef = up.a * low.b - low.a * up.b;
            let p1 = up.a * low.g;
            let p2 = low.a * up.g;
            bound_x(coef, p1 - p2, p1.abs() + p2.abs(), &mut lo, &mut hi)?;
        }
    }
    if lo > hi {
        if lo - hi <= ROUNDING * lo.abs().max(hi.abs()).max(1.0) {
            lo = hi;
        } else {
            return None;
        }
    }
    Some((lo, hi))
}

/// Narrows `[lo, hi]` by `coef·x ≤ rhs` (`scale`: magnitude of the terms of `rhs`); `None`
/// when a constant row (`coef = 0`) is violated beyond rounding.
#[inline]
fn bound_x(coef: f64, rhs: f64, scale: f64, lo: &mut f64, hi: &mut f64) -> Option<()> {
    if coef > 0.0 {
        *hi = hi.min(rhs / coef);
    } else if coef < 0.0 {
        *lo = lo.max(rhs / coef);
    } else if rhs < -ROUNDING * scale {
        return None;
    }
    Some(())
}

/// The interval of `u` allowed by `rows` at a given `x`: `(u_lo, u_hi)`, possibly empty
/// (`u_lo > u_hi`) — the caller decides what rounding it forgives. `None` when a row that does
/// not involve `u` is violated beyond rounding.
pub fn u_range(rows: &[HalfPlane], x: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for r in rows {
        let rhs = r.g - r.b * x;
        if r.a > 0.0 {
            hi = hi.min(rhs / r.a);
        } else if r.a < 0.0 {
            lo = lo.max(rhs / r.a);
        } else if rhs < -ROUNDING * (r.g.abs() + (r.b * x).abs()) {
            return None;
        }
    }
    Some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hp(a: f64, b: f64, g: f64) -> HalfPlane {
        HalfPlane { a, b, g }
    }

    /// Brute force: the x range by scanning the polygon's vertices (every pair of lines).
    fn brute(rows: &[HalfPlane], x_lo: f64, x_hi: f64) -> Option<(f64, f64)> {
        let mut all = rows.to_vec();
        all.push(hp(0.0, -1.0, -x_lo));
        all.push(hp(0.0, 1.0, x_hi));
        let inside = |u: f64, x: f64| all.iter().all(|r| r.a * u + r.b * x <= r.g + 1e-9);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (i, p) in all.iter().enumerate() {
            for q in &all[i + 1..] {
                let det = p.a * q.b - p.b * q.a;
                if det.abs() < 1e-14 {
                    continue;
                }
                let u = (p.g * q.b - p.b * q.g) / det;
                let x = (p.a * q.g - p.g * q.a) / det;
                if inside(u, x) {
                    lo = lo.min(x);
                    hi = hi.max(x);
                }
            }
        }
        (lo <= hi).then_some((lo, hi))
    }

    #[test]
    fn projection_matches_vertex_enumeration() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut checked = 0;
        for _ in 0..2000 {
            let m = rng.random_range(2..10);
            let rows: Vec<HalfPlane> = (0..m)
                .map(|_| {
                    hp(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-0.2..1.0),
                    )
                })
                .collect();
            let got = x_range(&rows, 0.0, 10.0);
            let want = brute(&rows, 0.0, 10.0);
            match (got, want) {
                (Some(g), Some(w)) => {
                    assert!(
                        (g.0 - w.0).abs() < 1e-7 && (g.1 - w.1).abs() < 1e-7,
                        "{rows:?}"
                    );
                    checked += 1;
                }
                (None, None) => {}
                // A polygon of zero width may be found by one method and not the other.
                (Some(g), None) => assert!(g.1 - g.0 < 1e-7, "{rows:?}: {g:?}"),
                (None, Some(w)) => assert!(w.1 - w.0 < 1e-7, "{rows:?}: {w:?}"),
            }
        }
        assert!(checked > 200, "only {checked} feasible cases");
    }

    #[test]
    fn largest_control_at_a_state() {
        // u ≤ 2 − x, −u ≤ 1, 0·u + x ≤ 3.
        let rows = [hp(1.0, 1.0, 2.0), hp(-1.0, 0.0, 1.0), hp(0.0, 1.0, 3.0)];
        assert_eq!(u_range(&rows, 0.5), Some((-1.0, 1.5)));
        assert_eq!(u_range(&rows, 4.0), None);
        assert_eq!(x_range(&rows, 0.0, 10.0), Some((0.0, 3.0)));
    }
}
