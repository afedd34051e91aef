//! What only the layer's integration tests share, on the test host of `fmi2::testing`.
//!
//! The toy models exported through the layer, the subjects of the shared suites (the toys and
//! the two real FMUs, the plant and the controller), the toy scenario and the call matrix. The
//! host of `fmi2::testing` calls the generic functions of `fmi2::api` (the code behind the C
//! symbols of `export_fmu!`) and records every message per instance.
#![allow(dead_code, unused_macros, unused_imports)]

mod cases;
mod drive;
mod matrix;
mod real_fmus;
mod scenario;
mod subject;
mod toy;
mod toys;

pub use cases::*;
pub use drive::*;
pub use matrix::*;
pub use real_fmus::*;
pub use scenario::*;
pub use subject::*;
pub use toy::*;
pub use toys::*;

pub use fmi2::testing::{
    boolean, fmu, guid, instantiate_raw, integer, real, unknown_vr, var, HostLog, Inst, Record, Recorded,
    Setting, Value, Var, INSTANCE_NAME,
};
