//! What the FMI 3.0 layer's integration tests share, on the test host of `fmi3::testing`: the
//! subjects (the plant, the controller and a toy model that can fail), the states they are
//! driven into, and one valid call of every instance function.
#![allow(dead_code, unused_macros, unused_imports)]

mod calls;
mod me;
mod subject;
mod toy;

pub use calls::*;
pub use me::*;
pub use subject::*;
pub use toy::*;

pub use fmi3::testing::{
    fmu, instantiate_raw, logger, token, vr, HostLog, Inst, Instantiation, Record, Recorded, INSTANCE_NAME,
};
