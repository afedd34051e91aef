//! Test support for models and for both versions' layers, behind the feature `testing`.
//!
//! What the layers' integration tests, the models' unit tests and the fuzz harnesses share:
//! what a recording host logger keeps ([`Records`], [`Record`], and [`Recorded`] for the loggers
//! and instance handles that hold them), white-box reads of the instance
//! behind a C handle ([`white_box`]), variables looked up by name in the table ([`vr`], [`var`],
//! [`Setting`]), the drivers of the models' unit tests on [`crate::Instance`] ([`drivers`]),
//! a per-thread counting allocator for the call-sequence tests ([`alloc`]), and the table of bad
//! Model Exchange arguments both versions refuse alike ([`me_refusals`]).
//! Each version's own test host (its logger callback, its library and instance handle) is in
//! its crate's `testing`.
//!
//! No export crate enables the feature, so nothing of this is in an FMU.

// Test support: a failed unwrap or assertion is a failed test, and should be loud.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod alloc;
pub mod drivers;
mod lookup;
pub mod me_refusals;
mod records;
pub mod white_box;

pub use drivers::{
    configured, get, get_boolean, get_elements, initialized, set, set_elements, step, try_set, DEFAULTS,
};
pub use lookup::{boolean, integer, real, unknown_vr, var, vr, Setting, Value, Var};
pub use records::{Record, Recorded, Records};
