//! `fmi3DoStep`: the step of the shared instance code, its outcome told in FMI 3.0's terms.

use std::ffi::c_void;

use fmu_core::api::guard::guard;
use fmu_core::api::pointers::out;
use fmu_core::call::State as Core;
use fmu_core::instance::Failure;
use fmu_core::{Model, Status};

use crate::ffi::{Boolean, FALSE};
use crate::state::Function;

/// `fmi3DoStep`. The step always either completes or fails: `eventHandlingNeeded`,
/// `terminateSimulation` and `earlyReturn` are false, `lastSuccessfulTime` is the time reached
/// (3.0.2, 4.2.1). A model that could not advance at all (its time still that before the call) gives fmi3Discard
/// and stays in Step Mode, as before the call ("the FMU is in the same state as before the
/// call", 2.2.3); one that stopped inside the step has changed, so FMI 3.0 has no Discard for it:
/// fmi3Error, the instance in Terminated with its values at the time reached, for inspection.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: *mut c_void,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: Boolean,
    event_handling_needed: *mut Boolean,
    terminate_simulation: *mut Boolean,
    early_return: *mut Boolean,
    last_successful_time: *mut f64,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::DoStep, |inst| {
            // Every out-argument is checked before the step, so a refused call changes nothing.
            let event = out(event_handling_needed, "eventHandlingNeeded")?;
            let terminate = out(terminate_simulation, "terminateSimulation")?;
            let early = out(early_return, "earlyReturn")?;
            let reached = out(last_successful_time, "lastSuccessfulTime")?;
            let before = inst.core().time();
            let stepped = inst.do_step(t, h);
            *event = FALSE;
            *terminate = FALSE;
            *early = FALSE;
            *reached = inst.last_successful_time();
            match stepped {
                Ok(()) => Ok(Status::Ok),
                Err(Failure {
                    status: Status::Discard,
                    message,
                }) if inst.core().time() == before => {
                    inst.set_state(Core::StepComplete);
                    Err(Failure {
                        status: Status::Discard,
                        message,
                    })
                }
                Err(Failure {
                    status: Status::Discard,
                    message,
                }) => {
                    inst.set_state(Core::Error);
                    Err(Failure::refused(format!(
                        "{message}; the step ended inside the communication step, at t = {}, which FMI 3.0 can only report as an error: the instance is in Terminated with its values at that time",
                        inst.last_successful_time()
                    )))
                }
                Err(failure) => Err(failure),
            }
        })
    }
}
