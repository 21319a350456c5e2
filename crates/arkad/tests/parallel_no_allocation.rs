//! The parallel robots' hot paths allocate nothing: inverse kinematics, Newton's direct
//! kinematics, the Jacobians and singularity measures of the Stewart platform, and the delta
//! robot's closed forms. A counting global allocator sees every allocation of this test
//! binary, which holds a single test.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use arkad::parallel::{
    delta_fk, delta_ik, delta_jacobian, pose_from_xyz_rpy, robots, stewart_fk_newton, stewart_ik,
    stewart_jacobian, stewart_singularity, NewtonFkSettings,
};
use std::hint::black_box;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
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
