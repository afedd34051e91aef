//! The FMI 3.0 side of the host: loads an FMI 3.0 Co-Simulation FMU as a master does and wraps
//! its C API safely, beside the FMI 2.0 side in [`crate::fmi2`], with the same file names.
//!
//! What differs from FMI 2.0 (FMI 3.0.2): the library is in `binaries/<arch>-<sys>/` (2.5.1.4,
//! [`PLATFORM`]); the modelDescription names an `instantiationToken` instead of a GUID; the
//! logger is not variadic ([`logger`]); `fmi3InstantiateCoSimulation` takes the resources as a
//! native path; initialization takes tolerance, start and stop time
//! (`fmi3EnterInitializationMode`, no `SetupExperiment`); values are read and written by C type
//! (`Float64`, `Int32`, `Int64` for enumerations, `Boolean`) with the array length; `fmi3DoStep`
//! reports what the step reached in four output arguments ([`StepOutcome`]) instead of the
//! `fmi2Get*Status` functions. What is the same for both versions (unpacking, the variables by
//! name, the logger's records, FMU-state handles, the error type) is shared with the FMI 2.0
//! code at the crate's root.
//!
//! ```no_run
//! # fn main() -> Result<(), fmu_host::Error> {
//! let lib = fmu_host::fmi3::Library::load("DualArmPlant.fmu")?;
//! let u = lib.vrs(&["u[1]"])?;
//! let mut inst = lib.instantiate("plant")?;
//! inst.initialize(0.0, None)?;
//! inst.set_float64(&u, &[1.0])?;
//! let step = inst.do_step(0.0, 1e-3)?;
//! assert_eq!(step.last_successful_time, 1e-3);
//! # Ok(()) }
//! ```

pub mod description;
pub mod ffi;
pub mod logger;

mod instance;
mod library;
mod model_exchange;

pub use description::{Description, EnumerationType};
pub use ffi::MeFunctions;
pub use instance::{Instance, StepOutcome};
pub use library::{binary_path, Library, PLATFORM};
