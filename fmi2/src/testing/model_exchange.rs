//! The ten Model Exchange calls and their arguments, described once for the layer's call matrix
//! (valid arguments) and the fuzz target that drives ME call sequences (arguments from its
//! pools): [`MeArgs`] says what to pass, [`call_model_exchange`] makes the call and reports what
//! it wrote.

use std::ptr::{null, null_mut};

use crate::api;
use crate::ffi::{Boolean, Component, EventInfo, TRUE};
use crate::state::Function;
use crate::{Model, Status};

/// The ten functions of Model Exchange only (FMI 2.0.4 3.2), in the order of the header.
pub const ME_FUNCTIONS: [Function; 10] = [
    Function::EnterEventMode,
    Function::NewDiscreteStates,
    Function::EnterContinuousTimeMode,
    Function::CompletedIntegratorStep,
    Function::SetTime,
    Function::SetContinuousStates,
    Function::GetDerivatives,
    Function::GetEventIndicators,
    Function::GetContinuousStates,
    Function::GetNominalsOfContinuousStates,
];

/// The number of continuous states of `M` (its `der(...)` variables).
pub fn states_of<M: Model>() -> usize {
    M::variables()
        .iter()
        .filter(|v| v.derivative_of.is_some())
        .count()
}

/// The number of event indicators of `M`.
pub fn indicators_of<M: Model>() -> usize {
    M::EVENT_INDICATORS
}

/// The arguments of one Model Exchange call (each function reads those it takes).
#[derive(Debug, Clone, PartialEq)]
pub struct MeArgs {
    /// The length passed with the array (nx, ni).
    pub len: usize,
    /// The array passed as NULL.
    pub null_array: bool,
    /// fmi2SetContinuousStates: the states (as many as `len`, the array is that long).
    pub values: Vec<f64>,
    /// fmi2SetTime.
    pub time: f64,
    /// fmi2NewDiscreteStates' eventInfo, fmi2CompletedIntegratorStep's two flags: NULL.
    pub null_out: bool,
    /// fmi2CompletedIntegratorStep's noSetFMUStatePriorToCurrentPoint.
    pub no_set_fmu_state_prior: Boolean,
}

impl MeArgs {
    /// Valid arguments for `f` on an instance of `M` whose states are `x` (only
    /// fmi2SetContinuousStates reads them) at time `t`.
    pub fn valid<M: Model>(f: Function, x: &[f64], t: f64) -> Self {
        let len = match f {
            Function::GetEventIndicators => indicators_of::<M>(),
            _ => states_of::<M>(),
        };
        MeArgs {
            len,
            null_array: false,
            values: x.to_vec(),
            time: t,
            null_out: false,
            no_set_fmu_state_prior: TRUE,
        }
    }
}

/// What a Model Exchange call returned and wrote.
#[derive(Debug, Clone)]
pub struct MeResult {
    pub status: Status,
    /// For the functions with outputs: whether the call wrote them (each starts at a marker,
    /// NaN or 7).
    pub wrote: Option<bool>,
    /// The array a getter filled (NaN where it wrote nothing).
    pub values: Vec<f64>,
    /// fmi2NewDiscreteStates' eventInfo, where it wrote it.
    pub info: Option<EventInfo>,
    /// fmi2CompletedIntegratorStep's enterEventMode and terminateSimulation.
    pub flags: Option<(Boolean, Boolean)>,
}

impl MeResult {
    fn plain(status: Status) -> Self {
        MeResult {
            status,
            wrote: None,
            values: Vec::new(),
            info: None,
            flags: None,
        }
    }
}

/// A marker eventInfo: no field a call leaves so.
const MARKER_INFO: EventInfo = EventInfo {
    new_discrete_states_needed: 7,
    terminate_simulation: 7,
    nominals_of_continuous_states_changed: 7,
    values_of_continuous_states_changed: 7,
    next_event_time_defined: 7,
    next_event_time: f64::NAN,
};

/// Calls Model Exchange function `f` (one of [`ME_FUNCTIONS`]) on `c` with `args`.
///
/// # Safety
/// `c` is NULL or a live instance of `M`, no other call on it running.
pub unsafe fn call_model_exchange<M: Model>(c: Component, f: Function, args: &MeArgs) -> MeResult {
    // An array of `len` values (the values set, or NaN markers for a getter), or NULL.
    let mut array: Vec<f64> = if f == Function::SetContinuousStates {
        let mut v = args.values.clone();
        v.resize(args.len, 0.0);
        v
    } else {
        vec![f64::NAN; args.len]
    };
    let ptr = if args.null_array {
        null_mut()
    } else {
        array.as_mut_ptr()
    };
    let get = |status: Status, array: Vec<f64>| {
        let wrote = !args.null_array && array.iter().any(|v| !v.is_nan());
        MeResult {
            status,
            wrote: Some(wrote || (status == Status::Ok && array.is_empty())),
            values: array,
            info: None,
            flags: None,
        }
    };
    // SAFETY (every call): the caller's contract on `c`; every array has the length passed.
    unsafe {
        match f {
            Function::EnterEventMode => MeResult::plain(api::enter_event_mode::<M>(c)),
            Function::EnterContinuousTimeMode => MeResult::plain(api::enter_continuous_time_mode::<M>(c)),
            Function::NewDiscreteStates => {
                let mut info = MARKER_INFO;
                let p = if args.null_out { null_mut() } else { &mut info };
                let status = api::new_discrete_states::<M>(c, p);
                let wrote = info.next_event_time_defined != 7;
                MeResult {
                    wrote: Some(wrote),
                    info: wrote.then_some(info),
                    ..MeResult::plain(status)
                }
            }
            Function::CompletedIntegratorStep => {
                let (mut enter, mut terminate) = (7, 7);
                let (pe, pt) = if args.null_out {
                    (null_mut(), null_mut())
                } else {
                    (&mut enter as *mut Boolean, &mut terminate as *mut Boolean)
                };
                let status = api::completed_integrator_step::<M>(c, args.no_set_fmu_state_prior, pe, pt);
                let wrote = enter != 7 || terminate != 7;
                MeResult {
                    wrote: Some(wrote),
                    flags: wrote.then_some((enter, terminate)),
                    ..MeResult::plain(status)
                }
            }
            Function::SetTime => MeResult::plain(api::set_time::<M>(c, args.time)),
            Function::SetContinuousStates => {
                let p = if args.null_array { null() } else { array.as_ptr() };
                MeResult::plain(api::set_continuous_states::<M>(c, p, args.len))
            }
            Function::GetDerivatives => get(api::get_derivatives::<M>(c, ptr, args.len), array),
            Function::GetEventIndicators => get(api::get_event_indicators::<M>(c, ptr, args.len), array),
            Function::GetContinuousStates => get(api::get_continuous_states::<M>(c, ptr, args.len), array),
            Function::GetNominalsOfContinuousStates => get(
                api::get_nominals_of_continuous_states::<M>(c, ptr, args.len),
                array,
            ),
            other => panic!("{} is no Model Exchange function", other.name()),
        }
    }
}
