//! The step loop does not allocate: the clefting test on the 48-lobe balloon (coarse, the
//! relaxation loop) and the membrane shear benchmark (the explicit loop), with a counting
//! allocator and an observer that reads the count at every progress call (every 200 iterations
//! of a relaxation step, every 1% of an explicit one). This file holds one test so that the
//! count is this run's alone.
//!
//! What holds (DESIGN: no allocation in the step loop): after a step's first 200 iterations,
//! which size the workspace and the contact lists, a step without contact pairs allocates
//! nothing, and a step whose contact lists grow allocates only when a list outgrows the largest
//! it has been (the lists keep their capacity), in a few of its windows. Before `run_step` ran
//! its loop on a rayon thread, every window allocated (rayon's injector takes a new block every
//! 63 passes handed in from outside the pool). The pool's threads are started before counting:
//! their start-up is the pool's, not the loop's.
#![allow(unsafe_code)] // the counting allocator only forwards to `System`

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use cleft_core::cleft_test::{CleftTestConfig, cleft_test};
use cleft_core::geometry::{Design, Resolution};
use cleft_core::observer::{Observer, StepInfo};
use cleft_core::procedure::shear::{ShearConfig, ShearMethod, run_shear};

/// Counts `alloc` and `realloc` calls of every thread, then forwards to the system allocator.
struct Counting;
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Allocations between consecutive progress calls of each step. It allocates nothing itself
/// while the run goes: `windows` has its capacity before the run starts.
struct AllocationWindows {
    step: usize,
    last: Option<u64>,
    /// (step number from 1, iteration at the window's end, allocations in the window)
    windows: Vec<(usize, u64, u64)>,
}

impl AllocationWindows {
    fn new() -> Self {
        AllocationWindows {
            step: 0,
            last: None,
            windows: Vec::with_capacity(100_000),
        }
    }

    /// The allocations of each window of step `step` (from 1) but its first, which sizes the
    /// step's buffers, and how many of them allocate; printed with `label`.
    fn after_first(&self, step: usize, label: &str) -> (Vec<u64>, usize) {
        let w: Vec<u64> = self
            .windows
            .iter()
            .filter(|w| w.0 == step)
            .skip(1)
            .map(|w| w.2)
            .collect();
        let allocating = w.iter().filter(|&&n| n > 0).count();
        println!(
            "{label}: {} windows after the first, {allocating} allocating, {} allocations",
            w.len(),
            w.iter().sum::<u64>()
        );
        (w, allocating)
    }
}

impl Observer for AllocationWindows {
    fn on_step_start(&mut self, _info: &StepInfo<'_>) {
        self.step += 1;
        self.last = None;
    }
    fn on_progress(&mut self, iteration: u64, _progress: f64, _residual: Option<f64>) {
        let now = ALLOCATIONS.load(Ordering::Relaxed);
        if let Some(last) = self.last {
            assert!(
                self.windows.len() < self.windows.capacity(),
                "grow `windows`"
            );
            self.windows.push((self.step, iteration, now - last));
        }
        self.last = Some(now);
    }
}

#[test]
fn step_loops_allocate_only_when_a_buffer_outgrows_its_capacity() {
    // Start every thread of rayon's global pool before counting. The pool is built on first
    // use and a worker allocates its own job queues when its thread starts; on a loaded
    // machine a worker can start after the first window (seen in CI: 2 allocations in the
    // second window of the first step, from `rayon_core::registry::main_loop`). `broadcast`
    // returns once every thread of the pool has run it, so each has started.
    rayon::broadcast(|_| ());
    let d = Design::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/designs/test-48.toml"
    ))
    .unwrap();
    let cfg = CleftTestConfig::for_design(&d, Resolution::new(16, 2).unwrap());
    let mut obs = AllocationWindows::new();
    let t = cleft_test(&d, &cfg, &mut obs).unwrap();
    let mut checked = 0;
    for (i, s) in t.summary.steps.iter().enumerate() {
        let label = format!("step {} '{}', {} iterations", i + 1, s.name, s.iterations);
        let (w, allocating) = obs.after_first(i + 1, &label);
        if w.is_empty() {
            continue;
        }
        checked += 1;
        let contact_grows = s.name.starts_with("seed") || s.name.starts_with("release");
        if contact_grows {
            // the cleft folds the film: the candidate lists reach new sizes now and then
            assert!(
                4 * allocating <= w.len(),
                "step '{}': {allocating} of {} windows allocate",
                s.name,
                w.len()
            );
        } else {
            assert_eq!(allocating, 0, "step '{}' allocates: {w:?}", s.name);
        }
    }
    assert!(checked >= 4, "too few steps with windows: {checked}");

    // The explicit loop: the membrane shear benchmark, 6 000 triangles (enough for the
    // element passes to run in parallel), two steps.
    let mut obs = AllocationWindows::new();
    run_shear(
        &ShearConfig::isotropic(6000, ShearMethod::Explicit),
        &mut obs,
    )
    .unwrap();
    assert_eq!(obs.step, 2);
    for step in 1..=obs.step {
        let (w, allocating) = obs.after_first(step, &format!("shear step {step}"));
        assert!(w.len() >= 50, "{} windows", w.len());
        // the procedure's force history takes a row per frame and doubles its capacity a few
        // times (log2 of the frames); the loop itself allocates nothing
        assert!(
            allocating <= 10,
            "shear step {step}: {allocating} windows allocate: {w:?}"
        );
    }
}
