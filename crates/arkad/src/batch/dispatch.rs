//! The run-time choice of instruction set and lane count, and the scratch of one group of
//! configurations for each.
//!
//! Every kernel is written once, generic over the lane count `L` and the fused-multiply-add
//! flag `F` ([`Kernel::run`], `#[inline(always)]` down to the last lane operation), and
//! instantiated inside one `#[target_feature]` function per instruction set, so that LLVM
//! compiles the whole kernel with that set: `avx512f` (8 lanes, zmm), `avx2,fma` (4 lanes,
//! ymm with `vfmadd`), and the portable instantiation (4 lanes of whatever the target's
//! baseline vectorises to). `is_x86_feature_detected!` decides which may run; a crate built
//! with `-C target-cpu=native` needs no other change.

use super::lane::{Articulated, Force, Inertia, Motion, Pose, V};
use super::{Consts, Io};
use crate::error::Result;

/// An instruction set the batched kernels run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Isa {
    /// Plain 4-lane arrays without fused multiply-add: any machine, any target.
    Portable,
    /// x86-64 AVX2 with FMA: 4 lanes in ymm registers.
    Avx2,
    /// x86-64 AVX-512F: 8 lanes in zmm registers.
    Avx512,
}

impl Isa {
    /// The best instruction set this machine supports.
    pub fn detect() -> Self {
        [Isa::Avx512, Isa::Avx2]
            .into_iter()
            .find(|isa| isa.is_supported())
            .unwrap_or(Isa::Portable)
    }

    /// Every instruction set this machine supports, the portable one first.
    pub fn supported() -> impl Iterator<Item = Isa> {
        [Isa::Portable, Isa::Avx2, Isa::Avx512]
            .into_iter()
            .filter(|isa| isa.is_supported())
    }

    /// Whether this machine can run it.
    pub fn is_supported(self) -> bool {
        match self {
            Isa::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Configurations computed together.
    pub fn lanes(self) -> usize {
        match self {
            Isa::Portable | Isa::Avx2 => 4,
            Isa::Avx512 => 8,
        }
    }

    /// `"portable"`, `"avx2"` or `"avx512"`.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Portable => "portable",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }
}

/// The scratch of one group of `L` configurations, one entry per joint (`out`: the lanes of
/// one result row, nq × nq for CRBA).
#[derive(Debug, Clone)]
pub(crate) struct Block<const L: usize, const F: bool> {
    /// Joint values `m_i·q[k_i] + o_i`.
    pub(crate) theta: Vec<V<L, F>>,
    /// Joint rates `m_i·q̇[k_i]`.
    pub(crate) qd: Vec<V<L, F>>,
    /// Joint accelerations (rnea) or joint torques (aba).
    pub(crate) third: Vec<V<L, F>>,
    /// `parent_from_child(q_i)`.
    pub(crate) x: Vec<Pose<L, F>>,
    /// `world_from_joint`.
    pub(crate) world: Vec<Pose<L, F>>,
    /// `world_from_ee` (fk): stored before its lanes are scattered, so that LLVM's
    /// vectoriser, which starts from consecutive stores, keeps its product in vector registers.
    pub(crate) ee: Pose<L, F>,
    /// Body velocities.
    pub(crate) v: Vec<Motion<L, F>>,
    /// Body accelerations.
    pub(crate) a: Vec<Motion<L, F>>,
    /// Body forces, then bias forces `pA` (aba).
    pub(crate) f: Vec<Force<L, F>>,
    /// Velocity-product accelerations `c_i` (aba).
    pub(crate) c: Vec<Motion<L, F>>,
    /// Composite inertias (crba).
    pub(crate) inertia: Vec<Inertia<L, F>>,
    /// Articulated inertias (aba).
    pub(crate) ia: Vec<Articulated<L, F>>,
    /// `U_i = IA_i·S_i` (aba).
    pub(crate) u_force: Vec<Force<L, F>>,
    /// `D_i` (aba).
    pub(crate) d: Vec<V<L, F>>,
    /// `u_i` (aba), joint torques (rnea).
    pub(crate) u: Vec<V<L, F>>,
    /// One result row per lane: 6 × nq (Jacobian), nq (rnea, aba), nq × nq (crba).
    pub(crate) out: Vec<V<L, F>>,
}

impl<const L: usize, const F: bool> Block<L, F> {
    fn new(njoints: usize, nq: usize) -> Self {
        let n = njoints;
        Self {
            theta: vec![V::zero(); n],
            qd: vec![V::zero(); n],
            third: vec![V::zero(); n],
            x: vec![Pose::identity(); n],
            world: vec![Pose::identity(); n],
            ee: Pose::identity(),
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            c: vec![Motion::zero(); n],
            inertia: vec![Inertia::splat(&Default::default()); n],
            ia: vec![Articulated::from_rigid(&Inertia::splat(&Default::default())); n],
            u_force: vec![Force::zero(); n],
            d: vec![V::zero(); n],
            u: vec![V::zero(); n],
            out: vec![V::zero(); 6 * nq],
        }
    }

    fn reserve_square(&mut self, nq: usize) {
        if self.out.len() < nq * nq {
            self.out.resize(nq * nq, V::zero());
        }
    }
}

/// The scratch of the instruction set a [`BatchData`](super::BatchData) runs on: on the AVX
/// paths one block for the kernels that fuse multiply-adds and one for those that keep the
/// single call's rounding ([`Kernel::FUSED`]).
// Made once per `BatchData` and never moved in a hot path: the size of a variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub(crate) enum Scratch {
    Portable(Block<4, false>),
    Avx2 {
        fused: Block<4, true>,
        plain: Block<4, false>,
    },
    Avx512 {
        fused: Block<8, true>,
        plain: Block<8, false>,
    },
}

impl Scratch {
    pub(crate) fn new(isa: Isa, njoints: usize, nq: usize) -> Self {
        let (n, q) = (njoints, nq);
        match isa {
            Isa::Portable => Scratch::Portable(Block::new(n, q)),
            Isa::Avx2 => Scratch::Avx2 {
                fused: Block::new(n, q),
                plain: Block::new(n, q),
            },
            Isa::Avx512 => Scratch::Avx512 {
                fused: Block::new(n, q),
                plain: Block::new(n, q),
            },
        }
    }

