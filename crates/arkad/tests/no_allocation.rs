//! Hot paths allocate nothing once `Data` exists: not even on the first call after
//! [`Data::reserve_all`](arkad::Data::reserve_all), and not after the first call on a `Data`
//! fresh from `Model::data()` (which sizes its quadratic blocks on first use; the rule is in
//! `model/data.rs`). A counting global allocator counts the allocations, and the live and peak
//! bytes, of the test's own thread only: the harness's threads may allocate meanwhile (its
//! "running for over 60 seconds" notice does, on a loaded machine).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicIsize, AtomicUsize, Ordering};

use std::hint::black_box;

use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::model::robots::{builtin, BUILTINS};
use arkad::parallel::{
    delta_fk, delta_ik, delta_jacobian, pose_from_xyz_rpy, robots, stewart_fk_newton, stewart_ik,
    stewart_jacobian, stewart_singularity, NewtonFkSettings,
};

struct Counting;

/// The tests of this binary run one at a time: the counters are shared by counted threads.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
/// Bytes allocated and not yet freed by counted threads, and the most there ever were.
static LIVE: AtomicIsize = AtomicIsize::new(0);
static PEAK: AtomicIsize = AtomicIsize::new(0);

thread_local! {
    // Const-initialised without a destructor: reading it never allocates.
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

fn counted() -> bool {
    COUNTED.try_with(Cell::get).unwrap_or(false)
}

fn count(grown: isize) {
    if counted() {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        let live = LIVE.fetch_add(grown, Ordering::SeqCst) + grown;
        PEAK.fetch_max(live, Ordering::SeqCst);
    }
}

fn freed(bytes: usize) {
    if counted() {
        LIVE.fetch_sub(bytes as isize, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        freed(layout.size());
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn hot_paths_do_not_allocate() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    COUNTED.with(|c| c.set(true));
    parallel_hot_paths_do_not_allocate();
    collision_queries_do_not_allocate();
    otg_does_not_allocate();
    algebraic_ik_does_not_allocate();
    for b in BUILTINS {
        let model = builtin(b.name).unwrap();
        let mut data = model.data();
        data.reserve_all();
        let q = model.neutral();
        let q = q.as_slice();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..10 {
            forward_kinematics(&model, &mut data, q).unwrap();
            update_frames(&model, &mut data);
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{}: forward kinematics allocated",
            b.name
        );
        differential_kinematics_does_not_allocate(&model, &mut data, q);
        dynamics_does_not_allocate(&model, &mut data, q, Warm::Reserved);
        ik_does_not_allocate(&model, &mut data, q);
        // A fresh Data sizes its blocks on the first calls, and allocates nothing after.
        let mut fresh = model.data();
        dynamics_does_not_allocate(&model, &mut fresh, q, Warm::Up);
        batch_kernels_do_not_allocate(&model, q);
        batch_regressor_does_not_allocate(&model, q);
    }
}

/// The batched dynamic regressor, on every instruction set, from its first call (it needs
/// no sizing): groups of lanes and a padded remainder (11 samples).
fn batch_regressor_does_not_allocate(model: &arkad::Model, q: &[f64]) {
    use arkad::batch::{self, BatchData, Isa};
    use arkad::dynamics::DynamicsOptions;
    use arkad::identification::ParameterSet;
    const N: usize = 11;
    let nq = model.nq();
    let q: Vec<f64> = q.iter().copied().cycle().take(N * nq).collect();
    let (qd, qdd) = (vec![0.4; N * nq], vec![-0.2; N * nq]);
    let mut y = vec![0.0; N * nq * ParameterSet::Full.count(model)];
    for isa in Isa::supported() {
        let mut b = BatchData::with_isa(model, isa).unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for o in [DynamicsOptions::FULL, DynamicsOptions::RIGID] {
            let width = nq * ParameterSet::for_options(&o).count(model);
            let out = &mut y[..N * width];
            batch::regressor(model, &mut b, [&q, &qd, &qdd], &o, out).unwrap();
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{}: the batched regressor on {} allocated",
            model.name(),
            isa.name()
        );
    }
}

/// The batched kernels, on every instruction set, after `BatchData::reserve_all`: groups of
/// lanes and a padded remainder (11 configurations).
fn batch_kernels_do_not_allocate(model: &arkad::Model, neutral: &[f64]) {
    use arkad::batch::{self, BatchData, Isa};
    use arkad::dynamics::DynamicsOptions;
    use arkad::kinematics::ReferenceFrame;
    if model.total_mass() <= 0.0 {
        return;
    }
    const N: usize = 11;
    let nq = model.nq();
    let q: Vec<f64> = (0..N * nq)
        .map(|k| {
            let l = &model.dof_joint(k % nq).limits;
            (neutral[k % nq] + 0.01 * (k / nq) as f64).clamp(l.lower, l.upper)
        })
        .collect();
    let (qd, qdd) = (vec![0.4; N * nq], vec![-0.2; N * nq]);
    let (mut poses, mut jac) = (vec![0.0; 16 * N], vec![0.0; 6 * nq * N]);
    let (mut tau, mut m, mut qdd_out) =
        (vec![0.0; nq * N], vec![0.0; nq * nq * N], vec![0.0; nq * N]);
    for isa in Isa::supported() {
        let mut b = BatchData::with_isa(model, isa).unwrap();
        b.reserve_all();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for o in [DynamicsOptions::FULL, DynamicsOptions::RIGID] {
            batch::fk(model, &mut b, &q, &mut poses).unwrap();
            batch::jacobian(model, &mut b, &q, ReferenceFrame::Local, &mut jac).unwrap();
            batch::rnea(model, &mut b, [&q, &qd, &qdd], &o, &mut tau).unwrap();
            batch::crba(model, &mut b, &q, &o, &mut m).unwrap();
            batch::aba(model, &mut b, [&q, &qd, &tau], &o, &mut qdd_out).unwrap();
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{}: batch kernels on {} allocated",
            model.name(),
            isa.name()
        );
    }
}

/// Forward kinematics of a 1000-joint chain, loaded from URDF, peaks below 50 MB: `Data`
/// sizes no quadratic block for it (the nq × nq × nq of ∂M/∂q alone would be 8 GB, one
/// nq × nq matrix 8 MB). Loading and the pass are linear, so the peak is a few MB.
#[test]
fn forward_kinematics_of_a_long_chain_is_small() {
    const JOINTS: usize = 1000;
    const CAP: isize = 50 << 20;
    let mut urdf = String::from("<robot name=\"long\">\n<link name=\"l0\"/>\n");
    for i in 1..=JOINTS {
        urdf += &format!(
            "<link name=\"l{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0 0 0.01\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        );
    }
    urdf += "</robot>\n";
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    COUNTED.with(|c| c.set(true));
    let start = LIVE.load(Ordering::SeqCst);
    PEAK.store(start, Ordering::SeqCst);
    let model = arkad::model::urdf::from_urdf_str(&urdf, "long.urdf").unwrap();
    assert_eq!(model.nq(), JOINTS);
    let mut data = model.data();
    let q = vec![0.001; JOINTS];
    forward_kinematics(&model, &mut data, &q).unwrap();
    update_frames(&model, &mut data);
    let peak = PEAK.load(Ordering::SeqCst) - start;
    COUNTED.with(|c| c.set(false));
    // The chain bends by 0.001 rad a joint: the tip is finite and near 10 m from the base.
    let tip = data.world_from_ee.translation.vector;
    assert!(tip.iter().all(|v| v.is_finite()) && (tip.norm() - 10.0).abs() < 1.0);
    eprintln!("fk of {JOINTS} joints: peak {:.1} MB", peak as f64 / 1e6);
    assert!(peak < CAP, "fk of {JOINTS} joints peaked at {peak} bytes");
}

/// Whether the first call of each algorithm counts ([`Warm::Reserved`], after
/// [`arkad::Data::reserve_all`]) or only a second one ([`Warm::Up`], on a fresh `Data`).
#[derive(Clone, Copy, PartialEq)]
enum Warm {
    Reserved,
    Up,
}

/// Every dynamics algorithm, with and without the drive terms, on a robot that has mass (a
/// massless robot's M is singular, and that error allocates its message).
fn dynamics_does_not_allocate(
    model: &arkad::Model,
    data: &mut arkad::Data,
    neutral: &[f64],
    warm: Warm,
) {
    use arkad::dynamics::*;
    if model.total_mass() <= 0.0 {
        return;
    }
    let n = model.nq();
    let q: Vec<f64> = (0..n)
        .map(|k| {
            let l = &model.dof_joint(k).limits;
            (neutral[k] + 0.3 - 0.05 * k as f64).clamp(l.lower, l.upper)
        })
        .collect();
    let (q, qd, qdd, tau) = (q.as_slice(), vec![0.4; n], vec![-0.2; n], vec![0.5; n]);
    let wrench = [ExternalWrench {
        site: WrenchSite::EndEffector,
        force: nalgebra::Vector3::new(1.0, -2.0, 3.0),
        moment: nalgebra::Vector3::new(0.1, 0.2, -0.3),
    }];
    let smooth = DynamicsOptions {
        friction: FrictionModel::Smooth { epsilon: 1e-2 },
        ..DynamicsOptions::FULL
    };
    let name = model.name();
    // Each call is counted on its own, so a failure names the algorithm; after reserve_all
    // the first call counts too, on a fresh Data the second.
    let mut check = |what: &str, f: &mut dyn FnMut(&mut arkad::Data)| {
        if warm == Warm::Up {
            f(data);
        }
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        f(data);
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "{name}: {what} allocated");
    };
    for o in [DynamicsOptions::FULL, DynamicsOptions::RIGID, smooth] {
        check("rnea", &mut |d| {
            let _ = rnea(model, d, q, &qd, &qdd, &o).unwrap();
        });
        check("rnea_with_wrenches", &mut |d| {
            let _ = rnea_with_wrenches(model, d, q, &qd, &qdd, &wrench, &o).unwrap();
        });
        check("gravity", &mut |d| {
            let _ = gravity(model, d, q).unwrap();
        });
        check("nonlinear_effects", &mut |d| {
            let _ = nonlinear_effects(model, d, q, &qd).unwrap();
        });
        check("crba", &mut |d| {
            let _ = crba(model, d, q, &o).unwrap();
        });
        check("mass_matrix_lagrange", &mut |d| {
            let _ = mass_matrix_lagrange(model, d, q, &o).unwrap();
        });
        check("gravity_lagrange", &mut |d| {
            let _ = gravity_lagrange(model, d, q).unwrap();
        });
        check("coriolis", &mut |d| {
            let _ = coriolis(model, d, q, &qd).unwrap();
        });
        check("coriolis_christoffel", &mut |d| {
            let _ = coriolis_christoffel(model, d, q, &qd).unwrap();
        });
        check("mass_matrix_derivatives", &mut |d| {
            let _ = mass_matrix_derivatives(model, d, q).unwrap();
        });
        check("aba", &mut |d| {
            let _ = aba(model, d, q, &qd, &tau, &o).unwrap();
        });
        check("forward_dynamics_cholesky", &mut |d| {
            let _ = forward_dynamics_cholesky(model, d, q, &qd, &tau, &o).unwrap();
        });
        check("minv", &mut |d| {
            let _ = minv(model, d, q, &o).unwrap();
        });
        check("rnea_derivatives", &mut |d| {
            let _ = rnea_derivatives(model, d, q, &qd, &qdd, &o).unwrap();
        });
        check("aba_derivatives", &mut |d| {
            let _ = aba_derivatives(model, d, q, &qd, &tau, &o).unwrap();
        });
        check("friction_torque", &mut |d| {
            let _ = friction_torque(model, d, &qd, o.friction).unwrap();
        });
        check("energy", &mut |d| {
            let _ = energy(model, d, q, &qd, &o).unwrap();
        });
    }
}

/// Jacobians, J̇, the task SVD, pseudo-inverses, damped least squares, null-space motion,
/// manipulability, gradients and statics, with every buffer allocated beforehand.
///
/// A regular configuration near `neutral`: error paths (singular inputs) allocate their messages.
fn differential_kinematics_does_not_allocate(
    model: &arkad::Model,
    data: &mut arkad::Data,
    neutral: &[f64],
) {
    use arkad::kinematics::*;
    use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX, MatrixXx6, Vector3, Vector6};
    let n = model.nq();
    let q: Vec<f64> = (0..n)
        .map(|k| {
            let l = &model.dof_joint(k).limits;
            (neutral[k] + 0.2 + 0.1 * k as f64).clamp(l.lower, l.upper)
        })
        .collect();
    let q = q.as_slice();
    let qd = vec![0.3; n];
    let task = TaskSpace::from_structure(model);
    let (mut jd, mut pinv) = (Matrix6xX::zeros(n), MatrixXx6::zeros(n));
    let (mut jc, mut projector) = (Matrix3xX::zeros(n), DMatrix::zeros(n, n));
    let (mut out, mut grad, qd0) = (
        DVector::zeros(n),
        DVector::zeros(n),
        DVector::from_element(n, 0.1),
    );
    let weights = vec![2.0; n];
    let (v, obstacle) = (
        Vector6::new(0.1, 0.2, 0.3, 0.0, 0.1, 0.0),
        Vector3::new(0.2, 0.1, 0.3),
    );
    let mut j = Matrix6xX::zeros(n);
    forward_kinematics(model, data, q).unwrap();
    let euler = match ee_analytic_jacobian(model, data, Orientation::Rpy, &mut j) {
        Ok(_) => Orientation::Rpy,
        Err(_) => Orientation::RotationVector,
    };
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..3 {
        compute_ee_jacobian(model, data, q).unwrap();
        compute_ee_jacobian_dot(model, data, q, &qd).unwrap();
        for reference in [
            ReferenceFrame::LocalWorldAligned,
            ReferenceFrame::Local,
            ReferenceFrame::World,
        ] {
            ee_jacobian(model, data, reference, &mut j).unwrap();
            frame_jacobian(model, data, model.frames().len() - 1, reference, &mut j).unwrap();
            frame_jacobian_dot(
                model,
                data,
                model.ee_frame(),
                reference,
                &qd,
                &mut j,
                &mut jd,
            )
            .unwrap();
        }
        link_com_jacobian(model, data, n - 1, &mut j);
        com_jacobian(model, data, &mut jc).unwrap();
        ee_analytic_jacobian(model, data, euler, &mut j).unwrap();
        ee_manipulability(model, data, q, task).unwrap();
        let svd = &data.jacobian.svd;
        pseudo_inverse(svd, RANK_TOLERANCE, &mut pinv).unwrap();
        damped_least_squares(svd, &v, &DampingSettings::default(), &mut out).unwrap();
        null_space_motion(svd, &v, &qd0, RANK_TOLERANCE, &mut out).unwrap();
        null_space_projector(svd, RANK_TOLERANCE, &mut projector).unwrap();
        weighted_pseudo_inverse(&data.jacobian.ee, task, &weights, &mut pinv).unwrap();
        sub_ellipsoids(
            &data.jacobian.ee,
            TaskSpace::POSITION,
            &mut data.jacobian.svd,
        )
        .unwrap();
        joint_velocities(model, data, q, &v, task, &mut out).unwrap();
        manipulability_gradient(model, data, q, task, &mut grad).unwrap();
        joint_limit_gradient(model, q, &mut grad).unwrap();
        obstacle_gradient(model, data, q, &obstacle, &mut grad).unwrap();
        ee_joint_torques(model, data, q, &v, &mut out).unwrap();
        wrench_from_torques(model, data, q, &out, task).unwrap();
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(
        after - before,
        0,
        "{}: differential kinematics allocated",
        model.name()
    );
}

/// `IkSolver::solve` (analytic where the structure has a closed form, and every numeric method)
/// with its buffers sized by `IkSolver::new`, on a reachable target near `neutral`.
fn ik_does_not_allocate(model: &arkad::Model, data: &mut arkad::Data, neutral: &[f64]) {
    use arkad::ik::{IkSettings, IkSolver, Method};
    let q: Vec<f64> = (0..model.nq())
        .map(|k| {
            let l = &model.dof_joint(k).limits;
            (neutral[k] + 0.3 - 0.05 * k as f64).clamp(l.lower, l.upper)
        })
        .collect();
    let target = arkad::kinematics::ee_pose(model, data, &q).unwrap();
    for method in [Method::Auto, Method::Dls, Method::Newton, Method::Transpose] {
        let mut solver = IkSolver::new(model, IkSettings::with_method(method)).unwrap();
        solver.solve(&target, Some(neutral)).unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..3 {
            solver.solve(&target, Some(neutral)).unwrap();
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "{} {method}: IK allocated", model.name());
    }
}

/// The algebraic IK of a general 6R arm: elimination, eigenvalues, back-substitution, Newton
/// steps and the forward-kinematics check, all on the stack or in `Data`.
fn algebraic_ik_does_not_allocate() {
    use arkad::ik::algebraic::{AlgebraicSolutions, AlgebraicSolver, AlgebraicStatus};
    let model = builtin("manocha-canny").unwrap();
    let mut data = model.data();
    data.reserve_all();
    let q = [0.3, -0.7, 1.1, 0.4, -1.3, 0.9];
    let target = arkad::kinematics::ee_pose(&model, &mut data, &q).unwrap();
    let solver = AlgebraicSolver::new(&model).unwrap();
    let mut out = AlgebraicSolutions::new();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..3 {
        solver
            .solve(&model, &mut data, &target, &[0.0; 6], &mut out)
            .unwrap();
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(out.status(), AlgebraicStatus::Solved);
    assert_eq!(after - before, 0, "the algebraic IK allocated");
}

/// The parallel robots' hot paths: inverse kinematics, Newton's direct kinematics, the
/// Jacobians and singularity measures of the Stewart platform, the delta robot's closed forms.
fn parallel_hot_paths_do_not_allocate() {
    let hexapod = robots::stewart("stewart-6-6").unwrap();
    let delta = robots::delta("delta").unwrap();
    let pose = pose_from_xyz_rpy([0.01, -0.02, 0.36, 0.03, 0.02, -0.05]);
    let lengths = stewart_ik(&hexapod, &pose).unwrap().lengths;
    let settings = NewtonFkSettings::default();
    let p = *delta.home() + nalgebra::Vector3::new(0.05, -0.03, 0.02);
    let angles = delta_ik(&delta, &p).unwrap().angles;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..10 {
        black_box(stewart_ik(&hexapod, &pose).unwrap());
        black_box(stewart_jacobian(&hexapod, &pose).unwrap());
        black_box(stewart_singularity(&hexapod, &pose).unwrap());
        black_box(stewart_fk_newton(&hexapod, &lengths, hexapod.home(), &settings).unwrap());
        black_box(delta_ik(&delta, &p).unwrap());
        black_box(delta_fk(&delta, &angles).unwrap());
        black_box(delta_jacobian(&delta, &angles, &p).unwrap());
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "a parallel-robot hot path allocated");
}

/// The time-optimal generator with its `Otg` and `OtgTrajectory` built for the joint count:
/// nothing per `calculate`, in every mode (state to state with a brake, rest to rest, phase
/// and no synchronisation, the velocity interface, a disabled joint, a minimum duration).
fn otg_does_not_allocate() {
    use arkad::trajectory::otg::{
        ControlInterface, KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory, Synchronization,
    };
    let moving = OtgInput {
        current: KinematicState {
            position: vec![0.0, 1.0, -0.5],
            velocity: vec![0.4, -1.5, 0.0],
            acceleration: vec![1.0, 0.0, -0.3],
        },
        target: KinematicState {
            position: vec![1.0, -1.0, 0.7],
            velocity: vec![0.2, 0.0, -0.1],
            acceleration: vec![0.0, 0.5, 0.0],
        },
        max_velocity: vec![1.0, 1.2, 2.0],
        max_acceleration: vec![2.0, 3.0, 1.5],
        max_jerk: vec![10.0, 5.0, 8.0],
        ..OtgInput::default()
    };
    let rest = OtgInput {
        current: KinematicState::at_rest(vec![0.0, 1.0, -0.5]),
        target: KinematicState::at_rest(vec![1.0, 0.5, 0.25]),
        ..moving.clone()
    };
    let mut cases = vec![moving.clone(), rest.clone()];
    for sync in [Synchronization::Phase, Synchronization::None] {
        cases.push(OtgInput {
            synchronization: sync,
            ..rest.clone()
        });
    }
    cases.push(OtgInput {
        control_interface: ControlInterface::Velocity,
        ..moving.clone()
    });
    cases.push(OtgInput {
        enabled: vec![true, false, true],
        minimum_duration: Some(4.0),
        ..moving
    });
    let mut otg = Otg::new(3);
    let mut traj = OtgTrajectory::new(3);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..10 {
        for inp in &cases {
            let status = otg.calculate(black_box(inp), &mut traj).unwrap();
            assert_eq!(status, OtgStatus::Solved);
            black_box(&traj);
        }
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "the OTG allocated");
}

/// The collision queries on the panda's exact meshes, free and colliding configurations:
/// nothing after the checker and its data are built (parry's BVH traversals keep their
/// stacks inline).
fn collision_queries_do_not_allocate() {
    use arkad::collision::{CollisionChecker, CollisionOptions};
    use arkad::model::robots::{load_with, LoadOptions};
    let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "../../tests/data/robots/example-robot-data/robots/panda_description/urdf/panda.urdf",
    );
    let mut load = LoadOptions::default();
    load.ee = Some("panda_hand_tcp".into());
    load.read_meshes = true;
    let model = load_with(urdf.to_str().unwrap(), &load).unwrap().model;
    let options = CollisionOptions::new();
    let checker = CollisionChecker::new(&model, &options).unwrap();
    let mut d = checker.data();
    // Free (the SRDF's default state) and colliding (the hand folded onto the base).
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    let free = [
        0.0,
        -FRAC_PI_4,
        0.0,
        -3.0 * FRAC_PI_4,
        0.0,
        FRAC_PI_2,
        FRAC_PI_4,
    ];
    let folded = [0.0, 1.7, 0.0, -3.0, 0.0, 0.0, 0.0];
    for q in [free, folded] {
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..3 {
            checker.in_collision(&mut d, &q).unwrap();
            checker.colliding_pairs(&mut d, &q).unwrap();
            checker.distances(&mut d, &q).unwrap();
            checker.min_distance(&mut d, &q).unwrap();
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "collision queries allocated at {q:?}");
    }
}
