//! The lane type of the batched kernels and the spatial algebra over it.
//!
//! [`V`] holds one number of `L` configurations (structure of arrays); every operation is a
//! loop over the lanes that LLVM turns into one vector instruction inside the
//! `#[target_feature]` functions of `dispatch.rs` (everything here is `#[inline(always)]`, so
//! it is compiled with the instruction set of the function it lands in). `F` chooses fused
//! multiply-adds (`vfmadd`, one rounding) over a product and a sum; the portable path has no
//! FMA unit to count on (a libm `fma` call per lane would be far slower), so it keeps them
//! apart.
//!
//! The composite types mirror the scalar ones of [`crate::spatial`] (linear part first): a
//! rotation and translation ([`Pose`], `a_from_b` as [`Transform`](crate::spatial::Transform)),
//! [`Motion`], [`Force`], the rigid-body [`Inertia`] (mass, first moment, rotational inertia
//! about the body origin) and the [`Articulated`] inertia `[[A, B], [Bᵀ, D]]`; each formula is
//! the one of the scalar type it mirrors (Featherstone 2008, Table 2.5 and §2.13), so that the
//! batch equals the single call to round-off.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

// The constants of the reduction and the polynomials are the single call's
// (`numeric::sincos`, fdlibm's), so both take the same steps.
use crate::numeric::sincos::{
    C as COS_POLY, FAST_LIMIT as SIN_COS_LIMIT, PIO2_1, PIO2_2, PIO2_2T, ROUNDER, S as SIN_POLY,
    TWO_OVER_PI,
};

/// One number of `L` configurations; fused multiply-adds when `F`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub(crate) struct V<const L: usize, const F: bool>(pub(crate) [f64; L]);

/// Writes lane `l` of `values` into row `l` of `rows` (consecutive rows of `width` values,
/// one per configuration of the group): the lanes back to the caller's row-major layout.
#[inline(always)]
pub(crate) fn scatter_rows<const L: usize, const F: bool>(
    values: &[V<L, F>],
    rows: &mut [f64],
    width: usize,
) {
    for (l, row) in rows.chunks_exact_mut(width.max(1)).enumerate() {
        for (o, x) in row.iter_mut().zip(values) {
            *o = x.0[l];
        }
    }
}

impl<const L: usize, const F: bool> V<L, F> {
    /// The same value in every lane.
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        Self([x; L])
    }

    /// Zero in every lane.
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self([0.0; L])
    }

    /// `self·b + c`, fused (one rounding) when `F`.
    #[inline(always)]
    pub(crate) fn mul_add(self, b: Self, c: Self) -> Self {
        let mut r = [0.0; L];
        for k in 0..L {
            r[k] = if F {
                self.0[k].mul_add(b.0[k], c.0[k])
            } else {
                self.0[k] * b.0[k] + c.0[k]
            };
        }
        Self(r)
    }

    /// `self·b − c`, fused when `F`.
    #[inline(always)]
    pub(crate) fn mul_sub(self, b: Self, c: Self) -> Self {
        self.mul_add(b, -c)
    }

    /// `1/self` in every lane.
    #[inline(always)]
    pub(crate) fn recip(self) -> Self {
        let mut r = self.0;
        for x in &mut r {
            *x = 1.0 / *x;
        }
        Self(r)
    }
}

impl<const L: usize, const F: bool> V<L, F> {
    /// `z·(a₀ + z·(a₁ + … + z·a_last))` by Horner's rule.
    #[inline(always)]
    fn horner(z: Self, a: &[f64]) -> Self {
        let (last, rest) = a.split_last().expect("a polynomial has coefficients");
        let mut p = Self::splat(*last);
        for &k in rest.iter().rev() {
            p = p.mul_add(z, Self::splat(k));
        }
        p * z
    }

