//! Multi-joint synchronisation of point-to-point laws (B&M §3.8; Siciliano et al. 2009,
//! §4.2): every joint finishes at the same time, the smallest duration that **every** joint can
//! take exactly, and each joint's law is recomputed for that duration.
//!
//! - A joint's feasible durations are a set of intervals: `[T_min, ∞)` for rest-to-rest
//!   moves, possibly bounded or with gaps when boundary velocities are not zero
//!   ([`DoubleS::feasible_durations`]). The common duration is the smallest start of an
//!   interval (or the largest minimum time, or the requested duration) that lies in every
//!   joint's set, so it can exceed every joint's own minimum time.
//! - Those sets are exact for the double-S family, whose transitions run at the limits; gentler
//!   jerk-limited motions can take some durations inside its gaps. With
//!   [`SyncOptions::reversal`] allowed, double-S joints with boundary velocities are therefore
//!   planned over **all** jerk-limited motions by the state-to-state generator [`super::otg`]
//!   (zero boundary accelerations, [`JointLaw::Jerk`]): the common duration is then the
//!   smallest one every joint can take by any such motion (Ruckig's time synchronisation,
//!   tested against it), and a prescribed duration is met whenever every joint can take it.
//!   Trapezoidal joints (no jerk limit) take the reversing laws of [`DoubleS`].
//! - Trapezoidal and double-S joints are stretched keeping their acceleration at the limit
//!   (lowest cruise velocity that meets the duration); polynomial laws simply take the common
//!   duration (and are checked against the limits at it).
//! - **Phase synchronisation** (rest-to-rest only): all joints follow one normalised law
//!   `q_i(t) = q₀ᵢ + Δqᵢ σ(t)`, so the motion is a straight line in joint space. It is
//!   obtained exactly by planning each joint with its limits scaled to the common normalised
//!   ones, `v_i = |Δqᵢ| min_k(v_max,k/|Δq_k|)` (and likewise for acceleration and jerk).

use super::double_s::{DoubleS, Move, Reversal};
use super::otg::{JerkProfile, KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory};
use super::polynomial::{PolyKind, Polynomial};
use super::trapezoidal::Trapezoidal;
use super::{JointLaws, Limits, Point, TimingLaw};
use crate::error::{check_len, Error, Result};

/// Which point-to-point law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawKind {
    /// Cubic polynomial (positions and velocities at the ends).
    Cubic,
    /// Quintic polynomial (plus zero boundary accelerations).
    Quintic,
    /// 7th-order polynomial (plus zero boundary jerks).
    Septic,
    /// Trapezoidal velocity.
    Trapezoidal,
    /// Double-S (jerk-limited).
    DoubleS,
}

/// One joint's law, of any of the [`LawKind`]s.
#[derive(Clone, Debug, PartialEq)]
pub enum JointLaw {
    /// A polynomial law.
    Polynomial(Polynomial),
    /// A trapezoidal law.
    Trapezoidal(Trapezoidal),
    /// A double-S law.
    DoubleS(DoubleS),
    /// A jerk-limited motion of the state-to-state generator ([`super::otg`]), used for
    /// synchronised double-S joints with boundary velocities when reversal is allowed.
    Jerk(Box<JerkProfile>),
}

impl TimingLaw for JointLaw {
    fn duration(&self) -> f64 {
        match self {
            JointLaw::Polynomial(l) => l.duration(),
            JointLaw::Trapezoidal(l) => l.duration(),
            JointLaw::DoubleS(l) => l.duration(),
            JointLaw::Jerk(l) => l.duration(),
        }
    }

    fn eval(&self, t: f64) -> Point {
        match self {
            JointLaw::Polynomial(l) => l.eval(t),
            JointLaw::Trapezoidal(l) => l.eval(t),
            JointLaw::DoubleS(l) => l.eval(t),
            JointLaw::Jerk(l) => {
                let [q, qd, qdd, qddd] = l.eval(t);
                Point { q, qd, qdd, qddd }
            }
        }
    }
}

