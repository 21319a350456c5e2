//! The two-variable linear programs of TOPP-RA, solved exactly.
//!
//! At grid point `i` the state is `x = ṡ²` and the control `u = s̈`; every constraint is a
//! half-plane `a·u + b·x ≤ g` ([`HalfPlane`]). TOPP-RA needs two kinds of problem (Pham &
//! Pham 2018, §IV): the range of `x` over the polygon (the one-step set, both ends), and the
//! largest `u` for a given `x` (the greedy forward step).
//!
//! The range of `x` is the projection of the polygon onto the `x` axis. A half-plane with
//! `a = 0` bounds `x` directly; the others bound `u` at a given `x`, from above (`a > 0`) or
//! below (`a < 0`):
//!
//! ```text
//! U(x) = min_{a_r > 0} (g_r − b_r·x)/a_r,   L(x) = max_{a_l < 0} (g_l − b_l·x)/a_l       (E1)
//! x is in the projection  ⇔  f(x) = U(x) − L(x) ≥ 0                                    (E2)
//! ```
//!
//! `U` is concave and `L` convex, both piecewise linear, so `f` is concave and the projection
//! an interval. Its upper end is found by Newton's method on `f` from the upper bound of `x`
//! (and the lower end likewise from below): at a point where `f < 0`, the rows `r`, `l`
//! attaining `U` and `L` give the tangent of `f`, whose root is the intersection of the two
//! lines,
//!
//! ```text
//! x = (a_r·g_l − a_l·g_r) / (a_r·b_l − a_l·b_r)                                       (E3)
//! ```
//!
//! (`a_r`·row `l` and `−a_l`·row `r` added, both positive multiples, so no division by a
//! small `a`). A concave `f` lies below its tangents, so each step stays on the feasible side
//! of the answer and never overshoots it; on a piecewise-linear `f` the iteration ends,
//! exactly, at the vertex, once the tangent's pieces are the vertex's — after one to three
//! steps in practice, each `O(m)` for `m` rows (Newton on a concave piecewise-linear function;
//! the same vertex that Fourier–Motzkin elimination over all `O(m²)` pairs of rows finds,
//! which the tests below check). No randomisation, unlike Seidel's algorithm.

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
/// empty: the `a = 0` rows first, then the two ends by Newton's method on (E2).
pub fn x_range(rows: &[HalfPlane], x_lo: f64, x_hi: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (x_lo, x_hi);
    for r in rows.iter().filter(|r| r.a == 0.0) {
        bound_x(r.b, r.g, r.g.abs(), &mut lo, &mut hi)?;
    }
    if lo > hi {
        if lo - hi <= ROUNDING * lo.abs().max(hi.abs()).max(1.0) {
            lo = hi;
        } else {
            return None;
        }
    }
    let top = extreme(rows, hi, lo, Direction::Down)?;
    let bottom = extreme(rows, lo, top, Direction::Up)?;
    Some((bottom.min(top), top))
}

/// Which end of the projection [`extreme`] looks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Direction {
    /// The largest feasible `x`, searching down from the start.
    Down,
    /// The smallest, searching up.
    Up,
}

/// One side of the envelope at `x`: the bound on `u` and the row that sets it.
type Bound = Option<(f64, usize)>;

/// The envelopes of (E1) at `x`: `(U, row of U, L, row of L, scale)`, `scale` the magnitude
/// of the terms that made them (for the rounding test); `None` for a missing side.
#[inline]
fn envelopes(rows: &[HalfPlane], x: f64) -> (Bound, Bound, f64) {
    let (mut up, mut low): (Bound, Bound) = (None, None);
    let mut scale = 0.0f64;
    for (k, r) in rows.iter().enumerate() {
        if r.a == 0.0 {
            continue;
        }
        let u = (r.g - r.b * x) / r.a;
        if r.a > 0.0 {
            if up.is_none_or(|(v, _)| u < v) {
                up = Some((u, k));
            }
        } else if low.is_none_or(|(v, _)| u > v) {
            low = Some((u, k));
        }
        scale = scale.max((r.g.abs() + (r.b * x).abs()) / r.a.abs());
    }
    (up, low, scale)
}

/// One end of the projection, by Newton's method on `f` of (E2) from `start` (module docs);
/// `None` when no feasible `x` lies between `start` and `limit`.
fn extreme(rows: &[HalfPlane], start: f64, limit: f64, dir: Direction) -> Option<f64> {
    let mut x = start;
    let mut pair = None;
    // Each step moves to another piece of the concave f, so it takes at most one step per
    // row; the bound only guards against a cycle made by rounding.
    for _ in 0..rows.len() + 2 {
        let (Some((u, r)), Some((l, k)), scale) = envelopes(rows, x) else {
            // One side of u is unbounded: every x in the box is feasible.
            return Some(x);
        };
        if u - l >= -ROUNDING * scale.max(1.0) || pair == Some((r, k)) {
            // Feasible, or back on the vertex of the last step (rounding).
            return Some(x);
        }
        pair = Some((r, k));
        let (up, low) = (&rows[r], &rows[k]);
        let coef = up.a * low.b - low.a * up.b;
        let (p1, p2) = (up.a * low.g, low.a * up.g);
        // f < 0 here, with slope coef/(a_r·a_l), of the sign of −coef (a_r > 0 > a_l): a
        // tangent rising towards the side searched (or parallel lines) means, f being
        // concave, f < 0 on that whole side.
        let next = (p1 - p2) / coef;
        let moves = match dir {
            Direction::Down => coef > 0.0 && next < x,
            Direction::Up => coef < 0.0 && next > x,
        };
        if !moves || !next.is_finite() {
            return None;
        }
        let past = match dir {
            Direction::Down => next < limit,
            Direction::Up => next > limit,
        };
        if past {
            let slack = ROUNDING * (p1.abs() + p2.abs()) / coef.abs();
            if (next - limit).abs() > slack.max(ROUNDING * limit.abs()) {
                return None;
            }
            return Some(limit);
        }
        x = next;
    }
    Some(x)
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
