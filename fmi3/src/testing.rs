//! Test support for FMI 3.0 FMUs of this layer, behind the feature `testing`.
//!
//! What the layer's integration tests and the fuzz harnesses share, on top of `fmu_core::testing`
//! (whose records, white-box reads and variable look-ups work on these instances too, the
//! instance type being the same): a recording `fmi3LogMessageCallback` ([`HostLog`]), the FMI 3.0 library of
//! a model in a test process ([`fmu`], [`token`], [`instantiate_raw`]), and an owning instance
//! handle over the functions of [`crate::api`] ([`Inst`]).
//!
//! No export crate enables the feature, so nothing of this is in an FMU.

// Test support: a failed unwrap or assertion is a failed test, and should be loud.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod handle;
mod host_log;
mod library;

pub use fmu_core::testing::{Record, Recorded};
pub use handle::{Inst, StepOut, INSTANCE_NAME};
pub use host_log::{logger, HostLog};
pub use library::{fmu, instantiate_raw, token, vr, Instantiation};