/// Options of [`synchronise`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SyncOptions {
    /// A prescribed duration (s); `None` for the minimum common time.
    pub duration: Option<f64>,
    /// Phase synchronisation (rest-to-rest moves only).
    pub phase: bool,
    /// Whether joints with boundary velocities may move against their displacement
    /// ([`Reversal`]; module docs).
    pub reversal: Reversal,
}

fn poly_kind(kind: LawKind) -> Option<PolyKind> {
    match kind {
        LawKind::Cubic => Some(PolyKind::Cubic),
        LawKind::Quintic => Some(PolyKind::Quintic),
        LawKind::Septic => Some(PolyKind::Septic),
        _ => None,
    }
}

fn is_rest(m: &Move) -> bool {
    m.v0 == 0.0 && m.v1 == 0.0
}

fn joint_err(k: usize, e: Error) -> Error {
    match e {
        Error::Infeasible { bound, why } => {
            Error::infeasible(bound, format!("joint {}: {why}", k + 1))
        }
        Error::InvalidArgument { what, why } => {
            Error::invalid(format!("joint {}: {what}", k + 1), why)
        }
        other => other,
    }
}

/// Plans one law per joint, all of one duration. `limits` has one entry per joint.
/// Polynomial laws without a prescribed duration need at least one finite limit per joint.
pub fn synchronise(
    kind: LawKind,
    moves: &[Move],
    limits: &[Limits],
    options: SyncOptions,
) -> Result<JointLaws<JointLaw>> {
    let n = moves.len();
    check_len("limits", limits.len(), n)?;
    if n == 0 {
        return Err(Error::invalid("moves", "at least one joint is needed"));
    }
    let mut limits = limits.to_vec();
    if options.phase {
        if let Some(k) = moves.iter().position(|m| !is_rest(m)) {
            return Err(Error::invalid(
                format!("joint {}", k + 1),
                "phase synchronisation needs rest-to-rest moves (zero v0 and v1)",
            ));
        }
        let scale = |f: &dyn Fn(&Limits) -> f64| -> f64 {
            moves
                .iter()
                .zip(&limits)
                .filter(|(m, _)| m.q1 != m.q0)
                .map(|(m, l)| f(l) / (m.q1 - m.q0).abs())
                .fold(f64::INFINITY, f64::min)
        };
        let (sv, sa, sj) = (
            scale(&|l| l.velocity),
            scale(&|l| l.acceleration),
            scale(&|l| l.jerk),
        );
        for (m, l) in moves.iter().zip(limits.iter_mut()) {
            let h = (m.q1 - m.q0).abs();
            if h > 0.0 {
                *l = Limits::new(h * sv, h * sa, h * sj);
            }
        }
    }
    if let Some(pk) = poly_kind(kind) {
        return sync_poly(pk, moves, &limits, options.duration);
    }
    if kind == LawKind::DoubleS
        && options.reversal == Reversal::Allowed
        && !moves.iter().all(is_rest)
        && limits.iter().all(|l| l.jerk.is_finite())
    {
        return sync_otg(moves, &limits, options.duration);
    }
    if let (LawKind::Trapezoidal, Some(t)) = (kind, options.duration) {
        if moves.iter().all(is_rest) {
            // Duration and acceleration given: Siciliano eq. 4.9 names the failing bound.
            let mut laws = Vec::with_capacity(n);
            for (k, (m, l)) in moves.iter().zip(&limits).enumerate() {
                let law = Trapezoidal::with_duration_acceleration(m.q0, m.q1, t, l.acceleration)
                    .map_err(|e| joint_err(k, e))?;
                if law.cruise_velocity().abs() > l.velocity * (1.0 + 1e-12) {
                    return Err(Error::infeasible(
                        "velocity",
                        format!(
                            "joint {}: in {t} s with |q̈| = {} the cruise velocity is {}, above the \
                             limit {}",
                            k + 1,
                            l.acceleration,
                            law.cruise_velocity().abs(),
                            l.velocity
                        ),
                    ));
                }
                laws.push(JointLaw::Trapezoidal(law));
            }
            return Ok(JointLaws { laws });
        }
    }
    // Feasible duration sets.
    let mut sets = Vec::with_capacity(n);
    for (k, (m, l)) in moves.iter().zip(&limits).enumerate() {
        let lim = law_limits(kind, l);
        let set = if is_rest(m) {
            let t = match kind {
                LawKind::Trapezoidal => {
                    Trapezoidal::min_time(m.q0, m.q1, lim.velocity, lim.acceleration)
                        .map(|l| l.duration())
                }
                _ => DoubleS::min_time(*m, lim).map(|l| l.duration()),
            }
            .map_err(|e| joint_err(k, e))?;
            vec![(t, f64::INFINITY)]
        } else {
            DoubleS::feasible_durations_with(*m, lim, options.reversal)
                .map_err(|e| joint_err(k, e))?
        };
        sets.push(set);
    }
    let lower = sets
        .iter()
        .map(|s| s[0].0)
        .fold(options.duration.unwrap_or(0.0), f64::max);
    let t = match options.duration {
        Some(d) => {
            if let Some(k) = sets.iter().position(|s| !contains(s, d)) {
                return Err(Error::infeasible(
                    "duration",
                    format!(
                        "joint {} cannot take {d} s (its feasible durations start at {} s)",
                        k + 1,
                        sets[k][0].0
                    ),
                ));
            }
            d
        }
        None => {
            let mut cands: Vec<f64> = sets
                .iter()
                .flatten()
                .map(|iv| iv.0)
                .filter(|&t| t >= lower)
                .collect();
            cands.push(lower);
            cands.sort_by(f64::total_cmp);
            *cands
                .iter()
                .find(|&&t| sets.iter().all(|s| contains(s, t)))
                .ok_or_else(|| {
                    Error::infeasible(
                        "duration",
                        "the joints' feasible durations have no common value",
                    )
                })?
        }
    };
    let mut laws = Vec::with_capacity(n);
    for (k, (m, l)) in moves.iter().zip(&limits).enumerate() {
        let lim = law_limits(kind, l);
        let law = match kind {
            // Every move has zero length: valid moves of duration 0, the minimum-time laws.
            LawKind::Trapezoidal if t == 0.0 => {
                Trapezoidal::min_time(m.q0, m.q1, lim.velocity, lim.acceleration)
                    .map(JointLaw::Trapezoidal)
            }
            _ if t == 0.0 => DoubleS::min_time(*m, lim).map(JointLaw::DoubleS),
            LawKind::Trapezoidal if is_rest(m) => {
                Trapezoidal::with_duration_acceleration(m.q0, m.q1, t, lim.acceleration)
                    .map(JointLaw::Trapezoidal)
            }
            LawKind::Trapezoidal => DoubleS::plan(*m, lim, Some(t), options.reversal)
                .map(|l| JointLaw::Trapezoidal(Trapezoidal::from_double_s(l))),
            _ => DoubleS::plan(*m, lim, Some(t), options.reversal).map(JointLaw::DoubleS),
        }
        .map_err(|e| joint_err(k, e))?;
        laws.push(law);
    }
    Ok(JointLaws { laws })
}

