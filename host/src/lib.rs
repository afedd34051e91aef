//! A small FMI 2.0 and FMI 3.0 Co-Simulation host for tests and benches, on Linux and Windows.
//!
//! It loads an FMU's shared library the way a master does (the library of `binaries/<platform>/`
//! for the platform it is built for, by `dlopen` on Linux and `LoadLibraryEx` with the DLL's
//! folder searched on Windows, then every function of the version, failing with the missing
//! names if one is absent), reads the GUID or instantiation token, the value references and the
//! enumeration items from modelDescription.xml with its own reader (not the exporters' schema
//! types), and passes a logger (FMI 2.0's in C, formatting with `vsnprintf` like fmpy does). The wrappers are safe: slices instead of
//! pointer and length, FMU states as handles owned by their instance, and every instance freed
//! when dropped. An enumeration is set by its item's name, the value read from TypeDefinitions.
//!
//! The two versions are sibling modules with the same file names, [`fmi2`] and [`fmi3`]
//! (`library.rs`, `instance.rs`, `ffi.rs`, `description.rs`, `logger.rs`), on what they share
//! at the root (opening an FMU, the variables by name, the logger's records, FMU-state handles,
//! the errors); [`fmi_version`] tells which an FMU is, and the traits [`Fmu`] and [`Slave`] run
//! either with one code (the closed loop, the programs).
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

pub mod cli;
pub mod closed_loop;
pub mod euler;
pub mod fmi2;
pub mod fmi3;
pub mod logger;
pub mod run_plan;

mod archive;
mod cosim;
mod dynlib;
mod error;
mod instance_methods;
mod interface;
mod items;
mod library;
mod locate;
mod me_methods;
mod model_exchange;
mod states;
mod symbols;
mod variable;
mod version;
mod xml;

pub use model_description::{Causality, Variability};

pub use cosim::{Fmu, Slave};
pub use error::{Error, Result, Status};
pub use library::Options;
pub use locate::{fmu_dir, packaged};
pub use model_exchange::{EventUpdate, ModelExchange, StepEnd};
pub use states::FmuState;
pub use variable::{array_names, Type, Value, Variable};
pub use version::{fmi_version, Version};
