//! The FMI 2.0 side of the host: loads an FMI 2.0 Co-Simulation FMU as a master does and wraps
//! its C API safely, beside the FMI 3.0 side in [`crate::fmi3`], with the same file names.
//!
//! What is FMI 2.0's own (FMI 2.0.4): the library is in `binaries/<platform>/` ([`PLATFORM`],
//! `linux64`, `win64`, `darwin64`); the modelDescription names a `guid`; the logger is variadic
//! ([`logger`], in C); `fmi2Instantiate` takes the resources as a `file:` URI; initialization
//! is `fmi2SetupExperiment` then `fmi2EnterInitializationMode`; values are read and written as
//! `Real`, `Integer` (enumerations too) and `Boolean`; `fmi2DoStep` reports only a status, the
//! rest through the `fmi2Get*Status` functions. What is the same for both versions (opening the
//! FMU, the variables by name, the logger's records, FMU-state handles, the error type) is at
//! the crate's root.
//!
//! ```no_run
//! # fn main() -> Result<(), fmu_host::Error> {
//! let lib = fmu_host::fmi2::Library::load("DualArmPlant.fmu")?;
//! let u1 = lib.vr("u[1]").ok_or_else(|| fmu_host::Error::Usage("no u[1]".into()))?;
//! let mut inst = lib.instantiate("plant")?;
//! inst.initialize(0.0, None)?;
//! inst.set_real(&[u1], &[1.0])?;
//! inst.do_step(0.0, 1e-3)?;
//! # Ok(()) }
//! ```

pub mod description;
pub mod ffi;
pub mod logger;

mod instance;
mod library;
mod model_exchange;

pub use description::{Description, EnumerationType, Item};
pub use ffi::MeFunctions;
pub use instance::Instance;
pub use library::{binary_path, Library, PLATFORM};
