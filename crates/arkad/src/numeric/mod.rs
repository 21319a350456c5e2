//! General numerics used by several layers, kept crate-private: they are means, not part of
//! arkad's robotics API.
//!
//! | file | what | used by |
//! |---|---|---|
//! | [`polynomial`] | univariate complex polynomials: evaluation, interpolation on a circle, all roots (Aberth-Ehrlich) | Stewart elimination, Pieper's decoupling |
//! | [`homotopy`] | polynomial continuation: predictor-corrector path tracking in ℂⁿ | Stewart continuation |
//! | [`series_tracker`] | path tracking with a Taylor-series predictor, for homotopies quadratic in `x` | Stewart assembly solver |
//! | [`box_qp`] | the bounded damped-least-squares step: a small active-set QP | numeric IK |
//! | [`sincos`] | sines and cosines of a block of joint angles at once (fdlibm's kernels) | the kinematics and dynamics passes |

pub(crate) mod box_qp;
pub(crate) mod homotopy;
pub(crate) mod polynomial;
pub(crate) mod series_tracker;
pub(crate) mod sincos;

/// Complex double, the scalar of the polynomial and homotopy code.
pub(crate) type C64 = nalgebra::Complex<f64>;