    /// `(sin x, cos x)` in every lane, branch-free over the lanes so that it stays in vector
    /// registers: Cody-Waite reduction `r = x − n·π/2` by the three-part π/2 (exact products
    /// for |x| ≤ 10⁵, so r carries the rounding of the last two steps only), the minimax
    /// polynomials of fdlibm on |r| ≤ π/4 (within 1 ulp; Cody & Waite 1980, ch. 8; Sun
    /// fdlibm 1993), then the quadrant `n mod 4` read from the low bits of the rounded n
    /// swaps and negates the pair by bit masks. Lanes beyond 10⁵ or not finite are redone by
    /// libm (a cold branch: joint angles are never there).
    #[inline(always)]
    pub(crate) fn sin_cos(self) -> (Self, Self) {
        let x = self;
        let t = x.mul_add(Self::splat(TWO_OVER_PI), Self::splat(ROUNDER));
        let n = t - Self::splat(ROUNDER);
        // x − n·PIO2_1 and n·PIO2_2 are exact: only the last two steps round.
        let r =
            ((x - n * Self::splat(PIO2_1)) - n * Self::splat(PIO2_2)) - n * Self::splat(PIO2_2T);
        let z = r * r;
        // sin r = r + z·r·(S₁ + z·P(z)), fdlibm's order of the sum.
        let sin_r = (z * r).mul_add(
            Self::horner(z, &SIN_POLY[1..]) + Self::splat(SIN_POLY[0]),
            r,
        );
        // cos r = w + ((1 − w) − z/2 + z²·Q(z)) with w = 1 − z/2: fdlibm's compensated form.
        let hz = Self::splat(0.5) * z;
        let w = Self::splat(1.0) - hz;
        let cos_r = w + (((Self::splat(1.0) - w) - hz) + z * Self::horner(z, &COS_POLY));
        let (mut s, mut c) = ([0.0; L], [0.0; L]);
        for k in 0..L {
            let q = t.0[k].to_bits();
            // Odd quadrants swap sine and cosine; quadrants 2, 3 negate the sine, 1, 2 the
            // cosine (the sign bit set by a XOR).
            let swap = 0u64.wrapping_sub(q & 1);
            let (sr, cr) = (sin_r.0[k].to_bits(), cos_r.0[k].to_bits());
            let a = (sr & !swap) | (cr & swap);
            let b = (cr & !swap) | (sr & swap);
            s[k] = f64::from_bits(a ^ ((q & 2) << 62));
            c[k] = f64::from_bits(b ^ ((q.wrapping_add(1) & 2) << 62));
        }
        let mut far = false;
        for k in 0..L {
            far |= !(x.0[k].abs() <= SIN_COS_LIMIT);
        }
        if far {
            for k in 0..L {
                if !(x.0[k].abs() <= SIN_COS_LIMIT) {
                    (s[k], c[k]) = x.0[k].sin_cos();
                }
            }
        }
        (Self(s), Self(c))
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $op:tt) => {
        impl<const L: usize, const F: bool> $tra for V<L, F> {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                for k in 0..L {
                    self.0[k] $op o.0[k];
                }
            }
        }
        impl<const L: usize, const F: bool> $tr for V<L, F> {
            type Output = Self;
            #[inline(always)]
            fn $f(mut self, o: Self) -> Self {
                self $op o;
                self
            }
        }
    };
}
lane_op!(Add, add, AddAssign, add_assign, +=);
lane_op!(Sub, sub, SubAssign, sub_assign, -=);

impl<const L: usize, const F: bool> Mul for V<L, F> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut r = self.0;
        for k in 0..L {
            r[k] *= o.0[k];
        }
        Self(r)
    }
}

impl<const L: usize, const F: bool> Div for V<L, F> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let mut r = self.0;
        for k in 0..L {
            r[k] /= o.0[k];
        }
        Self(r)
    }
}

impl<const L: usize, const F: bool> Neg for V<L, F> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut r = self.0;
        for x in &mut r {
            *x = -*x;
        }
        Self(r)
    }
}

/// A 3-vector of lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Vec3<const L: usize, const F: bool>(pub(crate) [V<L, F>; 3]);

