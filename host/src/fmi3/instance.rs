//! One FMI 3.0 Co-Simulation instance: the safe wrappers of the fmi3 calls on it, its FMU
//! states as handles it owns, and `fmi3FreeInstance` when it is dropped.

use std::sync::Arc;

use crate::fmi3::ffi::{self, Boolean, Functions, RawStatus};
use crate::fmi3::library::Shared;
use crate::logger::Environment;
use crate::states::States;
use crate::{Error, Result, Status};

/// What `fmi3DoStep` returns besides its status (3.0.2, 4.2.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// `eventHandlingNeeded`.
    pub event_handling_needed: bool,
    /// `terminateSimulation`.
    pub terminate_simulation: bool,
    /// `earlyReturn`.
    pub early_return: bool,
    /// `lastSuccessfulTime`: the time the step reached.
    pub last_successful_time: f64,
}

/// One FMI 3.0 instance. Dropping it frees its FMU states and the instance.
pub struct Instance {
    pub(crate) shared: Arc<Shared>,
    pub(crate) c: ffi::Instance,
    env: Box<Environment>,
    states: States,
}

// SAFETY: FMI 3.0 (2.2.1) lets a host call an instance from any thread as long as calls do not
// overlap, which `&mut self` on every call ensures; the FMUs of this project share no mutable
// state between instances.
unsafe impl Send for Instance {}

/// The wrappers of `fmi3Get<Type>` and `fmi3Set<Type>` for one C type.
macro_rules! values {
    ($($get:ident, $get_into:ident, $set:ident, $ty:ty, $zero:expr, $get_c:literal, $set_c:literal;)*) => {$(
        #[doc = concat!("`", $get_c, "` into `out` (as long as `vrs`: scalars only).")]
        pub fn $get_into(&mut self, vrs: &[u32], out: &mut [$ty]) -> Result<()> {
            Error::same_length(vrs.len(), out.len())?;
            // SAFETY: both arrays have `vrs.len()` elements.
            self.call($get_c, |f, c| unsafe {
                (f.$get)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
            })
        }

        #[doc = concat!("`", $get_c, "` (scalars only).")]
        pub fn $get(&mut self, vrs: &[u32]) -> Result<Vec<$ty>> {
            let mut out = vec![$zero; vrs.len()];
            self.$get_into(vrs, &mut out)?;
            Ok(out)
        }

        #[doc = concat!("`", $set_c, "` (scalars only).")]
        pub fn $set(&mut self, vrs: &[u32], values: &[$ty]) -> Result<()> {
            Error::same_length(vrs.len(), values.len())?;
            // SAFETY: both arrays have `vrs.len()` elements.
            self.call($set_c, |f, c| unsafe {
                (f.$set)(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
            })
        }
    )*};
}

impl Instance {
    /// The instance pointer, for tests that call [`crate::fmi3::Library::functions`] directly.
    pub fn instance(&self) -> ffi::Instance {
        self.c
    }

    /// `fmi3EnterInitializationMode`.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        // SAFETY: plain values.
        self.call("fmi3EnterInitializationMode", |f, c| unsafe {
            (f.enter_initialization_mode)(
                c,
                Boolean::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi3ExitInitializationMode`: without event mode, the instance is in Step Mode after it.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi3ExitInitializationMode", |f, c| unsafe {
            (f.exit_initialization_mode)(c)
        })
    }

    /// Enter and exit initialization mode, with no tolerance.
    pub fn initialize(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        self.enter_initialization_mode(None, start, stop)?;
        self.exit_initialization_mode()
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi3Terminate", |f, c| unsafe { (f.terminate)(c) })
    }

    /// `fmi3Reset`.
    pub fn reset(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi3Reset", |f, c| unsafe { (f.reset)(c) })
    }

    values! {
        get_float64, get_float64_into, set_float64, f64, 0.0, "fmi3GetFloat64", "fmi3SetFloat64";
        get_int32, get_int32_into, set_int32, i32, 0, "fmi3GetInt32", "fmi3SetInt32";
        get_int64, get_int64_into, set_int64, i64, 0, "fmi3GetInt64", "fmi3SetInt64";
    }

    /// `fmi3GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
        let mut out: Vec<Boolean> = vec![0; vrs.len()];
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi3GetBoolean", |f, c| unsafe {
            (f.get_boolean)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        })?;
        Ok(out.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi3SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        Error::same_length(vrs.len(), values.len())?;
        let raw: Vec<Boolean> = values.iter().map(|&b| Boolean::from(b)).collect();
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi3SetBoolean", |f, c| unsafe {
            (f.set_boolean)(c, vrs.as_ptr(), vrs.len(), raw.as_ptr(), raw.len())
        })
    }

    /// `fmi3DoStep` with noSetFMUStatePriorToCurrentPoint = true, as fmpy calls it. A failed
    /// step is an [`Error::Call`] whose [`Error::status`] says Discard or Error.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome> {
        let (mut event, mut terminate, mut early) = (0u8, 0u8, 0u8);
        let mut last = f64::NAN;
        // SAFETY: plain values and valid out-parameters.
        self.call("fmi3DoStep", |f, c| unsafe {
            (f.do_step)(c, t, h, 1, &mut event, &mut terminate, &mut early, &mut last)
        })?;
        Ok(StepOutcome {
            event_handling_needed: event != 0,
            terminate_simulation: terminate != 0,
            early_return: early != 0,
            last_successful_time: last,
        })
    }

    /// `fmi3FreeInstance` (also done by dropping).
    pub fn free(self) {}
}

/// `fmi3Status`: the values of `fmi2Status` without `fmi2Pending`, so 5 is no status here.
fn status(raw: RawStatus) -> Status {
    match Status::from_raw(raw) {
        Status::Pending => Status::Invalid(raw),
        s => s,
    }
}

crate::instance_methods::instance_methods!(
    Instance,
    ffi::Instance,
    status,
    "fmi3SetDebugLogging",
    ffi::Byte,
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState"
);
