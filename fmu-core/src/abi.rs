//! The C types both versions' APIs share: the status values and the opaque instance and state
//! pointers.

use std::ffi::c_void;

/// `fmi2Status` and `fmi3Status`: the same values in both versions, but FMI 3.0 has no
/// `Pending` (its layer never returns it).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// `fmi2OK`, `fmi3OK`
    Ok = 0,
    /// `fmi2Warning`, `fmi3Warning`
    Warning = 1,
    /// `fmi2Discard`, `fmi3Discard`
    Discard = 2,
    /// `fmi2Error`, `fmi3Error`
    Error = 3,
    /// `fmi2Fatal`, `fmi3Fatal`
    Fatal = 4,
    /// `fmi2Pending` (FMI 2.0 only)
    Pending = 5,
}

/// The opaque instance pointer handed to the host (`fmi2Component`, `fmi3Instance`): a
/// `*mut Instance<M>`.
pub type Handle = *mut c_void;

/// An opaque saved state (`fmi2FMUstate`, `fmi3FMUState`).
pub type FmuState = *mut c_void;
