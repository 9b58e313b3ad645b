//! A counting global allocator for the tests that show a hot path allocates nothing.
//!
//! It counts per thread: [`count`] reports the allocations of the calling thread only, so the
//! test harness's own threads (which may wake and allocate at any time on a loaded machine)
//! never show up in a test's count. Install it in a test binary with
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: lacs_alloc_count::CountingAllocator = lacs_alloc_count::CountingAllocator;
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    /// Allocations (and reallocations) and bytes requested by this thread.
    static COUNTS: Cell<(usize, usize)> = const { Cell::new((0, 0)) };
}

fn record(bytes: usize) {
    // `try_with`: a thread being torn down has no counter left, and is not measured
    let _ = COUNTS.try_with(|c| {
        let (n, b) = c.get();
        c.set((n + 1, b + bytes));
    });
}

/// The system allocator, counting each thread's allocations and reallocations.
pub struct CountingAllocator;

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a
// constant-initialised thread-local without a destructor, so touching it never allocates.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record(layout.size());
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record(new_size);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations made so far by the calling thread.
pub fn allocations() -> usize {
    COUNTS.with(|c| c.get().0)
}

/// Allocations and bytes requested by the calling thread during `f`.
pub fn count(f: impl FnOnce()) -> (usize, usize) {
    let (n0, b0) = COUNTS.with(Cell::get);
    f();
    let (n1, b1) = COUNTS.with(Cell::get);
    (n1 - n0, b1 - b0)
}
