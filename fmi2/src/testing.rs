//! The FMI 2.0 test host, behind the feature `testing`: a recording `fmi2CallbackLogger`
//! ([`HostLog`]), the library of a model in a test process ([`fmu`], [`guid`],
//! [`instantiate_raw`]), and an owning instance handle over the C functions of [`crate::api`]
//! ([`Inst`]). What both versions' tests share (records, white-box reads, look-ups by name, the
//! models' drivers) is `fmu_core::testing`, re-exported here.
//!
//! No export crate enables the feature, so nothing of this is in an FMU.

// Test support: a failed unwrap or assertion is a failed test, and should be loud.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod fmu_state;
mod handle;
mod host_log;
mod library;
mod model_exchange;
mod values;

pub use fmu_core::testing::*;
pub use handle::{Inst, INSTANCE_NAME};
pub use host_log::{callbacks, logger, HostLog};
pub use library::{fmu, guid, instantiate_raw};
pub use model_exchange::{call_model_exchange, indicators_of, states_of, MeArgs, MeResult, ME_FUNCTIONS};
