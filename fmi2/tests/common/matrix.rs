//! The call matrix: one valid call of each function that takes an instance, and what it needs.

use std::ptr::{null, null_mut};

use fmi2::api;
use fmi2::ffi::{FmuState, DO_STEP_STATUS, FALSE, LAST_SUCCESSFUL_TIME, PENDING_STATUS, TERMINATED, TRUE};
use fmi2::state::{Function, State};
use fmi2::testing::{call_model_exchange, states_of, Inst, MeArgs};
use fmi2::Status;

use super::{boolean_var, integer_var, settable_integers, Subject};

/// Every function that takes an instance, except fmi2FreeInstance.
pub const INSTANCE_FUNCTIONS: [Function; 30] = [
    fmi2::state::Function::SetDebugLogging,
    fmi2::state::Function::SetupExperiment,
    fmi2::state::Function::EnterInitializationMode,
    fmi2::state::Function::ExitInitializationMode,
    fmi2::state::Function::Terminate,
    fmi2::state::Function::Reset,
    fmi2::state::Function::GetReal,
    fmi2::state::Function::GetInteger,
    fmi2::state::Function::GetBoolean,
    fmi2::state::Function::GetString,
    fmi2::state::Function::SetReal,
    fmi2::state::Function::SetInteger,
    fmi2::state::Function::SetBoolean,
    fmi2::state::Function::SetString,
    fmi2::state::Function::GetFmuState,
    fmi2::state::Function::SetFmuState,
    fmi2::state::Function::FreeFmuState,
    fmi2::state::Function::SerializedFmuStateSize,
    fmi2::state::Function::SerializeFmuState,
    fmi2::state::Function::DeSerializeFmuState,
    fmi2::state::Function::GetDirectionalDerivative,
    fmi2::state::Function::SetRealInputDerivatives,
    fmi2::state::Function::GetRealOutputDerivatives,
    fmi2::state::Function::DoStep,
    fmi2::state::Function::CancelStep,
    fmi2::state::Function::GetStatus,
    fmi2::state::Function::GetRealStatus,
    fmi2::state::Function::GetIntegerStatus,
    fmi2::state::Function::GetBooleanStatus,
    fmi2::state::Function::GetStringStatus,
];

pub use fmi2::testing::ME_FUNCTIONS;

/// What a valid call needs: an FMU state saved from this instance and its serialized bytes,
/// and the FMU's time for fmi2DoStep.
pub struct CallContext {
    pub saved: FmuState,
    pub bytes: Vec<u8>,
    pub time: f64,
}

/// The result of a call: its status, and for functions with an output argument whether the
/// output was written.
#[derive(Debug)]
pub struct CallResult {
    pub status: Status,
    pub wrote: Option<bool>,
}