/// Double-S joints with boundary velocities and reversal allowed: the time-synchronised
/// jerk-limited motion of [`super::otg`] (zero boundary accelerations), whose durations are
/// every joint's exact feasible set over all jerk-limited motions (Ruckig's blocked intervals).
fn sync_otg(
    moves: &[Move],
    limits: &[Limits],
    duration: Option<f64>,
) -> Result<JointLaws<JointLaw>> {
    let n = moves.len();
    for (k, (m, l)) in moves.iter().zip(limits).enumerate() {
        m.validate(l).map_err(|e| joint_err(k, e))?;
    }
    let state = |q: fn(&Move) -> f64, v: fn(&Move) -> f64| KinematicState {
        position: moves.iter().map(q).collect(),
        velocity: moves.iter().map(v).collect(),
        acceleration: vec![0.0; n],
    };
    let input = OtgInput {
        current: state(|m| m.q0, |m| m.v0),
        target: state(|m| m.q1, |m| m.v1),
        max_velocity: limits.iter().map(|l| l.velocity).collect(),
        max_acceleration: limits.iter().map(|l| l.acceleration).collect(),
        max_jerk: limits.iter().map(|l| l.jerk).collect(),
        minimum_duration: duration,
        ..OtgInput::default()
    };
    let mut traj = OtgTrajectory::new(n);
    if let OtgStatus::Failed { joint } = Otg::new(n).calculate(&input, &mut traj)? {
        return Err(Error::infeasible(
            "duration",
            format!(
                "joint {}: the jerk-limited planner failed numerically",
                joint + 1
            ),
        ));
    }
    if let Some(d) = duration {
        if traj.duration > d * (1.0 + 1e-12) {
            return Err(Error::infeasible(
                "duration",
                format!(
                    "the joints cannot all take {d} s; the next common duration is {} s",
                    traj.duration
                ),
            ));
        }
    }
    Ok(JointLaws {
        laws: traj
            .profiles
            .into_iter()
            .map(|p| JointLaw::Jerk(Box::new(p)))
            .collect(),
    })
}

