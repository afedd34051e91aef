//! One FMU instance: the safe wrappers of the FMI 2.0 calls on it, its FMU states as handles it
//! owns, and `fmi2FreeInstance` when it is dropped.

use std::ffi::c_char;
use std::sync::Arc;

use crate::fmi2::ffi::{self, Boolean, Component, Functions, RawStatus};
use crate::fmi2::library::Shared;
use crate::logger::Environment;
use crate::states::States;
use crate::{Error, Result, Status};

/// One FMU instance. Dropping it frees its FMU states and the instance.
pub struct Instance {
    pub(crate) shared: Arc<Shared>,
    pub(crate) c: Component,
    env: Box<Environment>,
    states: States,
}

// SAFETY: FMI 2.0 lets a host call an instance from any thread as long as calls do not overlap,
// which `&mut self` on every call ensures; the FMUs of this project share no mutable state
// between instances.
unsafe impl Send for Instance {}

impl Instance {
    /// The instance pointer, for tests that call [`crate::fmi2::Library::functions`] directly.
    pub fn component(&self) -> Component {
        self.c
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<()> {
        // SAFETY: plain values.
        self.call("fmi2SetupExperiment", |f, c| unsafe {
            (f.setup_experiment)(
                c,
                Boolean::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2EnterInitializationMode", |f, c| unsafe {
            (f.enter_initialization_mode)(c)
        })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2ExitInitializationMode", |f, c| unsafe {
            (f.exit_initialization_mode)(c)
        })
    }

    /// Setup, enter and exit initialization mode, with no tolerance.
    pub fn initialize(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        self.setup_experiment(None, start, stop)?;
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2Terminate", |f, c| unsafe { (f.terminate)(c) })
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2Reset", |f, c| unsafe { (f.reset)(c) })
    }

    /// `fmi2GetReal` into `out` (as long as `vrs`).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        Error::same_length(vrs.len(), out.len())?;
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2GetReal", |f, c| unsafe {
            (f.get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; vrs.len()];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        Error::same_length(vrs.len(), values.len())?;
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2SetReal", |f, c| unsafe {
            (f.set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetInteger` (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2GetInteger", |f, c| unsafe {
            (f.get_integer)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })?;
        Ok(out)
    }

    /// `fmi2SetInteger` (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        Error::same_length(vrs.len(), values.len())?;
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2SetInteger", |f, c| unsafe {
            (f.set_integer)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
        let mut out: Vec<Boolean> = vec![0; vrs.len()];
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2GetBoolean", |f, c| unsafe {
            (f.get_boolean)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })?;
        Ok(out.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        Error::same_length(vrs.len(), values.len())?;
        let raw: Vec<Boolean> = values.iter().map(|&b| Boolean::from(b)).collect();
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2SetBoolean", |f, c| unsafe {
            (f.set_boolean)(c, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        })
    }

    /// `fmi2DoStep` with noSetFMUStatePriorToCurrentPoint = true, as fmpy calls it. A failed
    /// step is an [`Error::Call`] whose [`Error::status`] says Discard or Error.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        // SAFETY: plain values.
        self.call("fmi2DoStep", |f, c| unsafe { (f.do_step)(c, t, h, 1) })
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let mut t = f64::NAN;
        // SAFETY: `t` is a valid out-parameter.
        self.call("fmi2GetRealStatus", |f, c| unsafe {
            (f.get_real_status)(c, ffi::LAST_SUCCESSFUL_TIME, &mut t)
        })?;
        Ok(t)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated(&mut self) -> Result<bool> {
        let mut b: Boolean = 0;
        // SAFETY: `b` is a valid out-parameter.
        self.call("fmi2GetBooleanStatus", |f, c| unsafe {
            (f.get_boolean_status)(c, ffi::TERMINATED, &mut b)
        })?;
        Ok(b != 0)
    }

    /// `fmi2FreeInstance` (also done by dropping).
    pub fn free(self) {}
}

crate::instance_methods::instance_methods!(
    Instance,
    Component,
    Status::from_raw,
    "fmi2SetDebugLogging",
    c_char,
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate"
);