/// Calls `f` with valid arguments. FMU states the call creates are freed again.
pub fn call_valid<M: Subject>(inst: &Inst<M>, f: Function, ctx: &mut CallContext) -> CallResult {
    let c = inst.c();
    let state = inst.state();
    let plain = |status| CallResult { status, wrote: None };
    let wrote = |status, w: bool| CallResult {
        status,
        wrote: Some(w),
    };
    // A state the call created is freed (checking the call did create one).
    let created = |status, mut slot: FmuState| {
        let w = !slot.is_null();
        if w {
            assert_eq!(inst.free_state(&mut slot), Status::Ok);
        }
        wrote(status, w)
    };
    unsafe {
        match f {
            Function::SetDebugLogging => plain(api::set_debug_logging::<M>(
                fmi2::state::Function::SetDebugLogging,
                c,
                TRUE,
                0,
                null(),
            )),
            Function::SetupExperiment => plain(api::setup_experiment::<M>(c, FALSE, 0.0, 0.0, FALSE, 0.0)),
            Function::EnterInitializationMode => plain(api::enter_initialization_mode::<M>(c)),
            Function::ExitInitializationMode => plain(api::exit_initialization_mode::<M>(
                fmi2::state::Function::ExitInitializationMode,
                c,
            )),
            Function::Terminate => plain(api::terminate::<M>(Function::Terminate, c)),
            Function::Reset => plain(api::reset::<M>(Function::Reset, c)),
            Function::GetReal => {
                let (s, v) = inst.get_real(&[M::real_outputs()[0].vr]);
                wrote(s, !v[0].is_nan())
            }
            Function::GetInteger => {
                let (s, v) = inst.get_integer(&[integer_var::<M>().vr]);
                wrote(s, v[0] != i32::MIN)
            }
            Function::GetBoolean => {
                let (s, v) = inst.get_boolean(&[boolean_var::<M>().vr]);
                wrote(s, v[0] != -7)
            }
            // No model has a String variable: the valid call is the empty one.
            Function::GetString => plain(api::get_string::<M>(c, null(), 0, null_mut())),
            Function::SetReal => plain(inst.set(&M::real_input())),
            // Where no variable of the type may be set in this state, the valid call is the
            // empty one (the call sequence is checked all the same).
            Function::SetInteger => plain(match settable_integers::<M>(state).first() {
                Some(s) => inst.set(s),
                None => api::set_integer::<M>(c, null(), 0, null()),
            }),
            Function::SetBoolean => plain(match M::boolean_input() {
                Some(s) => inst.set(&s),
                None => api::set_boolean::<M>(c, null(), 0, null()),
            }),
            Function::SetString => plain(api::set_string::<M>(c, null(), 0, null())),
            Function::GetFmuState => {
                let mut slot = null_mut();
                let s = api::get_fmu_state::<M>(Function::GetFmuState, c, &mut slot);
                created(s, slot)
            }
            Function::SetFmuState => plain(api::set_fmu_state::<M>(Function::SetFmuState, c, ctx.saved)),
            Function::FreeFmuState => {
                let before = ctx.saved;
                let s = api::free_fmu_state::<M>(Function::FreeFmuState, c, &mut ctx.saved);
                assert!(ctx.saved.is_null() || ctx.saved == before);
                wrote(s, ctx.saved.is_null())
            }
            Function::SerializedFmuStateSize => {
                let (s, size) = inst.state_size(ctx.saved);
                if s == Status::Ok {
                    assert_eq!(size, ctx.bytes.len());
                }
                wrote(s, size != usize::MAX)
            }
            Function::SerializeFmuState => {
                let mut buf = vec![0xAAu8; ctx.bytes.len()];
                let s = api::serialize_fmu_state::<M>(
                    fmi2::state::Function::SerializeFmuState,
                    c,
                    ctx.saved,
                    buf.as_mut_ptr().cast(),
                    buf.len(),
                );
                if s == Status::Ok {
                    assert_eq!(buf, ctx.bytes);
                }
                wrote(s, buf.iter().any(|&b| b != 0xAA))
            }
            Function::DeSerializeFmuState => {
                let mut slot = null_mut();
                let s = inst.deserialize(&ctx.bytes, &mut slot);
                created(s, slot)
            }
            Function::GetDirectionalDerivative => plain(api::get_directional_derivative::<M>(
                c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                null_mut(),
            )),
            Function::SetRealInputDerivatives => plain(api::set_real_input_derivatives::<M>(c)),
            Function::GetRealOutputDerivatives => plain(api::get_real_output_derivatives::<M>(c)),
            Function::DoStep => plain(api::do_step::<M>(c, ctx.time, M::H, TRUE)),
            Function::CancelStep => plain(api::cancel_step::<M>(c)),
            Function::GetStatus => {
                let mut v = Status::Pending;
                let s = api::get_status::<M>(c, DO_STEP_STATUS, &mut v);
                wrote(s, v != Status::Pending)
            }
            Function::GetRealStatus => {
                let (s, v) = inst.real_status(LAST_SUCCESSFUL_TIME);
                wrote(s, !v.is_nan())
            }
            Function::GetIntegerStatus => {
                let mut v = i32::MIN;
                let s = api::get_integer_status::<M>(c, DO_STEP_STATUS, &mut v);
                wrote(s, v != i32::MIN)
            }
            Function::GetBooleanStatus => {
                let (s, v) = inst.boolean_status(TERMINATED);
                wrote(s, v != -7)
            }
            Function::GetStringStatus => {
                let marker = c"untouched".as_ptr();
                let mut v = marker;
                let s = api::get_string_status::<M>(c, PENDING_STATUS, &mut v);
                wrote(s, v != marker)
            }
            Function::FreeInstance => unreachable!("not called through call_valid"),
            Function::EnterEventMode
            | Function::NewDiscreteStates
            | Function::EnterContinuousTimeMode
            | Function::CompletedIntegratorStep
            | Function::SetTime
            | Function::SetContinuousStates
            | Function::GetDerivatives
            | Function::GetEventIndicators
            | Function::GetContinuousStates
            | Function::GetNominalsOfContinuousStates => {
                // The states to set are the instance's own, where it may be asked for them
                // without a side effect (in Continuous-Time Mode, the one state that sets them).
                let x = if state == State::ContinuousTimeMode {
                    let args = MeArgs::valid::<M>(Function::GetContinuousStates, &[], ctx.time);
                    let r = call_model_exchange::<M>(c, Function::GetContinuousStates, &args);
                    assert_eq!(r.status, Status::Ok);
                    r.values
                } else {
                    vec![0.0; states_of::<M>()]
                };
                let r = call_model_exchange::<M>(c, f, &MeArgs::valid::<M>(f, &x, ctx.time));
                CallResult {
                    status: r.status,
                    wrote: r.wrote,
                }
            }
        }
    }
}

/// Whether a valid call of `f` on an instance of `M`, where allowed, succeeds. The others are
/// optional features the FMU declares it does not offer (the directional derivatives where `M`
/// has none, input and output derivatives, and status kinds that only exist for asynchronous
/// steps): they return fmi2Error with a reason.
pub fn succeeds_when_allowed<M: fmu_core::ModelExchange>(f: Function) -> bool {
    if f == Function::GetDirectionalDerivative {
        return M::DIRECTIONAL_DERIVATIVES;
    }
    !matches!(
        f,
        Function::SetRealInputDerivatives
            | Function::GetRealOutputDerivatives
            | Function::CancelStep
            | Function::GetStatus
            | Function::GetIntegerStatus
            | Function::GetStringStatus
    )
}

/// A context for `call_valid`: an FMU state saved right after instantiation.
pub fn context<M: Subject>(inst: &Inst<M>) -> CallContext {
    assert_eq!(inst.state(), State::Instantiated);
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    let bytes = inst.serialize(saved);
    CallContext {
        saved,
        bytes,
        time: 0.0,
    }
}

/// Frees the context's state where the instance still allows it.
pub fn release<M: Subject>(inst: &Inst<M>, ctx: &mut CallContext) {
    if !ctx.saved.is_null() && inst.state() != State::Fatal {
        assert_eq!(inst.free_state(&mut ctx.saved), Status::Ok);
    }
}
