//! A second, independent co-simulation master for the dual-arm FMUs, FMI 2.0 and FMI 3.0, on
//! the `fmi` crate (rust-fmi) instead of fmpy.
//!
//! It makes the same FMI calls as `python/dualarm/master.py` with the same values in the same
//! order (initialization sequence, Gauss-Seidel stepping with the plant first, parameters as
//! `python/dualarm/paper.py` sets them, the control law named by its item and its value read
//! from the controller's type definitions), so the two masters must produce the same numbers.
//! One loop ([`run_closed_loop`]) runs both versions through [`Version`]: the FMI 3.0 pair,
//! built from the same model code, must give the FMI 2.0 pair's numbers. Any difference points
//! at the FMUs (state leaking between instances, dependence on the host or on the version's
//! layer) or at one of the masters, not at the co-simulation scheme.

mod closed_loop;
mod error;
mod fmi2;
pub mod fmi3;
mod fmu;
mod law;
mod signals;
mod version;

pub use closed_loop::{run_closed_loop, Record};
pub use error::Error;
pub use fmi2::import;
pub use fmi2::V2;
pub use fmi2::{enumeration_items, Item};
pub use fmi3::V3;
pub use fmu::fmu_path;
pub use law::{Law, LAW};
pub use signals::{default_signals, Recording, Side, Signal};
pub use version::{Calls, Instance, Kind, Version};

pub const PLANT: &str = "DualArmPlant";
pub const CONTROLLER: &str = "DualArmController";
