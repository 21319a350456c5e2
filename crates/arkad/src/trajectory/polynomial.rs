//! Point-to-point polynomial timing laws: cubic, quintic and 7th order.
//!
//! A polynomial of degree `2m − 1` is fixed by `m` boundary derivatives at each end:
//! position and velocity (cubic, `m = 2`; Siciliano et al. 2009, §4.2.1, eq. 4.2), plus
//! acceleration (quintic, `m = 3`; eq. 4.5), plus jerk (7th order, `m = 4`; B&M §2.1.6, usually
//! with zero jerk at the ends). In normalised time `τ = t/T`, `q = Σ cₖ τᵏ`, and
//!
//! ```text
//! q⁽ʳ⁾(t) = T⁻ʳ Σₖ cₖ k!/(k − r)! τᵏ⁻ʳ.
//! ```
//!
//! The start conditions give `c_r = q₀⁽ʳ⁾ Tʳ / r!` for `r < m`; the end conditions are an
//! `m × m` linear system in `c_m … c_{2m−1}`, solved by LU with partial pivoting (well
//! conditioned in normalised time).

use nalgebra::{Matrix4, Vector4};

use super::{check_finite1, check_positive, Limits, Point, TimingLaw};
use crate::error::{Error, Result};

/// Which polynomial.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolyKind {
    /// Degree 3: positions and velocities at both ends.
    Cubic,
    /// Degree 5: plus accelerations.
    Quintic,
    /// Degree 7: plus jerks (zero jerk at the ends by default).
    Septic,
}

impl PolyKind {
    /// The number `m` of conditions at each end.
    pub fn conditions(self) -> usize {
        match self {
            PolyKind::Cubic => 2,
            PolyKind::Quintic => 3,
            PolyKind::Septic => 4,
        }
    }

    /// Degree `2m − 1`.
    pub fn degree(self) -> usize {
        2 * self.conditions() - 1
    }
}

/// A polynomial point-to-point law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polynomial {
    kind: PolyKind,
    duration: f64,
    /// Coefficients in normalised time τ = t/T.
    c: [f64; 8],
}

/// `k!/(k − r)!` (falling factorial).
fn falling(k: usize, r: usize) -> f64 {
    if r > k {
        return 0.0;
    }
    ((k - r + 1)..=k).map(|x| x as f64).product()
}

fn derivs(p: &Point) -> [f64; 4] {
    [p.q, p.qd, p.qdd, p.qddd]
}

impl Polynomial {
    /// The law of `kind` from `start` to `end` in `duration` (s). Only the first `m`
    /// derivatives of each [`Point`] are used (see [`PolyKind::conditions`]).
    ///
    /// A zero-length move at rest (`start == end`, zero derivatives) is a valid move of
    /// duration 0; any other duration must be positive and long enough that the coefficients
    /// stay within the double range (1e-300 s is not).
    pub fn new(kind: PolyKind, start: Point, end: Point, duration: f64) -> Result<Self> {
        let at_rest = |p: &Point| p.qd == 0.0 && p.qdd == 0.0 && p.qddd == 0.0;
        if duration == 0.0 && start.q == end.q && at_rest(&start) && at_rest(&end) {
            check_finite1("q0", start.q)?;
            let mut c = [0.0; 8];
            c[0] = start.q;
            return Ok(Self { kind, duration, c });
        }
        let law = Self::solve(kind, start, end, duration)?;
        super::check_representable(&law, &[0.0, duration], "duration")?;
        Ok(law)
    }

    fn solve(kind: PolyKind, start: Point, end: Point, duration: f64) -> Result<Self> {
        check_positive("duration", duration)?;
        for (name, v) in derivs(&start).iter().zip(["q0", "v0", "a0", "j0"]) {
            check_finite1(v, *name)?;
        }
        for (name, v) in derivs(&end).iter().zip(["q1", "v1", "a1", "j1"]) {
            check_finite1(v, *name)?;
        }
        let m = kind.conditions();
        let (d0, d1) = (derivs(&start), derivs(&end));
        let mut c = [0.0; 8];
        let mut fact = 1.0;
        for r in 0..m {
            if r > 0 {
                fact *= r as f64;
            }
            c[r] = d0[r] * duration.powi(r as i32) / fact;
        }
        // End conditions: Σ_{k=m}^{2m−1} c_k k!/(k−r)! = d1_r T^r − Σ_{k<m} c_k k!/(k−r)!.
        let mut a = Matrix4::<f64>::identity();
        let mut b = Vector4::<f64>::zeros();
        for r in 0..m {
            for (col, k) in (m..2 * m).enumerate() {
                a[(r, col)] = falling(k, r);
            }
            let known: f64 = (0..m).map(|k| c[k] * falling(k, r)).sum();
            b[r] = d1[r] * duration.powi(r as i32) - known;
        }
        let x = a.lu().solve(&b).ok_or_else(|| Error::Singular {
            what: "polynomial boundary system".into(),
            why: "LU failed".into(),
        })?;
        for col in 0..m {
            c[m + col] = x[col];
        }
        Ok(Self { kind, duration, c })
    }