fn law_limits(kind: LawKind, l: &Limits) -> Limits {
    match kind {
        LawKind::Trapezoidal => Limits::new(l.velocity, l.acceleration, f64::INFINITY),
        _ => *l,
    }
}

/// Whether `t` lies in one of the intervals (relative tolerance 1e-12).
fn contains(set: &[(f64, f64)], t: f64) -> bool {
    let tol = 1e-12 * t.max(1.0);
    set.iter().any(|&(a, b)| t >= a - tol && t <= b + tol)
}

fn sync_poly(
    kind: PolyKind,
    moves: &[Move],
    limits: &[Limits],
    duration: Option<f64>,
) -> Result<JointLaws<JointLaw>> {
    let point = |q: f64, v: f64| Point {
        q,
        qd: v,
        qdd: 0.0,
        qddd: 0.0,
    };
    let t = match duration {
        Some(d) => d,
        None => {
            let mut t: f64 = 0.0;
            for (k, (m, l)) in moves.iter().zip(limits).enumerate() {
                if m.q0 == m.q1 && is_rest(m) {
                    continue;
                }
                let law = Polynomial::min_time(kind, point(m.q0, m.v0), point(m.q1, m.v1), *l)
                    .map_err(|e| joint_err(k, e))?;
                t = t.max(law.duration());
            }
            // Every move has zero length: a valid move of duration 0.
            t
        }
    };
    let mut laws = Vec::with_capacity(moves.len());
    for (k, (m, l)) in moves.iter().zip(limits).enumerate() {
        let law = Polynomial::new(kind, point(m.q0, m.v0), point(m.q1, m.v1), t)
            .map_err(|e| joint_err(k, e))?;
        let p = law.peaks();
        let tol = 1.0 + 1e-9;
        for (peak, lim, name) in [
            (p[0], l.velocity, "velocity"),
            (p[1], l.acceleration, "acceleration"),
            (p[2], l.jerk, "jerk"),
        ] {
            if peak > lim * tol {
                return Err(Error::infeasible(
                    name,
                    format!(
                        "joint {}: the {} polynomial of {t} s peaks at {peak}, above the limit {lim}",
                        k + 1,
                        match kind {
                            PolyKind::Cubic => "cubic",
                            PolyKind::Quintic => "quintic",
                            PolyKind::Septic => "7th-order",
                        }
                    ),
                ));
            }
        }
        laws.push(JointLaw::Polynomial(law));
    }
    Ok(JointLaws { laws })
}
