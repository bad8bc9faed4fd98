//! Memory reserved while parsing follows what is parsed, not what the text could hold: the
//! XML layer once reserved one element slot (~80 bytes) per `<` in the text and one
//! attribute slot (~48 bytes) per `=` in a start tag, before reading any element, so 16 MiB
//! of `<` asked for ~1.3 GB at once (a 64 MiB file, within the input cap, ~5.4 GB).
//!
//! A global allocator records the largest single request made on this thread while a
//! measurement is armed (this file holds a single #[test], so no other test interferes).

use egait_rbd::{RbdError, UrdfRobot};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct LargestRequest;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

fn note(size: usize) {
    // `try_with`: the allocator may run while thread-locals are torn down.
    let _ = ARMED.try_with(|armed| {
        if armed.get() {
            let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
        }
    });
}

// SAFETY: every call is forwarded to `System`; the bookkeeping does not allocate (const
// thread-locals of Cell<bool>/Cell<usize> need no lazy initialisation on the heap).
unsafe impl GlobalAlloc for LargestRequest {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: LargestRequest = LargestRequest;

/// The largest single allocation `f` requests on this thread, in bytes.
fn largest_request<T>(f: impl FnOnce() -> T) -> (T, usize) {
    LARGEST.with(|l| l.set(0));
    ARMED.with(|a| a.set(true));
    let result = f();
    ARMED.with(|a| a.set(false));
    (result, LARGEST.with(Cell::get))
}

/// 16 MiB of `<` and a 16 MiB attribute value made of `=` are refused (not XML; not a
/// robot) with no request above 64 MiB: the reservations are capped, and the parser's own
/// buffers are slices of the text.
#[test]
fn reservations_do_not_follow_the_character_counts() {
    const SIXTEEN_MIB: usize = 16 << 20;
    const BOUND: usize = 64 << 20;

    let angles = "<".repeat(SIXTEEN_MIB);
    let (result, largest) = largest_request(|| UrdfRobot::from_str(&angles));
    assert!(matches!(result, Err(RbdError::Xml { line: 1, .. })), "{result:?}");
    assert!(largest < BOUND, "16 MiB of `<` requested {largest} bytes at once");

    let equals = format!("<model a=\"{}\"/>", "=".repeat(SIXTEEN_MIB));
    let (result, largest) = largest_request(|| UrdfRobot::from_str(&equals));
    assert!(matches!(result, Err(RbdError::NotARobot { .. })), "{result:?}");
    assert!(largest < BOUND, "a value of 16 MiB of `=` requested {largest} bytes at once");
}