impl<const L: usize, const F: bool> Vec3<L, F> {
    /// Zero.
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self([V::zero(); 3])
    }

    /// A constant vector in every lane.
    #[inline(always)]
    pub(crate) fn splat(x: &[f64; 3]) -> Self {
        Self([V::splat(x[0]), V::splat(x[1]), V::splat(x[2])])
    }

    /// `a·b`, summed in the order x, y, z as nalgebra does.
    #[inline(always)]
    pub(crate) fn dot(&self, b: &Self) -> V<L, F> {
        let [a0, a1, a2] = self.0;
        a2.mul_add(b.0[2], a1.mul_add(b.0[1], a0 * b.0[0]))
    }

    /// `a × b`.
    #[inline(always)]
    pub(crate) fn cross(&self, b: &Self) -> Self {
        let ([a0, a1, a2], [b0, b1, b2]) = (self.0, b.0);
        Self([
            a1.mul_sub(b2, a2 * b1),
            a2.mul_sub(b0, a0 * b2),
            a0.mul_sub(b1, a1 * b0),
        ])
    }

    /// `self·k`.
    #[inline(always)]
    pub(crate) fn scale(&self, k: V<L, F>) -> Self {
        Self(self.0.map(|x| x * k))
    }

    /// `self + a·k`.
    #[inline(always)]
    pub(crate) fn add_scaled(&self, a: &Self, k: V<L, F>) -> Self {
        Self([
            a.0[0].mul_add(k, self.0[0]),
            a.0[1].mul_add(k, self.0[1]),
            a.0[2].mul_add(k, self.0[2]),
        ])
    }
}

impl<const L: usize, const F: bool> Add for Vec3<L, F> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl<const L: usize, const F: bool> Sub for Vec3<L, F> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl<const L: usize, const F: bool> Neg for Vec3<L, F> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(self.0.map(|x| -x))
    }
}

/// A 3 × 3 matrix of lanes, `m[row][column]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mat3<const L: usize, const F: bool>(pub(crate) [[V<L, F>; 3]; 3]);

impl<const L: usize, const F: bool> Mat3<L, F> {
    /// A constant matrix in every lane.
    #[inline(always)]
    pub(crate) fn splat(m: &[[f64; 3]; 3]) -> Self {
        Self(m.map(|row| row.map(V::splat)))
    }

    /// `k·I`.
    #[inline(always)]
    pub(crate) fn diagonal(k: V<L, F>) -> Self {
        let z = V::zero();
        Self([[k, z, z], [z, k, z], [z, z, k]])
    }

    /// The skew matrix `[p]×` with `[p]×·v = p × v`.
    #[inline(always)]
    pub(crate) fn skew(p: &Vec3<L, F>) -> Self {
        let [x, y, z] = p.0;
        let o = V::zero();
        Self([[o, -z, y], [z, o, -x], [-y, x, o]])
    }

    /// Row `i` as a vector.
    #[inline(always)]
    fn row(&self, i: usize) -> Vec3<L, F> {
        Vec3(self.0[i])
    }

    /// Column `j` as a vector.
    #[inline(always)]
    pub(crate) fn column(&self, j: usize) -> Vec3<L, F> {
        Vec3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }

    /// `M·v`.
    #[inline(always)]
    pub(crate) fn mul_vec(&self, v: &Vec3<L, F>) -> Vec3<L, F> {
        Vec3([self.row(0).dot(v), self.row(1).dot(v), self.row(2).dot(v)])
    }

    /// `Mᵀ·v`.
    #[inline(always)]
    pub(crate) fn tr_mul_vec(&self, v: &Vec3<L, F>) -> Vec3<L, F> {
        Vec3([
            self.column(0).dot(v),
            self.column(1).dot(v),
            self.column(2).dot(v),
        ])
    }

    /// `A·B`.
    #[inline(always)]
    pub(crate) fn mul(&self, b: &Self) -> Self {
        let mut out = [[V::zero(); 3]; 3];
        for (i, row) in out.iter_mut().enumerate() {
            let a = self.row(i);
            for (j, e) in row.iter_mut().enumerate() {
                *e = a.dot(&b.column(j));
            }
        }
        Self(out)
    }

