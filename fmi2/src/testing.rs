//! Test support for models exported through this layer, behind the feature `testing`.
//!
//! What the layer's integration tests, the models' unit tests and the fuzz harnesses share: a
//! host logger that records every message per instance ([`HostLog`]), the library of a model in a
//! test process ([`fmu`], [`guid`], [`instantiate_raw`]), an owning instance handle over the C
//! functions of [`crate::api`] ([`Inst`]) with white-box reads of the instance behind a component
//! ([`white_box`]), value references looked up by name ([`vr`], [`var`], [`Setting`]), and the
//! drivers of the models' unit tests on [`crate::Instance`] ([`drivers`]).
//!
//! No export crate enables the feature, so nothing of this is in an FMU.

// Test support: a failed unwrap or assertion is a failed test, and should be loud.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod drivers;
mod fmu_state;
mod handle;
mod host_log;
mod library;
mod lookup;
mod values;
pub mod white_box;

pub use drivers::{
    configured, get, get_boolean, get_elements, initialized, set, set_elements, step, try_set, DEFAULTS,
};
pub use handle::{Inst, INSTANCE_NAME};
pub use host_log::{callbacks, logger, HostLog, Record};
pub use library::{fmu, guid, instantiate_raw};
pub use lookup::{boolean, integer, real, unknown_vr, var, vr, Setting, Value, Var};
