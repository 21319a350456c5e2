//! Interpolating cubic splines with continuous acceleration (Siciliano et al. 2009, §4.2.2;
//! B&M §4.4), parametrised by the accelerations `M_k` at the knots and solved in O(N) by the
//! Thomas algorithm on a tridiagonal system.
//!
//! On `[t_k, t_{k+1}]`, `T_k = t_{k+1} − t_k`, `A = t_{k+1} − t`, `B = t − t_k` (B&M eq. 4.27):
//!
//! ```text
//! q(t) = M_k A³/(6T_k) + M_{k+1} B³/(6T_k) + (q_k/T_k − M_k T_k/6) A + (q_{k+1}/T_k − M_{k+1} T_k/6) B
//! ```
//!
//! which interpolates the points and has continuous acceleration by construction; continuity
//! of velocity at the interior knots gives
//! `T_{k−1} M_{k−1} + 2(T_{k−1} + T_k) M_k + T_k M_{k+1} = 6[(q_{k+1} − q_k)/T_k − (q_k − q_{k−1})/T_{k−1}]`.
//! End conditions ([`EndConditions`]):
//!
//! - **natural**: `M_0 = M_N = 0`;
//! - **clamped**: imposed end velocities, `2T_0 M_0 + T_0 M_1 = 6[(q_1 − q_0)/T_0 − v_0]` and
//!   its mirror at the end;
//! - **virtual points** (B&M §4.4.2): velocities *and* accelerations imposed at both ends; two
//!   extra knots at the middle of the first and last intervals whose positions are free. The
//!   clamped condition makes each virtual position affine in its own `M`, so the system stays
//!   tridiagonal.
//!
//! [`global_polynomial`] is the single polynomial of degree N + 3 through the same points with
//! the same four end conditions: it oscillates between the points (Runge), which the spline
//! does not (the test `global_polynomial_oscillates` in `tests/it/trajectory_multipoint.rs`
//! measures it). `docs/spline_vs_polynomial.svg` shows both through twelve points with two
//! dwells, made by `arkad traj spline --points dwell.csv --bc virtual --compare-polynomial
//! --svg docs/spline_vs_polynomial.svg` (`dwell.csv`: `t,q1` with q = 0,0,0,0,1,1,1,1,1,2,2,2
//! at t = 0…11).

use super::{check_finite1, Point, TimingLaw};
use crate::error::{Error, Result};

/// End conditions of a cubic spline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EndConditions {
    /// Zero acceleration at both ends.
    Natural,
    /// Imposed end velocities.
    Clamped {
        /// Start velocity.
        v0: f64,
        /// End velocity.
        v1: f64,
    },
    /// Imposed end velocities and accelerations, with two virtual knots.
    Virtual {
        /// Start velocity.
        v0: f64,
        /// End velocity.
        v1: f64,
        /// Start acceleration.
        a0: f64,
        /// End acceleration.
        a1: f64,
    },
}

/// A cubic spline of one coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    t: Vec<f64>,
    q: Vec<f64>,
    m: Vec<f64>,
}

/// Checks knot times: finite and strictly increasing, at least two.
pub(crate) fn check_times(t: &[f64]) -> Result<()> {
    if t.len() < 2 {
        return Err(Error::invalid("times", "at least two knots are needed"));
    }
    for (k, w) in t.windows(2).enumerate() {
        check_finite1("time", w[0])?;
        check_finite1("time", w[1])?;
        if !(w[1] > w[0]) {
            return Err(Error::invalid(
                "times",
                format!(
                    "not strictly increasing: t[{k}] = {} and t[{}] = {}",
                    w[0],
                    k + 1,
                    w[1]
                ),
            ));
        }
    }
    Ok(())
}

/// Solves a tridiagonal system (sub `a`, diagonal `b`, super `c`, right side `d`) in place by
/// the Thomas algorithm; the solution is left in `d`. The systems here are diagonally dominant
/// (or nearly so), so no pivoting is needed.
fn thomas(a: &[f64], b: &mut [f64], c: &[f64], d: &mut [f64]) -> Result<()> {
    let n = b.len();
    for i in 1..n {
        if b[i - 1] == 0.0 {
            return Err(Error::Singular {
                what: "spline system".into(),
                why: format!("zero pivot at row {i}"),
            });
        }
        let w = a[i] / b[i - 1];
        b[i] -= w * c[i - 1];
        d[i] -= w * d[i - 1];
    }
    if b[n - 1] == 0.0 {
        return Err(Error::Singular {
            what: "spline system".into(),
            why: "zero last pivot".into(),
        });
    }
    d[n - 1] /= b[n - 1];
    for i in (0..n - 1).rev() {
        d[i] = (d[i] - c[i] * d[i + 1]) / b[i];
    }
    Ok(())
}

