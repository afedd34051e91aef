//! The C types of the FMI 3.0 API (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h` of FMI 3.0.2).
//!
//! Values that arrive from the host as enumerations (`fmi3DependencyKind`,
//! `fmi3IntervalQualifier`) are not read by this layer; `fmi3Boolean` is C's `bool`, which the
//! layer receives as a byte and reads as "not zero", so that no host value is undefined
//! behaviour in Rust.

use std::ffi::{c_char, c_void};

/// `fmi3Instance`: the opaque instance pointer handed to the host.
pub type Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the host's pointer, passed back to its callbacks.
pub type InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: an opaque saved state.
pub type FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type ValueReference = u32;
/// `fmi3Boolean` (C99 `bool`), as a byte: 0 is `fmi3False`, anything else true.
pub type Boolean = u8;
/// `fmi3String`.
pub type FmiString = *const c_char;
/// `fmi3Byte`.
pub type Byte = u8;
/// `fmi3Binary`.
pub type Binary = *const u8;
/// `fmi3Clock` (C99 `bool`, as [`Boolean`]).
pub type Clock = u8;
/// `fmi3DependencyKind` (a C enum: an `int`).
pub type DependencyKind = std::ffi::c_int;
/// `fmi3IntervalQualifier` (a C enum: an `int`).
pub type IntervalQualifier = std::ffi::c_int;

/// `fmi3True`.
pub const TRUE: Boolean = 1;
/// `fmi3False`.
pub const FALSE: Boolean = 0;

/// `fmi3Status`: the values both versions share; this layer never returns `Pending`, which
/// FMI 3.0 does not have.
pub use fmu_core::Status;

/// `fmi3LogMessageCallback`.
pub type LogMessageCallback = Option<unsafe extern "C" fn(InstanceEnvironment, Status, FmiString, FmiString)>;
/// `fmi3IntermediateUpdateCallback`: never called (the FMUs declare no intermediate update).
pub type IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        InstanceEnvironment,
        f64,
        Boolean,
        Boolean,
        Boolean,
        Boolean,
        *mut Boolean,
        *mut f64,
    ),
>;
/// `fmi3ClockUpdateCallback`: never called (no Scheduled Execution).
pub type ClockUpdateCallback = Option<unsafe extern "C" fn(InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback`: never called.
pub type PreemptionCallback = Option<unsafe extern "C" fn()>;

/// The untyped pointer of the C API, for the arguments the layer only checks.
pub type Opaque = *mut c_void;
