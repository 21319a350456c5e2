//! Hot paths allocate nothing once `Data` exists. A counting global allocator sees every
//! allocation of this test binary, which holds a single test so that no other test thread
//! allocates while the count runs.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::model::robots::{builtin, BUILTINS};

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
fn hot_paths_do_not_allocate() {
    for b in BUILTINS {
        let model = builtin(b.name).unwrap();
        let mut data = model.data();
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
    }
}