impl CubicSpline {
    /// The spline through `(t_k, q_k)` with end conditions `bc`. Errors: times not finite
    /// and strictly increasing, values not finite, or a spline that overflows the double range.
    pub fn new(t: &[f64], q: &[f64], bc: EndConditions) -> Result<Self> {
        let spline = Self::build(t, q, bc)?;
        super::check_representable(&spline, t, "positions")?;
        Ok(spline)
    }

    fn build(t: &[f64], q: &[f64], bc: EndConditions) -> Result<Self> {
        check_times(t)?;
        crate::error::check_len("positions", q.len(), t.len())?;
        crate::error::check_finite("positions", q)?;
        match bc {
            EndConditions::Natural => {
                let m = solve(t, q, &vec![0.0; t.len()], Some((0.0, 0.0)), None)?;
                Ok(Self {
                    t: t.to_vec(),
                    q: q.to_vec(),
                    m,
                })
            }
            EndConditions::Clamped { v0, v1 } => {
                check_finite1("v0", v0)?;
                check_finite1("v1", v1)?;
                let m = solve(t, q, &vec![0.0; t.len()], None, Some((v0, v1)))?;
                Ok(Self {
                    t: t.to_vec(),
                    q: q.to_vec(),
                    m,
                })
            }
            EndConditions::Virtual { v0, v1, a0, a1 } => {
                for (name, v) in [("v0", v0), ("v1", v1), ("a0", a0), ("a1", a1)] {
                    check_finite1(name, v)?;
                }
                let n = t.len();
                let mut tt = Vec::with_capacity(n + 2);
                let mut qq = Vec::with_capacity(n + 2);
                // Virtual knots at the middle of the first and last intervals (thirds when
                // there is a single interval).
                let (first, last) = if n == 2 {
                    let h = t[1] - t[0];
                    (t[0] + h / 3.0, t[0] + 2.0 * h / 3.0)
                } else {
                    (0.5 * (t[0] + t[1]), 0.5 * (t[n - 2] + t[n - 1]))
                };
                tt.push(t[0]);
                qq.push(q[0]);
                tt.push(first);
                qq.push(f64::NAN);
                tt.extend_from_slice(&t[1..n - 1]);
                qq.extend_from_slice(&q[1..n - 1]);
                tt.push(last);
                qq.push(f64::NAN);
                tt.push(t[n - 1]);
                qq.push(q[n - 1]);
                let m_len = tt.len();
                // Affine virtual positions q = c + e M (clamped conditions solved for q).
                let (h0, hl) = (tt[1] - tt[0], tt[m_len - 1] - tt[m_len - 2]);
                let mut e = vec![0.0; m_len];
                qq[1] = q[0] + h0 * v0 + h0 * h0 * a0 / 3.0;
                e[1] = h0 * h0 / 6.0;
                qq[m_len - 2] = q[n - 1] - hl * v1 + hl * hl * a1 / 3.0;
                e[m_len - 2] = hl * hl / 6.0;
                let m = solve(&tt, &qq, &e, Some((a0, a1)), None)?;
                for i in [1, m_len - 2] {
                    qq[i] += e[i] * m[i];
                }
                Ok(Self { t: tt, q: qq, m })
            }
        }
    }

    /// Knot times (with the virtual knots for [`EndConditions::Virtual`]).
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// Knot positions (virtual ones included).
    pub fn positions(&self) -> &[f64] {
        &self.q
    }

    /// The accelerations at the knots.
    pub fn knot_accelerations(&self) -> &[f64] {
        &self.m
    }

    fn segment(&self, t: f64) -> usize {
        let n = self.t.len();
        match self.t.binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        }
    }
}