    /// `A·Bᵀ`.
    #[inline(always)]
    pub(crate) fn mul_tr(&self, b: &Self) -> Self {
        let mut out = [[V::zero(); 3]; 3];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = self.row(i).dot(&b.row(j));
            }
        }
        Self(out)
    }

    /// `Mᵀ`.
    #[inline(always)]
    pub(crate) fn transpose(&self) -> Self {
        let m = &self.0;
        Self([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }

    /// Entry-wise `A + B`.
    #[inline(always)]
    pub(crate) fn add(&self, b: &Self) -> Self {
        let mut out = self.0;
        for (r, o) in out.iter_mut().zip(&b.0) {
            for (x, y) in r.iter_mut().zip(o) {
                *x += *y;
            }
        }
        Self(out)
    }

    /// Entry-wise `A − B`.
    #[inline(always)]
    pub(crate) fn sub(&self, b: &Self) -> Self {
        let mut out = self.0;
        for (r, o) in out.iter_mut().zip(&b.0) {
            for (x, y) in r.iter_mut().zip(o) {
                *x -= *y;
            }
        }
        Self(out)
    }

    /// `A − (u·k)·wᵀ` (the order of nalgebra's `f * n.transpose()` with `f = u·k`).
    #[inline(always)]
    pub(crate) fn sub_outer(&self, uk: &Vec3<L, F>, w: &Vec3<L, F>) -> Self {
        let mut out = self.0;
        for (i, r) in out.iter_mut().enumerate() {
            for (j, x) in r.iter_mut().enumerate() {
                *x -= uk.0[i] * w.0[j];
            }
        }
        Self(out)
    }
}

/// A rigid transform `a_from_b = (R, p)` in lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pose<const L: usize, const F: bool> {
    /// Rotation.
    pub(crate) r: Mat3<L, F>,
    /// Translation.
    pub(crate) p: Vec3<L, F>,
}

impl<const L: usize, const F: bool> Pose<L, F> {
    /// The identity.
    #[inline(always)]
    pub(crate) fn identity() -> Self {
        Self {
            r: Mat3::diagonal(V::splat(1.0)),
            p: Vec3::zero(),
        }
    }

    /// A constant transform in every lane.
    #[inline(always)]
    pub(crate) fn splat(t: &crate::spatial::Transform) -> Self {
        let m = t.rotation.matrix();
        let r = [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]));
        let v = &t.translation.vector;
        Self {
            r: Mat3::splat(&r),
            p: Vec3::splat(&[v[0], v[1], v[2]]),
        }
    }

    /// `self · b` (`a_from_c` from `a_from_b · b_from_c`).
    #[inline(always)]
    pub(crate) fn compose(&self, b: &Self) -> Self {
        Self {
            r: self.r.mul(&b.r),
            p: self.r.mul_vec(&b.p) + self.p,
        }
    }
}

/// A spatial motion `[v; ω]` in lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Motion<const L: usize, const F: bool> {
    pub(crate) lin: Vec3<L, F>,
    pub(crate) ang: Vec3<L, F>,
}

/// A spatial force `[f; n]` in lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Force<const L: usize, const F: bool> {
    pub(crate) lin: Vec3<L, F>,
    pub(crate) ang: Vec3<L, F>,
}

impl<const L: usize, const F: bool> Motion<L, F> {
    /// Zero.
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self {
            lin: Vec3::zero(),
            ang: Vec3::zero(),
        }
    }

    /// `self × m` (Featherstone eq. 2.31).
    #[inline(always)]
    pub(crate) fn cross(&self, m: &Self) -> Self {
        Self {
            lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang),
            ang: self.ang.cross(&m.ang),
        }
    }

    /// `self ×* f` (Featherstone eq. 2.32).
    #[inline(always)]
    pub(crate) fn cross_force(&self, f: &Force<L, F>) -> Force<L, F> {
        Force {
            lin: self.ang.cross(&f.lin),
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
        }
    }

    /// `m · f`.
    #[inline(always)]
    pub(crate) fn dot(&self, f: &Force<L, F>) -> V<L, F> {
        self.lin.dot(&f.lin) + self.ang.dot(&f.ang)
    }

    /// The motion in frame B given `a_from_b` (self in A): `[Rᵀ·(v − p × ω); Rᵀ·ω]`.
    #[inline(always)]
    pub(crate) fn inverse_transform(&self, x: &Pose<L, F>) -> Self {
        Self {
            lin: x.r.tr_mul_vec(&(self.lin - x.p.cross(&self.ang))),
            ang: x.r.tr_mul_vec(&self.ang),
        }
    }

    /// Entry-wise sum.
    #[inline(always)]
    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            lin: self.lin + o.lin,
            ang: self.ang + o.ang,
        }
    }
}

