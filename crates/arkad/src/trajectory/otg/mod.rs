//! Time-optimal, jerk-limited, state-to-state motion of n joints, time-synchronised: the
//! problem Ruckig solves (Berscheid & Kröger 2021, "Jerk-limited real-time trajectory
//! generation with arbitrary target states", RSS).
//!
//! From a current state (position, velocity, acceleration per joint) to a target state, under
//! per-joint limits `|q̇| ≤ v_max`, `|q̈| ≤ a_max`, `|q⃛| ≤ j_max`, every joint arrives at the
//! same time, the smallest time that every joint can meet **exactly**.
//!
//! # Method (arkad's own, see [`extremal`])
//!
//! 1. **Brake** ([`brake`]): a joint whose current state will inevitably break a limit first
//!    brakes with the full jerk, as Ruckig does; the reported duration includes it.
//! 2. **Feasible durations per joint**: for a fixed duration `T` the reachable displacements
//!    form an interval `[D_min(T), D_max(T)]` (the constraint set is convex), so the durations a
//!    joint can take are `{T : D_min(T) ≤ Δp ≤ D_max(T)}`: a minimum time and up to two gaps
//!    (blocked intervals). `D_max(T)` is a seven-segment bang-bang profile computed in closed
//!    form; its crossings with `Δp` are found by Newton's method on its closed-form slope,
//!    safeguarded by bisection, and the crossings of both bounds, sorted, switch the
//!    feasibility on and off. A joint at rest at both ends takes the closed form of [`rest`]
//!    instead (no gap, the minimum time and the profile as roots of a quadratic or a cubic).
//! 3. **Synchronisation**: the smallest candidate (a joint's minimum time or the end of a gap)
//!    that no joint blocks.
//! 4. **Profiles at that duration**: each joint's motion is `λ·(D_max profile) + (1−λ)·(D_min
//!    profile)` with `λ` chosen for the exact displacement. Both profiles meet the boundary
//!    velocity and acceleration and every limit, so their convex combination does too.
//!
//! # Modes (Ruckig's, issue 19)
//!
//! * [`Synchronization::None`]: every joint takes its own minimum-time profile; the duration is
//!   the longest one.
//! * [`Synchronization::Phase`]: at the duration of step 3, when the boundary vectors are
//!   collinear, the limiting joint's profile scaled per joint (straight-line motion, see
//!   [`phase`]); otherwise as time synchronisation.
//! * [`ControlInterface::Velocity`]: only the target velocity and acceleration count, the
//!   velocity is unlimited; the same steps on a three-segment acceleration profile
//!   ([`velocity`]).
//! * [`OtgInput::enabled`]: a disabled joint keeps its current motion and blocks nothing.
//!
//! Calculation allocates nothing once the [`Otg`] and the [`OtgTrajectory`] are built for the
//! joint count.

pub mod brake;
pub mod extremal;
pub mod phase;
pub mod profile;
pub mod rest;
pub mod velocity;

use crate::error::{check_len, Error, Result};
use brake::Brake;
use extremal::{Edge, Uddu, PATTERN};
pub use profile::{JerkProfile, MAX_SEGMENTS};

/// Position, velocity and acceleration of every joint.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct KinematicState {
    /// Positions (rad or m).
    pub position: Vec<f64>,
    /// Velocities (rad/s or m/s).
    pub velocity: Vec<f64>,
    /// Accelerations (rad/s² or m/s²).
    pub acceleration: Vec<f64>,
}

impl KinematicState {
    /// The state at rest at `position`.
    pub fn at_rest(position: Vec<f64>) -> Self {
        let n = position.len();
        Self {
            position,
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
        }
    }
}

/// The limits the generator accepts, `[1e-6, 1e6]` in SI units (m or rad per s, s², s³): the
/// root finders' tolerances are set for robot scales, and far outside them the answers lose
/// every digit (limits of 1e50 gave a duration of exactly 0 instead of ≈ 7e-17 s, 1e300 a
/// numerical failure). Rescale the problem's units to stay inside (mm instead of m, …).
pub const OTG_LIMIT_RANGE: [f64; 2] = [1e-6, 1e6];

