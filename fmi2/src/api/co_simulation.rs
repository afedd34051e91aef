//! The Co-Simulation functions: steps, the fmi2Get*Status family, the input and output
//! derivative functions.
//!
//! This layer offers no input or output derivatives: those functions refuse, as its
//! modelDescription says. The status family belongs to Co-Simulation: an instance made for
//! Model Exchange is refused in every state (the table lets Terminated through, a state both
//! interfaces share).

use libc::c_int;

use crate::ffi::{Boolean, Component, FmiString, Status, LAST_SUCCESSFUL_TIME, TERMINATED};
use crate::state::Function;
use fmu_core::api::guard::{guard, ok, unsupported};
use fmu_core::api::pointers::out;
use fmu_core::logging::Category;
use fmu_core::outcome::Failure;
use fmu_core::{Instance, Interface, Model};

/// Refuses a Co-Simulation status call on an instance made for Model Exchange.
fn co_simulation<M: Model>(inst: &Instance<M>) -> Result<(), Failure> {
    if inst.interface() == Interface::CoSimulation {
        Ok(())
    } else {
        Err(Failure::refused(
            "the instance was made for Model Exchange, not for Co-Simulation",
        ))
    }
}

/// `fmi2SetRealInputDerivatives`: not offered (canInterpolateInputs="false").
pub unsafe fn set_real_input_derivatives<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetRealInputDerivatives, |_| {
            unsupported("inputs are held constant over a step (canInterpolateInputs=\"false\")")
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not offered (maxOutputDerivativeOrder="0").
pub unsafe fn get_real_output_derivatives<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetRealOutputDerivatives, |_| {
            unsupported("the FMU provides no output derivatives (maxOutputDerivativeOrder=\"0\")")
        })
    }
}

/// `fmi2DoStep`.
pub unsafe fn do_step<M: Model>(c: Component, t: f64, h: f64, _no_set_fmu_state_prior: Boolean) -> Status {
    unsafe {
        guard::<M, _>(c, Function::DoStep, |inst| {
            if inst.log().is_enabled(Category::Calls) {
                inst.log().message(
                    Status::Ok,
                    Category::Calls,
                    &format!("fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h})"),
                );
            }
            ok(inst.do_step(t, h))
        })
    }
}

/// `fmi2CancelStep`: steps are synchronous, so there is never one to cancel.
pub unsafe fn cancel_step<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M, _>(c, Function::CancelStep, |_| {
            unsupported("no asynchronous step to cancel")
        })
    }
}

/// `fmi2GetStatus`: only fmi2DoStepStatus exists, and only after fmi2Pending, which never happens.
pub unsafe fn get_status<M: Model>(c: Component, kind: c_int, value: *mut Status) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetStatus, |inst| {
            co_simulation(inst)?;
            out(value, "value")?;
            Err(Failure::refused(format!(
                "status kind {kind} is not available: fmi2DoStep never returns fmi2Pending (canRunAsynchronuously=\"false\")"
            )))
        })
    }
}

/// `fmi2GetRealStatus`: fmi2LastSuccessfulTime.
pub unsafe fn get_real_status<M: Model>(c: Component, kind: c_int, value: *mut f64) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetRealStatus, |inst| {
            co_simulation(inst)?;
            let value = out(value, "value")?;
            if kind != LAST_SUCCESSFUL_TIME {
                return Err(Failure::refused(format!(
                    "status kind {kind} has no Real value (only fmi2LastSuccessfulTime = {LAST_SUCCESSFUL_TIME})"
                )));
            }
            *value = inst.last_successful_time();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetIntegerStatus`: FMI 2.0 defines no Integer status.
pub unsafe fn get_integer_status<M: Model>(c: Component, kind: c_int, value: *mut c_int) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetIntegerStatus, |inst| {
            co_simulation(inst)?;
            out(value, "value")?;
            Err(Failure::refused(format!(
                "status kind {kind} has no Integer value"
            )))
        })
    }
}

/// `fmi2GetBooleanStatus`: fmi2Terminated is always false (the FMU never asks to stop).
pub unsafe fn get_boolean_status<M: Model>(c: Component, kind: c_int, value: *mut Boolean) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetBooleanStatus, |inst| {
            co_simulation(inst)?;
            let value = out(value, "value")?;
            if kind != TERMINATED {
                return Err(Failure::refused(format!(
                    "status kind {kind} has no Boolean value (only fmi2Terminated = {TERMINATED})"
                )));
            }
            *value = 0;
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetStringStatus`: fmi2PendingStatus exists only for asynchronous steps.
pub unsafe fn get_string_status<M: Model>(c: Component, kind: c_int, value: *mut FmiString) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetStringStatus, |inst| {
            co_simulation(inst)?;
            out(value, "value")?;
            Err(Failure::refused(format!(
                "status kind {kind} is not available: fmi2DoStep never returns fmi2Pending"
            )))
        })
    }
}