    /// The shortest duration for which the law stays within `limits` (checked at the extrema
    /// of each derivative), with its law. For rest-to-rest moves the bounds scale exactly
    /// (`max|q̇| ∝ |h|/T`, `max|q̈| ∝ |h|/T²`, `max|q⃛| ∝ |h|/T³`); otherwise the smallest feasible
    /// duration is found on a geometric grid from the lower bound `|h|/v_max` and refined by
    /// bisection. An error when the boundary values themselves exceed a limit or no duration
    /// up to 10⁴ times the bound works.
    pub fn min_time(kind: PolyKind, start: Point, end: Point, limits: Limits) -> Result<Self> {
        limits.validate()?;
        let h = end.q - start.q;
        let m = kind.conditions();
        for (p, which) in [(&start, "start"), (&end, "end")] {
            let d = derivs(p);
            for (r, lim, name) in [
                (1, limits.velocity, "velocity"),
                (2, limits.acceleration, "acceleration"),
                (3, limits.jerk, "jerk"),
            ] {
                if r < m && d[r].abs() > lim {
                    return Err(Error::invalid(
                        format!("{which} {name}"),
                        format!("{} exceeds the {name} limit {lim}", d[r]),
                    ));
                }
            }
        }
        let rest = (1..m).all(|r| derivs(&start)[r] == 0.0 && derivs(&end)[r] == 0.0);
        if h == 0.0 && rest {
            return Self::new(kind, start, end, f64::MIN_POSITIVE.sqrt());
        }
        if rest {
            // Peaks of the unit law (T = 1, h = 1) scale as |h|/T^r.
            let unit = Self::new(kind, Point::at_rest(0.0), Point::at_rest(1.0), 1.0)?;
            let peaks = unit.peaks();
            let mut t: f64 = 0.0;
            for (peak, lim, r) in [
                (peaks[0], limits.velocity, 1.0),
                (peaks[1], limits.acceleration, 2.0),
                (peaks[2], limits.jerk, 3.0),
            ] {
                if lim.is_finite() {
                    t = t.max((peak * h.abs() / lim).powf(1.0 / r));
                }
            }
            if t == 0.0 {
                return Err(Error::invalid(
                    "limits",
                    "at least one finite limit is needed for a minimum time",
                ));
            }
            return Self::new(kind, start, end, t);
        }
        let feasible = |t: f64| -> Result<bool> {
            let law = Self::new(kind, start, end, t)?;
            let p = law.peaks();
            let tol = 1.0 + 1e-12;
            Ok(p[0] <= limits.velocity * tol
                && p[1] <= limits.acceleration * tol
                && p[2] <= limits.jerk * tol)
        };
        let lower = if limits.velocity.is_finite() {
            (h.abs() / limits.velocity).max(1e-6)
        } else {
            1e-6
        };
        let mut prev = lower * 0.5;
        let mut t = lower;
        while t < lower * 1e4 {
            if feasible(t)? {
                let (mut lo, mut hi) = (prev, t);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if feasible(mid)? {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                    if hi - lo <= 1e-14 * hi {
                        break;
                    }
                }
                return Self::new(kind, start, end, hi);
            }
            prev = t;
            t *= 1.05;
        }
        Err(Error::invalid(
            "limits",
            "no duration lets this polynomial stay within the limits",
        ))
    }

    /// The kind.
    pub fn kind(&self) -> PolyKind {
        self.kind
    }

    /// `max |q̇|`, `max |q̈|`, `max |q⃛|` over `[0, T]`: each derivative's extrema are at the ends
    /// or at roots of the next derivative, located on 64 subintervals and refined by
    /// bisection.
    pub fn peaks(&self) -> [f64; 3] {
        let mut out = [0.0; 3];
        let n = 64;
        for (r, slot) in out.iter_mut().enumerate() {
            let r = r + 1;
            let f = |t: f64| self.derivative(t, r);
            let g = |t: f64| self.derivative(t, r + 1);
            let mut best = f(0.0).abs().max(f(self.duration).abs());
            let mut t0 = 0.0;
            let mut g0 = g(0.0);
            for k in 1..=n {
                let t1 = self.duration * k as f64 / n as f64;
                let g1 = g(t1);
                if (g0 > 0.0) != (g1 > 0.0) {
                    let (mut lo, mut hi, mut glo) = (t0, t1, g0);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        let gm = g(mid);
                        if (gm > 0.0) == (glo > 0.0) {
                            lo = mid;
                            glo = gm;
                        } else {
                            hi = mid;
                        }
                    }
                    best = best.max(f(0.5 * (lo + hi)).abs());
                }
                t0 = t1;
                g0 = g1;
            }
            *slot = best;
        }
        out
    }

    /// The r-th time derivative at `t` (clamped to `[0, T]`).
    pub fn derivative(&self, t: f64, r: usize) -> f64 {
        if self.duration == 0.0 {
            // The zero-length move: a point at rest.
            return if r == 0 { self.c[0] } else { 0.0 };
        }
        let tau = (t / self.duration).clamp(0.0, 1.0);
        let deg = self.kind.degree();
        if r > deg {
            return 0.0;
        }
        // Horner on the r-th derivative of Σ c_k τ^k.
        let mut acc = 0.0;
        for k in (r..=deg).rev() {
            acc = acc * tau + self.c[k] * falling(k, r);
        }
        acc / self.duration.powi(r as i32)
    }
}

impl TimingLaw for Polynomial {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn eval(&self, t: f64) -> Point {
        Point {
            q: self.derivative(t, 0),
            qd: self.derivative(t, 1),
            qdd: self.derivative(t, 2),
            qddd: self.derivative(t, 3),
        }
    }
}