/// How the joints' motions are tied together in time (Ruckig's `Synchronization`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Synchronization {
    /// Every joint arrives at the same time, the smallest that every joint can take.
    #[default]
    Time,
    /// As `Time`, and when the boundary vectors are collinear every joint follows the limiting
    /// joint's profile scaled (a straight line in joint space, see [`phase`]); otherwise time.
    Phase,
    /// Every joint follows its own time-optimal profile; the duration is the longest.
    None,
}

/// What the target prescribes (Ruckig's `ControlInterface`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ControlInterface {
    /// Target position, velocity and acceleration, velocity limited.
    #[default]
    Position,
    /// Target velocity and acceleration only: the target position is ignored and the velocity
    /// is not limited (see [`velocity`]).
    Velocity,
}

/// The input of one OTG calculation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OtgInput {
    /// Where the joints are now. Its velocity and acceleration may violate the limits (then a
    /// brake phase comes first).
    pub current: KinematicState,
    /// Where they must arrive; must be within the limits, including the velocity the target
    /// acceleration implies (`v_f ∓ a_f|a_f|/(2 j_max)` within `±v_max`).
    pub target: KinematicState,
    /// Velocity limit per joint, within [`OTG_LIMIT_RANGE`].
    pub max_velocity: Vec<f64>,
    /// Acceleration limit per joint, within [`OTG_LIMIT_RANGE`].
    pub max_acceleration: Vec<f64>,
    /// Jerk limit per joint, within [`OTG_LIMIT_RANGE`].
    pub max_jerk: Vec<f64>,
    /// A lower bound on the duration (Ruckig's `minimum_duration`): the result is the smallest
    /// duration at least this long that every joint can take. `None` for the time optimum.
    pub minimum_duration: Option<f64>,
    /// How the joints are synchronised (default [`Synchronization::Time`]).
    pub synchronization: Synchronization,
    /// Position or velocity targets (default [`ControlInterface::Position`]).
    pub control_interface: ControlInterface,
    /// Which joints are planned; empty (the default) means all. A disabled joint takes no part
    /// in the synchronisation and continues from its current state with its current
    /// acceleration and zero jerk, as in Ruckig; its target is not checked against the limits.
    pub enabled: Vec<bool>,
}

impl OtgInput {
    /// Number of joints (the length of `current.position`).
    pub fn dofs(&self) -> usize {
        self.current.position.len()
    }

    /// Whether joint `k` is planned ([`Self::enabled`] empty means all).
    pub fn is_enabled(&self, k: usize) -> bool {
        self.enabled.get(k).copied().unwrap_or(true)
    }

