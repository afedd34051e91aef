//! What the closed loop needs of an FMI version: an imported FMU's variables by name, and the
//! calls of one Co-Simulation instance, so that one loop makes the same calls on FMI 2.0 and 3.0.

use std::path::Path;

use crate::{Error, Law};

/// The base type a variable must have, as the loop uses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// FMI 2.0 `Real`, FMI 3.0 `Float64`.
    Real,
    /// `Boolean`.
    Boolean,
    /// An `Enumeration` (FMI 2.0 also takes an `Integer`, as before).
    Enumeration,
}

/// An FMI version as this master imports it through the `fmi` crate.
pub trait Version {
    /// "FMI 2.0" or "FMI 3.0", for messages.
    const NAME: &'static str;
    /// An extracted FMU with its parsed modelDescription.
    type Import;
    /// One Co-Simulation instance.
    type Instance: Calls;

    /// Extracts `<fmu_dir>/<model>.fmu` and parses its modelDescription.
    fn import(fmu_dir: &Path, model: &'static str) -> Result<Self::Import, Error>;
    /// The value reference of the variable `name`, which must be of `kind`.
    fn vr(imp: &Self::Import, model: &'static str, name: &str, kind: Kind) -> Result<u32, Error>;
    /// The items of the type of the Enumeration variable `name`, in declaration order.
    fn items(imp: &Self::Import, model: &'static str, name: &str) -> Result<Vec<Law>, Error>;
    /// The names of every `Real` / `Float64` output, in modelDescription order.
    fn real_outputs(imp: &Self::Import) -> Vec<String>;
    /// A new Co-Simulation instance named `name`, not visible, logging off.
    fn instantiate(imp: &Self::Import, model: &'static str, name: &str) -> Result<Self::Instance, Error>;
}

/// An instance of the `fmi` crate's type `I` of one version, and the model it is of (for
/// messages); [`Calls`] is implemented for each version's `I`.
pub struct Instance<I> {
    pub(crate) inst: I,
    pub(crate) model: &'static str,
}

/// The calls the closed loop makes on an instance, each an error naming the model and the C
/// function when it does not return OK or Warning.
pub trait Calls {
    /// Into Initialization Mode for the experiment [start, stop] (FMI 2.0: fmi2SetupExperiment
    /// then fmi2EnterInitializationMode; FMI 3.0: fmi3EnterInitializationMode), no tolerance.
    fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), Error>;
    fn exit_initialization(&mut self) -> Result<(), Error>;
    /// Sets an Enumeration variable to an item's value.
    fn set_enumeration(&mut self, vr: u32, value: i64) -> Result<(), Error>;
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Error>;
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Error>;
    fn set_booleans(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Error>;
    fn get_booleans(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), Error>;
    /// One communication step [t, t + h]; an FMU that asks for anything but the next step
    /// (FMI 3.0: an event, early return, termination) is an error here.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error>;
    fn terminate(&mut self) -> Result<(), Error>;
}