impl<const L: usize, const F: bool> Force<L, F> {
    /// Zero.
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self {
            lin: Vec3::zero(),
            ang: Vec3::zero(),
        }
    }

    /// The force in frame A given `a_from_b` (self in B): `f_A = R·f`, `n_A = R·n + p × f_A`.
    #[inline(always)]
    pub(crate) fn transform(&self, x: &Pose<L, F>) -> Self {
        let lin = x.r.mul_vec(&self.lin);
        Self {
            ang: x.r.mul_vec(&self.ang) + x.p.cross(&lin),
            lin,
        }
    }

    /// Entry-wise sum.
    #[inline(always)]
    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            lin: self.lin + o.lin,
            ang: self.ang + o.ang,
        }
    }
}

/// A rigid-body spatial inertia in lanes: mass, first moment `h = m·c`, rotational inertia
/// about the body origin (as [`SpatialInertia`](crate::spatial::SpatialInertia)).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Inertia<const L: usize, const F: bool> {
    pub(crate) mass: V<L, F>,
    pub(crate) h: Vec3<L, F>,
    pub(crate) rot: Mat3<L, F>,
}

impl<const L: usize, const F: bool> Inertia<L, F> {
    /// A constant inertia in every lane.
    #[inline(always)]
    pub(crate) fn splat(i: &crate::spatial::SpatialInertia) -> Self {
        let h = i.first_moment();
        let r = i.rotational();
        Self {
            mass: V::splat(i.mass()),
            h: Vec3::splat(&[h[0], h[1], h[2]]),
            rot: Mat3::splat(&[0, 1, 2].map(|a| [0, 1, 2].map(|b| r[(a, b)]))),
        }
    }

    /// `I·m = [m·v + ω × h; Ī·ω + h × v]`.
    #[inline(always)]
    pub(crate) fn mul_motion(&self, m: &Motion<L, F>) -> Force<L, F> {
        Force {
            lin: m.lin.scale(self.mass) + m.ang.cross(&self.h),
            ang: self.rot.mul_vec(&m.ang) + self.h.cross(&m.lin),
        }
    }

    /// The inertia in frame A given `a_from_b` (self in B), the formula of
    /// [`SpatialInertia::transform`](crate::spatial::SpatialInertia::transform).
    #[inline(always)]
    pub(crate) fn transform(&self, x: &Pose<L, F>) -> Self {
        let (r, p) = (&x.r, &x.p);
        let h = r.mul_vec(&self.h);
        let u = h.add_scaled(p, V::splat(0.5) * self.mass);
        let ri = r.mul(&self.rot);
        let diag = V::splat(2.0) * p.dot(&u);
        let e = |i: usize, j: usize| ri.row(i).dot(&r.row(j)) - p.0[i] * u.0[j] - u.0[i] * p.0[j];
        let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
        Self {
            mass: self.mass,
            h: h.add_scaled(p, self.mass),
            rot: Mat3([
                [e(0, 0) + diag, xy, xz],
                [xy, e(1, 1) + diag, yz],
                [xz, yz, e(2, 2) + diag],
            ]),
        }
    }

    /// Entry-wise sum.
    #[inline(always)]
    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            rot: self.rot.add(&o.rot),
        }
    }
}

/// An articulated-body inertia `[[A, B], [Bᵀ, D]]` in lanes (as
/// [`ArticulatedInertia`](crate::spatial::ArticulatedInertia)).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Articulated<const L: usize, const F: bool> {
    pub(crate) a: Mat3<L, F>,
    pub(crate) b: Mat3<L, F>,
    pub(crate) d: Mat3<L, F>,
}

impl<const L: usize, const F: bool> Articulated<L, F> {
    /// The articulated inertia of a lone rigid body: `A = m·1`, `B = −[h]×`, `D = Ī`.
    #[inline(always)]
    pub(crate) fn from_rigid(i: &Inertia<L, F>) -> Self {
        Self {
            a: Mat3::diagonal(i.mass),
            b: Mat3::skew(&-i.h),
            d: i.rot,
        }
    }

    /// `IA·m`.
    #[inline(always)]
    pub(crate) fn mul_motion(&self, m: &Motion<L, F>) -> Force<L, F> {
        Force {
            lin: self.a.mul_vec(&m.lin) + self.b.mul_vec(&m.ang),
            ang: self.b.tr_mul_vec(&m.lin) + self.d.mul_vec(&m.ang),
        }
    }

