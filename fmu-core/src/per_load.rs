//! Values an FMU's shared library computes once and frees again when it is unloaded.
//!
//! Rust never drops a `static`, so a table built on first use into a `LazyLock` stays allocated
//! after `dlclose`, and a master that loads and unloads the library for every simulation (as
//! fmpy's `simulate_fmu` does) loses it once per run. A [`PerLoad`] is a `OnceLock` that the
//! library's destructor can empty (see [`crate::Fmu::unload`]).

use std::cell::UnsafeCell;
use std::panic::{RefUnwindSafe, UnwindSafe};
use std::sync::OnceLock;

/// A value built on first use, shared by every thread, and dropped by [`PerLoad::release`].
pub struct PerLoad<T> {
    cell: UnsafeCell<OnceLock<T>>,
}

// SAFETY: shared access goes through the OnceLock, which is Sync for these T; the one exclusive
// access, `release`, is unsafe and its caller guarantees that nothing else uses the value.
unsafe impl<T: Send + Sync> Sync for PerLoad<T> {}

// As for the OnceLock inside: a panic while building leaves it empty, never half-built.
impl<T: RefUnwindSafe + UnwindSafe> RefUnwindSafe for PerLoad<T> {}

impl<T> PerLoad<T> {
    /// Empty; for a `static`.
    pub const fn new() -> Self {
        PerLoad {
            cell: UnsafeCell::new(OnceLock::new()),
        }
    }

    /// The value, built by `init` if it is not there yet.
    pub fn get_or_init(&self, init: impl FnOnce() -> T) -> &T {
        // SAFETY: a shared reference; `release`'s contract excludes it from overlapping this.
        unsafe { &*self.cell.get() }.get_or_init(init)
    }

    /// Whether the value has been built (and not released since).
    pub fn is_built(&self) -> bool {
        // SAFETY: as in `get_or_init`.
        unsafe { &*self.cell.get() }.get().is_some()
    }

    /// Drops the value; a later `get_or_init` builds it again.
    ///
    /// # Safety
    /// No other thread may use this `PerLoad` during the call, and no reference that
    /// `get_or_init` returned may be used after it.
    pub unsafe fn release(&self) {
        // SAFETY: exclusive by the contract above.
        drop(unsafe { (*self.cell.get()).take() });
    }
}

impl<T> Default for PerLoad<T> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_once_and_again_after_a_release() {
        static VALUE: PerLoad<Vec<u32>> = PerLoad::new();
        let mut builds = 0;
        assert!(!VALUE.is_built());
        assert_eq!(
            VALUE.get_or_init(|| {
                builds += 1;
                vec![1, 2]
            }),
            &[1, 2]
        );
        assert_eq!(VALUE.get_or_init(|| vec![3]), &[1, 2], "built once");
        assert!(VALUE.is_built());
        // SAFETY: no reference of the value is used after this, and no other thread uses it.
        unsafe { VALUE.release() };
        assert!(!VALUE.is_built());
        assert_eq!(VALUE.get_or_init(|| vec![3]), &[3]);
        assert_eq!(builds, 1);
    }
}