/// Builds and solves the system for the knot accelerations. `q_k + e_k M_k` are the
/// positions; `fixed` imposes `M_0`, `M_N`; `clamped` imposes the end velocities instead.
fn solve(
    t: &[f64],
    q: &[f64],
    e: &[f64],
    fixed: Option<(f64, f64)>,
    clamped: Option<(f64, f64)>,
) -> Result<Vec<f64>> {
    let n = t.len();
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let (mut a, mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for i in 1..n - 1 {
        let (hp, hn) = (h[i - 1], h[i]);
        // T_{i−1} M_{i−1} + 2(T_{i−1}+T_i) M_i + T_i M_{i+1}
        //   − 6[(q_{i+1} − q_i)/T_i − (q_i − q_{i−1})/T_{i−1}] = 0, with q_j = c_j + e_j M_j.
        a[i] = hp - 6.0 * e[i - 1] / hp;
        b[i] = 2.0 * (hp + hn) + 6.0 * e[i] * (1.0 / hn + 1.0 / hp);
        c[i] = hn - 6.0 * e[i + 1] / hn;
        d[i] = 6.0 * ((q[i + 1] - q[i]) / hn - (q[i] - q[i - 1]) / hp);
    }
    match (fixed, clamped) {
        (Some((m0, m1)), _) => {
            b[0] = 1.0;
            d[0] = m0;
            b[n - 1] = 1.0;
            d[n - 1] = m1;
        }
        (None, Some((v0, v1))) => {
            b[0] = 2.0 * h[0];
            c[0] = h[0];
            d[0] = 6.0 * ((q[1] - q[0]) / h[0] - v0);
            a[n - 1] = h[n - 2];
            b[n - 1] = 2.0 * h[n - 2];
            d[n - 1] = 6.0 * (v1 - (q[n - 1] - q[n - 2]) / h[n - 2]);
        }
        (None, None) => unreachable!("solve needs end conditions"),
    }
    thomas(&a, &mut b, &c, &mut d)?;
    Ok(d)
}

impl TimingLaw for CubicSpline {
    fn duration(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// `t` is absolute time (the knots' clock), clamped to `[t_0, t_N]`.
    fn eval(&self, t: f64) -> Point {
        let t = t.clamp(self.t[0], self.t[self.t.len() - 1]);
        let k = self.segment(t);
        let (tk, tn) = (self.t[k], self.t[k + 1]);
        let h = tn - tk;
        let (a, b) = (tn - t, t - tk);
        let (mk, mn) = (self.m[k], self.m[k + 1]);
        let ck = self.q[k] / h - mk * h / 6.0;
        let cn = self.q[k + 1] / h - mn * h / 6.0;
        Point {
            q: mk * a * a * a / (6.0 * h) + mn * b * b * b / (6.0 * h) + ck * a + cn * b,
            qd: -mk * a * a / (2.0 * h) + mn * b * b / (2.0 * h) - ck + cn,
            qdd: (mk * a + mn * b) / h,
            qddd: (mn - mk) / h,
        }
    }
}

/// The polynomial of degree `N + 3` (for `N + 1` points) through the points with imposed end
/// velocities and accelerations, as monomial coefficients in `τ = (t − t_0)/(t_N − t_0)`
/// (lowest first). Solved densely (it exists to show its oscillation, not for use).
pub fn global_polynomial(t: &[f64], q: &[f64], v: (f64, f64), acc: (f64, f64)) -> Result<Vec<f64>> {
    check_times(t)?;
    crate::error::check_len("positions", q.len(), t.len())?;
    let n = t.len() + 4;
    let span = t[t.len() - 1] - t[0];
    let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut rhs = nalgebra::DVector::<f64>::zeros(n);
    for (r, (&tk, &qk)) in t.iter().zip(q).enumerate() {
        let tau = (tk - t[0]) / span;
        for c in 0..n {
            a[(r, c)] = tau.powi(c as i32);
        }
        rhs[r] = qk;
    }
    let m = t.len();
    for (row, tau, order, val) in [
        (m, 0.0, 1, v.0 * span),
        (m + 1, 1.0, 1, v.1 * span),
        (m + 2, 0.0, 2, acc.0 * span * span),
        (m + 3, 1.0, 2, acc.1 * span * span),
    ] {
        for c in order..n {
            let f: f64 = ((c - order + 1)..=c).map(|x| x as f64).product();
            a[(row, c)] = f * f64::powi(tau, (c - order) as i32);
        }
        rhs[row] = val;
    }
    a.lu()
        .solve(&rhs)
        .map(|x| x.iter().copied().collect())
        .ok_or_else(|| Error::Singular {
            what: "global polynomial".into(),
            why: "Vandermonde system singular".into(),
        })
}