    pub(crate) fn reserve_square(&mut self, nq: usize) {
        match self {
            Scratch::Portable(b) => b.reserve_square(nq),
            Scratch::Avx2 { fused, plain } => {
                fused.reserve_square(nq);
                plain.reserve_square(nq);
            }
            Scratch::Avx512 { fused, plain } => {
                fused.reserve_square(nq);
                plain.reserve_square(nq);
            }
        }
    }
}

/// A batched kernel: every group of `L` configurations of `io`, written once for every lane
/// count. Implementations are `#[inline(always)]`, so that they take the instruction set of
/// the wrapper they are instantiated in.
pub(crate) trait Kernel {
    /// Whether the AVX paths fuse multiply-adds. The ABA does not: its q̈ amplifies any change
    /// of rounding by up to cond(M) (1e5 on the Puma 560's rigid bodies), so it keeps the
    /// single call's products and sums to stay within 1e-13 of it.
    const FUSED: bool = true;

    /// Computes all of `io`'s configurations.
    fn run<const L: usize, const F: bool>(
        c: &Consts,
        s: &mut Block<L, F>,
        io: &mut Io,
    ) -> Result<()>;
}

/// Runs `K` on the scratch's instruction set.
pub(crate) fn run<K: Kernel>(c: &Consts, s: &mut Scratch, io: &mut Io) -> Result<()> {
    match s {
        Scratch::Portable(b) => K::run(c, b, io),
        // SAFETY (the AVX arms): a `Scratch::Avx2` or `Scratch::Avx512` is made only by
        // `BatchData::build` for that `Isa`, which `Isa::detect` and `BatchData::with_isa`
        // choose only when the CPU has the features the wrapper enables.
        #[cfg(target_arch = "x86_64")]
        Scratch::Avx2 { fused, plain } => unsafe {
            if K::FUSED {
                avx2::<K, true>(c, fused, io)
            } else {
                avx2::<K, false>(c, plain, io)
            }
        },
        #[cfg(target_arch = "x86_64")]
        Scratch::Avx512 { fused, plain } => unsafe {
            if K::FUSED {
                avx512::<K, true>(c, fused, io)
            } else {
                avx512::<K, false>(c, plain, io)
            }
        },
        #[cfg(not(target_arch = "x86_64"))]
        _ => unreachable!("only the portable instruction set is supported off x86-64"),
    }
}

/// `K` compiled for AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn avx2<K: Kernel, const F: bool>(c: &Consts, s: &mut Block<4, F>, io: &mut Io) -> Result<()> {
    K::run(c, s, io)
}

/// `K` compiled for AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn avx512<K: Kernel, const F: bool>(c: &Consts, s: &mut Block<8, F>, io: &mut Io) -> Result<()> {
    K::run(c, s, io)
}