    /// `IA − U·Uᵀ·k` for the force column `U` (RBDA Table 7.1).
    #[inline(always)]
    pub(crate) fn sub_outer(&mut self, u: &Force<L, F>, k: V<L, F>) {
        let f = u.lin.scale(k);
        self.a = self.a.sub_outer(&f, &u.lin);
        self.b = self.b.sub_outer(&f, &u.ang);
        // nalgebra forms (n·nᵀ)·k: the product first, then the scale.
        let mut d = self.d.0;
        for (i, r) in d.iter_mut().enumerate() {
            for (j, x) in r.iter_mut().enumerate() {
                *x -= u.ang.0[i] * u.ang.0[j] * k;
            }
        }
        self.d = Mat3(d);
    }

    /// The inertia in frame A given `a_from_b`, the formula of
    /// [`ArticulatedInertia::transform`](crate::spatial::ArticulatedInertia::transform).
    #[inline(always)]
    pub(crate) fn transform(&self, x: &Pose<L, F>) -> Self {
        let r = &x.r;
        let p = Mat3::skew(&x.p);
        let a = r.mul(&self.a).mul_tr(r);
        let b = r.mul(&self.b).mul_tr(r);
        let d = r.mul(&self.d).mul_tr(r);
        let ap = a.mul(&p);
        let pb = p.mul(&b);
        let mut d_a = d.add(&pb).add(&pb.transpose()).sub(&p.mul(&ap)).0;
        for i in 0..3 {
            for j in i + 1..3 {
                let m = V::splat(0.5) * (d_a[i][j] + d_a[j][i]);
                d_a[i][j] = m;
                d_a[j][i] = m;
            }
        }
        Self {
            a,
            b: b.sub(&ap),
            d: Mat3(d_a),
        }
    }

    /// Entry-wise sum.
    #[inline(always)]
    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            a: self.a.add(&o.a),
            b: self.b.add(&o.b),
            d: self.d.add(&o.d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The error of `got` against libm's `want` (itself within 1 ulp): in units of the last
    /// place of `want`, or of 1 where |want| < 10⁻³ (near a zero of sin or cos the reduction's
    /// absolute error, ~10⁻²¹·n, is what counts).
    fn error(got: f64, want: f64) -> f64 {
        let scale = if want.abs() > 1e-3 { want.abs() } else { 1.0 };
        (got - want).abs() / (scale * f64::EPSILON)
    }

    fn check<const F: bool>(xs: &[f64]) -> f64 {
        let mut worst = 0.0_f64;
        for chunk in xs.chunks(4) {
            let mut lanes = [chunk[0]; 4];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let (s, c) = V::<4, F>(lanes).sin_cos();
            for k in 0..4 {
                let (ws, wc) = lanes[k].sin_cos();
                for (got, want) in [(s.0[k], ws), (c.0[k], wc)] {
                    let e = error(got, want);
                    assert!(e <= 2.0, "x = {:e}: {got:e}, libm {want:e}", lanes[k]);
                    worst = worst.max(e);
                }
            }
        }
        worst
    }

    #[test]
    fn lane_sin_cos_is_within_two_ulp_of_libm() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut xs: Vec<f64> = (0..20_000)
            .map(|k| {
                let scale = [4.0, 40.0, 1e3, 1e5][k % 4];
                rng.random_range(-scale..scale)
            })
            .collect();
        // Multiples of π/4 (the quadrant edges), tiny and signed-zero angles, the limit.
        let edges = (-400..=400).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4);
        xs.extend(edges);
        xs.extend([
            0.0,
            -0.0,
            1e-300,
            -1e-10,
            5e-324,
            SIN_COS_LIMIT,
            -SIN_COS_LIMIT,
        ]);
        assert!(check::<true>(&xs) > 0.0, "the comparison ran");
        check::<false>(&xs);
    }

    #[test]
    fn lane_sin_cos_sends_far_and_non_finite_angles_to_libm() {
        let xs = [1.5e5, -3e9, 1e300, 0.3, f64::MAX, -1e17, 2.0, 1e22];
        check::<true>(&xs);
        let (s, c) = V::<4, true>([f64::NAN, f64::INFINITY, 1.0, -f64::INFINITY]).sin_cos();
        assert!(s.0[0].is_nan() && c.0[1].is_nan() && s.0[3].is_nan());
        let (ws, wc) = 1.0_f64.sin_cos();
        assert!(error(s.0[2], ws) <= 2.0 && error(c.0[2], wc) <= 2.0);
    }
}
