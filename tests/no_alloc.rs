//! The time loop allocates nothing per step: two crossings with different step counts make the
//! same number of allocations (a counting global allocator, this test binary only).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use vbi::case::Case;
use vbi::model::Scenario;

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_count_does_not_change_the_allocation_count() {
    let count = |kmh: f64| {
        let sc = Scenario::from_case(&Case::seed(), Some(kmh)).unwrap();
        let sys = sc.bridge.assemble().unwrap();
        let veh = sc.vehicle.build(9.81);
        let before = ALLOCS.load(Ordering::Relaxed);
        let r = vbi::coupled::simulate(&sc.bridge.mesh, &sys, &veh, &sc.road, &sc.params).unwrap();
        (ALLOCS.load(Ordering::Relaxed) - before, r.times.len())
    };
    let (a_fast, n_fast) = count(100.0);
    let (a_slow, n_slow) = count(50.0);
    assert!(n_slow > 2 * n_fast - 10);
    assert_eq!(
        a_fast, a_slow,
        "allocations depend on the number of steps ({n_fast} vs {n_slow})"
    );
}
