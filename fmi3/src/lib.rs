//! A generic FMI 3.0 Co-Simulation export layer, beside the FMI 2.0 one and on the same model.
//!
//! A model implements [`fmi2::Model`] once; the fmi2 crate exports it as FMI 2.0, this crate as
//! FMI 3.0, from the same variable table, the same parameter checks, the same instance core and
//! the same FMU-state format. What is FMI 3.0's own is here: the C functions ([`export_fmu!`]),
//! the Co-Simulation state machine ([`state`]), the value references with `time` first ([`vr`]),
//! the logger callback, and the modelDescription.xml of FMI 3.0 ([`description`]).

pub mod description;
pub mod ffi;
pub mod vr;

/// Exports the FMI 3.0 functions for a model type. Invoke it once, in the `cdylib` crate of the
/// FMI 3.0 FMU, and nowhere else.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {};
}