    /// Checks sizes, finiteness, positive limits and a target within the limits. Errors name
    /// the joint (1-based) and the limit.
    pub fn validate(&self) -> Result<()> {
        let n = self.dofs();
        check_len("current.velocity", self.current.velocity.len(), n)?;
        check_len("current.acceleration", self.current.acceleration.len(), n)?;
        check_len("target.position", self.target.position.len(), n)?;
        check_len("target.velocity", self.target.velocity.len(), n)?;
        check_len("target.acceleration", self.target.acceleration.len(), n)?;
        check_len("max_velocity", self.max_velocity.len(), n)?;
        check_len("max_acceleration", self.max_acceleration.len(), n)?;
        check_len("max_jerk", self.max_jerk.len(), n)?;
        if !self.enabled.is_empty() {
            check_len("enabled", self.enabled.len(), n)?;
        }
        if let Some(t) = self.minimum_duration {
            if !(t.is_finite() && t >= 0.0) {
                return Err(Error::invalid(
                    "minimum_duration",
                    format!("{t} (must be finite and ≥ 0)"),
                ));
            }
        }
        for k in 0..n {
            let joint = || format!("joint {}", k + 1);
            for (name, v) in [
                ("max_velocity", self.max_velocity[k]),
                ("max_acceleration", self.max_acceleration[k]),
                ("max_jerk", self.max_jerk[k]),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::invalid(
                        joint(),
                        format!("{name} is {v} (must be finite and > 0)"),
                    ));
                }
                let [lo, hi] = OTG_LIMIT_RANGE;
                if !(lo..=hi).contains(&v) {
                    return Err(Error::invalid(
                        joint(),
                        format!(
                            "{name} is {v}, outside the range [{lo:e}, {hi:e}] the generator \
                             accepts (rescale the units)"
                        ),
                    ));
                }
            }
            for (name, v) in [
                ("current position", self.current.position[k]),
                ("current velocity", self.current.velocity[k]),
                ("current acceleration", self.current.acceleration[k]),
                ("target position", self.target.position[k]),
                ("target velocity", self.target.velocity[k]),
                ("target acceleration", self.target.acceleration[k]),
            ] {
                if !v.is_finite() {
                    return Err(Error::invalid(
                        joint(),
                        format!("{name} is {v} (must be finite)"),
                    ));
                }
            }
            let (vm, am, jm) = (
                self.max_velocity[k],
                self.max_acceleration[k],
                self.max_jerk[k],
            );
            let (vf, af) = (self.target.velocity[k], self.target.acceleration[k]);
            if !self.is_enabled(k) {
                continue;
            }
            if af.abs() > am {
                return Err(Error::invalid(
                    joint(),
                    format!("target acceleration {af} exceeds max_acceleration {am}"),
                ));
            }
            if self.control_interface == ControlInterface::Velocity {
                continue;
            }
            if vf.abs() > vm {
                return Err(Error::invalid(
                    joint(),
                    format!("target velocity {vf} exceeds max_velocity {vm}"),
                ));
            }
            // Arriving with acceleration a_f, the velocity was v_f − a_f|a_f|/(2j) when the
            // acceleration was zero.
            let before = vf - af * af.abs() / (2.0 * jm);
            if before.abs() > vm {
                return Err(Error::invalid(
                    joint(),
                    format!(
                        "target state (velocity {vf}, acceleration {af}) needs a velocity {before} \
                         beyond max_velocity {vm} just before arrival (with max_jerk {jm})"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The outcome of a calculation on valid input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OtgStatus {
    /// A synchronised trajectory was found.
    Solved,
    /// The numerics failed for this joint (0-based); the trajectory is not usable. Not expected
    /// for valid input; reported rather than hidden.
    Failed {
        /// The joint.
        joint: usize,
    },
}

/// How far a solved profile may end from its target, relative to the scale of the move: the
/// position within `FINAL_STATE_TOLERANCE · max(1, |p₀|, |p_f|)`, the velocity within
/// `FINAL_STATE_TOLERANCE · max(1, v_max)`, the acceleration within
/// `FINAL_STATE_TOLERANCE · max(1, a_max)`. The tests ask 1e-8 of every solved case, so the
/// check only turns answers that lost their digits into [`OtgStatus::Failed`].
pub const FINAL_STATE_TOLERANCE: f64 = 1e-8;

/// The first enabled joint whose profile does not end in its target state within
/// [`FINAL_STATE_TOLERANCE`] (its position is free under the velocity interface).
fn final_state_error(input: &OtgInput, out: &OtgTrajectory) -> Option<usize> {
    let tol = FINAL_STATE_TOLERANCE;
    let position_free = input.control_interface == ControlInterface::Velocity;
    (0..out.profiles.len()).find(|&k| {
        if !input.is_enabled(k) {
            return false;
        }
        // The profile's own end: without synchronisation a joint may finish before the
        // trajectory does (and then moves on with its final acceleration).
        let [p, v, a] = out.profiles[k].end_state();
        let (p0, pf) = (input.current.position[k], input.target.position[k]);
        let position_ok = position_free || (p - pf).abs() <= tol * 1f64.max(p0.abs()).max(pf.abs());
        let velocity_ok =
            (v - input.target.velocity[k]).abs() <= tol * input.max_velocity[k].max(1.0);
        let acceleration_ok =
            (a - input.target.acceleration[k]).abs() <= tol * input.max_acceleration[k].max(1.0);
        !(position_ok && velocity_ok && acceleration_ok)
    })
}

/// The most gaps one joint's feasible durations can show here.
pub const MAX_GAPS: usize = extremal::MAX_INTERVALS - 1;

/// The durations a joint cannot take (total time, brake included): `[0, t_min)` and open
/// gaps (Ruckig finds at most two; the search here keeps up to [`MAX_GAPS`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Blocked {
    /// The joint's own minimum duration.
    pub t_min: f64,
    /// Blocked open intervals `(left, right)` above `t_min`.
    pub gaps: [(f64, f64); MAX_GAPS],
    /// How many of `gaps` are used.
    pub n_gaps: usize,
}

impl Blocked {
    /// Whether the joint cannot take the duration `t`.
    pub fn blocks(&self, t: f64) -> bool {
        t < self.t_min
            || self.gaps[..self.n_gaps]
                .iter()
                .any(|&(l, r)| t > l && t < r)
    }
}

/// A synchronised multi-joint trajectory: one [`JerkProfile`] per joint, all of the same
/// duration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OtgTrajectory {
    /// Total duration (s), brake phases included.
    pub duration: f64,
    /// Each joint's motion.
    pub profiles: Vec<JerkProfile>,
    /// Each joint's own minimum duration (what it would need alone).
    pub independent_min_durations: Vec<f64>,
    /// Each joint's brake duration (0 when none).
    pub brake_durations: Vec<f64>,
}

impl OtgTrajectory {
    /// A trajectory for `n` joints (buffers sized once).
    pub fn new(n: usize) -> Self {
        Self {
            duration: 0.0,
            profiles: vec![JerkProfile::default(); n],
            independent_min_durations: vec![0.0; n],
            brake_durations: vec![0.0; n],
        }
    }

    /// Number of joints.
    pub fn dofs(&self) -> usize {
        self.profiles.len()
    }

    /// Position, velocity, acceleration and jerk of every joint at time `t` (slices of length
    /// [`Self::dofs`]); after the end the joints continue with their final acceleration.
    pub fn eval_into(
        &self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
        qddd: &mut [f64],
    ) {
        for (k, p) in self.profiles.iter().enumerate() {
            let [a, b, c, d] = p.eval(t);
            q[k] = a;
            qd[k] = b;
            qdd[k] = c;
            qddd[k] = d;
        }
    }
}

/// What a joint does in a calculation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Mode {
    /// Disabled: it keeps its current state's motion.
    #[default]
    Off,
    /// Position interface.
    Position,
    /// Position interface from rest to rest (the closed form of [`rest`]).
    Rest,
    /// Velocity interface.
    Velocity,
}

/// Per-joint scratch of the calculation.
#[derive(Clone, Copy, Debug, Default)]
struct Joint {
    mode: Mode,
    brake: Brake,
    /// Displacement after the brake.
    dp: f64,
    edge: Option<Edge>,
    fastest: Uddu,
    blocked: Blocked,
}

/// The time-optimal trajectory generator with its workspace for a fixed joint count.
#[derive(Clone, Debug)]
pub struct Otg {
    joints: Vec<Joint>,
    ratio: Vec<f64>,
    enabled: Vec<bool>,
}

impl Otg {
    /// A generator for `n` joints.
    pub fn new(n: usize) -> Self {
        Self {
            joints: vec![Joint::default(); n],
            ratio: vec![0.0; n],
            enabled: vec![true; n],
        }
    }

    /// Number of joints.
    pub fn dofs(&self) -> usize {
        self.joints.len()
    }

    /// Solves `input` into `out` (sized by [`OtgTrajectory::new`] for the same joint count).
    /// Bad input is an `Err`; `Ok(OtgStatus::Failed)` reports a numerical failure.
    ///
    /// Every solved trajectory is checked before it is returned: each enabled joint's profile
    /// must end in its target state (see [`FINAL_STATE_TOLERANCE`]), so that a profile whose
    /// digits were lost (limits far apart within [`OTG_LIMIT_RANGE`]) is `Failed`, never a
    /// wrong answer.
    pub fn calculate(&mut self, input: &OtgInput, out: &mut OtgTrajectory) -> Result<OtgStatus> {
        let status = self.solve(input, out)?;
        if status != OtgStatus::Solved {
            return Ok(status);
        }
        // A profile's segments sum to its duration only to round-off: the trajectory lasts as
        // long as the longest, so that its state at `duration` is every profile's exact end
        // (with a jerk of 1e6 an ulp of 1000 s is 1e-7 of acceleration).
        for p in &out.profiles {
            out.duration = out.duration.max(p.duration());
        }
        Ok(match final_state_error(input, out) {
            Some(joint) => OtgStatus::Failed { joint },
            None => OtgStatus::Solved,
        })
    }

    /// [`calculate`](Self::calculate) before the check of the final state.
    fn solve(&mut self, input: &OtgInput, out: &mut OtgTrajectory) -> Result<OtgStatus> {
        let n = self.joints.len();
        check_len("current.position", input.dofs(), n)?;
        check_len("trajectory joints", out.profiles.len(), n)?;
        input.validate()?;
        for k in 0..n {
            self.enabled[k] = input.is_enabled(k);
            if let Err(joint) = self.plan_joint(input, k) {
                return Ok(OtgStatus::Failed { joint });
            }
            out.independent_min_durations[k] = self.joints[k].blocked.t_min;
            out.brake_durations[k] = self.joints[k].brake.duration();
        }
        let floor = input.minimum_duration.unwrap_or(0.0);
        if input.synchronization == Synchronization::None {
            // Each joint on its own: its minimum-time profile; the trajectory lasts as long
            // as the slowest joint (or the requested minimum).
            let longest = self
                .joints
                .iter()
                .map(|j| j.blocked.t_min)
                .fold(0.0, f64::max);
            out.duration = longest.max(floor);
            for k in 0..n {
                let t = self.joints[k].blocked.t_min;
                if let Err(joint) = self.profile_into(input, k, t, &mut out.profiles[k]) {
                    return Ok(OtgStatus::Failed { joint });
                }
            }
            return Ok(OtgStatus::Solved);
        }
        let Some((best, limiting)) = self.synchronise(input.minimum_duration) else {
            return Ok(OtgStatus::Failed { joint: 0 });
        };
        out.duration = best;
        if input.synchronization == Synchronization::Phase {
            if let Some(lim) = limiting {
                if self.phase_into(input, lim, best, out) {
                    return Ok(OtgStatus::Solved);
                }
            }
        }
        for k in 0..n {
            if let Err(joint) = self.profile_into(input, k, best, &mut out.profiles[k]) {
                return Ok(OtgStatus::Failed { joint });
            }
        }
        Ok(OtgStatus::Solved)
    }

    /// Brake, edge and blocked durations of joint `k`; `Err(k)` on a numerical failure.
    fn plan_joint(&mut self, input: &OtgInput, k: usize) -> std::result::Result<(), usize> {
        let joint = &mut self.joints[k];
        if !input.is_enabled(k) {
            *joint = Joint::default();
            return Ok(());
        }
        let (vm, am, jm) = (
            input.max_velocity[k],
            input.max_acceleration[k],
            input.max_jerk[k],
        );
        let (p0, v0, a0) = (
            input.current.position[k],
            input.current.velocity[k],
            input.current.acceleration[k],
        );
        let velocity = input.control_interface == ControlInterface::Velocity;
        let b = if velocity {
            velocity::brake(a0, am, jm)
        } else {
            brake::brake(v0, a0, vm, am, jm)
        };
        let (mut p, mut v, mut a) = (p0, v0, a0);
        for &(tau, jerk) in &b.segments {
            if tau > 0.0 {
                (p, v, a) = profile::integrate(tau, p, v, a, jerk);
            }
        }
        let edge = Edge {
            v0: v,
            a0: a,
            vf: input.target.velocity[k],
            af: input.target.acceleration[k],
            v: vm,
            a: am,
            j: jm,
        };
        joint.brake = b;
        joint.edge = Some(edge);
        let mut blocked = if velocity {
            joint.mode = Mode::Velocity;
            joint.dp = 0.0;
            velocity::blocked(&edge)
        } else if v == 0.0 && a == 0.0 && edge.vf == 0.0 && edge.af == 0.0 {
            joint.mode = Mode::Rest;
            joint.dp = input.target.position[k] - p;
            Blocked {
                t_min: rest::min_time(joint.dp, vm, am, jm),
                ..Blocked::default()
            }
        } else {
            joint.mode = Mode::Position;
            joint.dp = input.target.position[k] - p;
            let (fastest, blocked) = feasible_durations(&edge, joint.dp).ok_or(k)?;
            joint.fastest = fastest;
            blocked
        };
        let tb = b.duration();
        blocked.t_min += tb;
        for g in blocked.gaps.iter_mut() {
            g.0 += tb;
            g.1 += tb;
        }
        joint.blocked = blocked;
        Ok(())
    }

    /// The smallest candidate duration (an enabled joint's minimum, the end of a gap, or the
    /// requested minimum) not below the requested minimum that no joint blocks, and the joint
    /// whose candidate it is (`None` for the requested minimum).
    fn synchronise(&self, minimum: Option<f64>) -> Option<(f64, Option<usize>)> {
        let floor = minimum.unwrap_or(0.0);
        let free = |t: f64| self.joints.iter().all(|jt| !jt.blocked.blocks(t));
        let mut best = (f64::INFINITY, None);
        if minimum.is_some() && free(floor) {
            best = (floor, None);
        }
        for (c, jt) in self.joints.iter().enumerate() {
            if jt.mode == Mode::Off {
                continue;
            }
            let bl = jt.blocked;
            for i in 0..=bl.n_gaps {
                let t = if i == 0 { bl.t_min } else { bl.gaps[i - 1].1 };
                if t < floor || t >= best.0 {
                    continue;
                }
                if free(t) {
                    best = (t, Some(c));
                }
            }
        }
        if best.0.is_finite() {
            Some(best)
        } else if self.joints.iter().all(|j| j.mode == Mode::Off) {
            Some((floor, None))
        } else {
            None
        }
    }

    /// Joint `k`'s profile of total duration `t` (brake included) into `prof`.
    fn profile_into(
        &self,
        input: &OtgInput,
        k: usize,
        t: f64,
        prof: &mut JerkProfile,
    ) -> std::result::Result<(), usize> {
        let joint = &self.joints[k];
        *prof = JerkProfile::new(
            input.current.position[k],
            input.current.velocity[k],
            input.current.acceleration[k],
        );
        let Some(edge) = joint.edge else {
            return Ok(());
        };
        for &(tau, jerk) in &joint.brake.segments {
            prof.push(tau, jerk);
        }
        let t_main = t - joint.brake.duration();
        match joint.mode {
            Mode::Off => {}
            Mode::Position => {
                let (up, lo, lambda) =
                    profile_for_duration(&edge, joint.dp, t_main, &joint.fastest).ok_or(k)?;
                blend(prof, &edge, &up, &lo, lambda);
            }
            Mode::Rest => {
                let segs = rest::profile(joint.dp, t_main, edge.v, edge.a, edge.j).ok_or(k)?;
                for (tau, jerk) in segs {
                    prof.push(tau, jerk);
                }
            }
            Mode::Velocity => {
                for (tau, jerk) in velocity::profile(&edge, t_main).ok_or(k)? {
                    prof.push(tau, jerk);
                }
            }
        }
        Ok(())
    }

    /// Phase synchronisation at duration `t` with limiting joint `lim` (see [`phase`]); `false`
    /// (and `out`'s profiles unspecified) when it does not apply.
    fn phase_into(
        &mut self,
        input: &OtgInput,
        lim: usize,
        t: f64,
        out: &mut OtgTrajectory,
    ) -> bool {
        if !phase::ratios(input, &self.enabled, lim, &mut self.ratio) {
            return false;
        }
        let mut lim_prof = JerkProfile::default();
        if self.profile_into(input, lim, t, &mut lim_prof).is_err() {
            return false;
        }
        let peaks = phase::peaks(&lim_prof);
        let check_v = input.control_interface == ControlInterface::Position;
        for k in 0..self.joints.len() {
            if k == lim {
                out.profiles[k] = lim_prof;
                continue;
            }
            let start = [
                input.current.position[k],
                input.current.velocity[k],
                input.current.acceleration[k],
            ];
            if !self.enabled[k] {
                out.profiles[k] = JerkProfile::new(start[0], start[1], start[2]);
                continue;
            }
            let limits = [
                input.max_velocity[k],
                input.max_acceleration[k],
                input.max_jerk[k],
            ];
            if !phase::scaled(
                &lim_prof,
                peaks,
                self.ratio[k],
                start,
                limits,
                check_v,
                &mut out.profiles[k],
            ) {
                return false;
            }
        }
        true
    }
}

/// The fastest velocity change and the blocked durations (brake excluded) of one joint.
fn feasible_durations(edge: &Edge, dp: f64) -> Option<(Uddu, Blocked)> {
    let fastest = extremal::fastest_velocity_change(edge)?;
    let set = extremal::feasible_set(edge, dp, &fastest)?;
    if set.len == 0 {
        return None;
    }
    let mut blocked = Blocked {
        t_min: set.intervals[0].0,
        ..Blocked::default()
    };
    for k in 1..set.len {
        blocked.gaps[blocked.n_gaps] = (set.intervals[k - 1].1, set.intervals[k].0);
        blocked.n_gaps += 1;
    }
    Some((fastest, blocked))
}

/// The two extremal profiles of duration `t` and the weight `λ` of the upper one that gives
/// the displacement `dp`.
fn profile_for_duration(edge: &Edge, dp: f64, t: f64, fastest: &Uddu) -> Option<(Uddu, Uddu, f64)> {
    let tv = fastest.duration();
    if t <= tv * (1.0 + 1e-12) + 1e-15 {
        return Some((*fastest, *fastest, 1.0));
    }
    // At the end of a velocity gap the profile is unique and round-off can put `t` a hair
    // outside every case: retry a few ulps inside.
    let mirror = edge.mirrored();
    let pair = |t: f64| {
        Some((
            extremal::max_displacement(edge, t)?,
            extremal::max_displacement(&mirror, t)?,
        ))
    };
    let (up, lo) = pair(t)
        .or_else(|| pair(t * (1.0 + 1e-13)))
        .or_else(|| pair(t * (1.0 - 1e-13)))?;
    let (d_up, d_lo) = (up.d, -lo.d);
    let span = d_up - d_lo;
    let lambda = if span > 0.0 {
        ((dp - d_lo) / span).clamp(0.0, 1.0)
    } else {
        1.0
    };
    Some((up, lo, lambda))
}

/// Appends `λ·up + (1−λ)·lo` (lo is the mirrored problem's profile, jerks negated) to `prof`:
/// on the union of both profiles' switching times the jerk is the weighted sum.
fn blend(prof: &mut JerkProfile, edge: &Edge, up: &Uddu, lo: &Uddu, lambda: f64) {
    let j = edge.j;
    if lambda >= 1.0 || lambda <= 0.0 {
        let (u, sign) = if lambda >= 1.0 { (up, 1.0) } else { (lo, -1.0) };
        for k in 0..7 {
            prof.push(u.t[k], sign * PATTERN[k] * j);
        }
        return;
    }
    let (mut iu, mut il) = (0usize, 0usize);
    let (mut end_u, mut end_l) = (up.t[0], lo.t[0]);
    let mut now = 0.0;
    while iu < 7 && il < 7 {
        let next = end_u.min(end_l);
        let jerk = lambda * PATTERN[iu] * j - (1.0 - lambda) * PATTERN[il] * j;
        prof.push(next - now, jerk);
        now = next;
        if end_u <= next {
            iu += 1;
            if iu < 7 {
                end_u += up.t[iu];
            }
        }
        if end_l <= next {
            il += 1;
            if il < 7 {
                end_l += lo.t[il];
            }
        }
    }
}
