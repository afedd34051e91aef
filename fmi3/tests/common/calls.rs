//! One valid call of each function that takes an instance, and what it needs.

use std::ptr::{null, null_mut};

use fmi3::api;
use fmi3::ffi::{FmuState, FALSE};
use fmi3::state::{Function as F, State};
use fmi3::testing::{vr, Inst};
use fmu_core::api as shared;
use fmu_core::Status;

use super::Subject;

/// What a valid call needs: an FMU state saved from this instance and its serialized bytes,
/// and the FMU's time for fmi3DoStep.
pub struct CallContext {
    pub saved: FmuState,
    pub bytes: Vec<u8>,
    pub time: f64,
}

/// A call's status, and for functions with an output argument whether it was written.
#[derive(Debug)]
pub struct CallResult {
    pub status: Status,
    pub wrote: Option<bool>,
}

/// A context for [`call_valid`]: an FMU state saved right after instantiation.
pub fn context<S: Subject>(inst: &Inst<S>) -> CallContext {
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
pub fn release<S: Subject>(inst: &Inst<S>, ctx: &mut CallContext) {
    if !ctx.saved.is_null() && inst.state() != State::Fatal {
        assert_eq!(inst.free_state(&mut ctx.saved), Status::Ok);
    }
}

/// Calls `f` (not fmi3FreeInstance) with valid arguments. The functions of capabilities the
/// FMUs lack take arguments that the layer does not read. FMU states the call creates are
/// freed again.
pub fn call_valid<S: Subject>(inst: &Inst<S>, f: F, ctx: &mut CallContext) -> CallResult {
    let c = inst.c();
    let state = inst.state();
    let plain = |status| CallResult { status, wrote: None };
    let wrote = |status, w: bool| CallResult {
        status,
        wrote: Some(w),
    };
    let created = |status, mut slot: FmuState| {
        let w = !slot.is_null();
        if w {
            assert_eq!(inst.free_state(&mut slot), Status::Ok);
        }
        wrote(status, w)
    };
    // Fixed parameters may be set before the end of initialization only (3.0.2, 2.3.2-2.3.3);
    // in Continuous-Time Mode only continuous inputs and states (3.2.1).
    let before_steps = matches!(state, State::Instantiated | State::InitializationMode);
    let between_events = state == State::ContinuousTimeMode;
    let nx = S::variables()
        .iter()
        .filter(|v| v.derivative_of.is_some())
        .count();
    // An array call: its status, and whether it wrote (none to write: not asked).
    let filled = |status, values: &[f64]| CallResult {
        status,
        wrote: values.first().map(|v| !v.is_nan()),
    };
    // The empty call of a value function: valid in every state the function is allowed in.
    macro_rules! empty {
        ($function:path, $t:ty, $values:expr) => {
            plain($function(c, null(), 0, $values as $t, 0))
        };
    }
    unsafe {
        match f {
            F::SetDebugLogging => plain(shared::set_debug_logging::<S>(f, c, true, 0, null())),
            F::FreeInstance => unreachable!("not called through call_valid"),
            F::EnterInitializationMode => plain(api::enter_initialization_mode::<S>(
                c, FALSE, 0.0, 0.0, FALSE, 0.0,
            )),
            F::ExitInitializationMode => plain(shared::exit_initialization_mode::<S>(f, c)),
            F::Terminate => plain(shared::terminate::<S>(f, c)),
            F::Reset => plain(shared::reset::<S>(f, c)),
            F::GetFloat64 => {
                let (s, v) = inst.get_f64(&[vr::<S>(S::real_output())]);
                wrote(s, !v[0].is_nan())
            }
            F::GetInt32 => match S::int32() {
                Some((name, _)) => {
                    let (s, v) = inst.get_i32(&[vr::<S>(name)]);
                    wrote(s, v[0] != i32::MIN)
                }
                None => empty!(api::get_int32::<S>, *mut i32, null_mut::<i32>()),
            },
            F::GetInt64 => match S::enumeration() {
                Some((name, _)) => {
                    let (s, v) = inst.get_i64(&[vr::<S>(name)]);
                    wrote(s, v[0] != i64::MIN)
                }
                None => empty!(api::get_int64::<S>, *mut i64, null_mut::<i64>()),
            },
            F::GetBoolean => {
                let (s, v) = inst.get_bool(&[vr::<S>(S::boolean())]);
                wrote(s, v[0].is_some())
            }
            F::GetFloat32 => plain(api::get_none::<S, f32>(f, "Float32", c, null(), 0, null_mut(), 0)),
            F::GetInt8 => plain(api::get_none::<S, i8>(f, "Int8", c, null(), 0, null_mut(), 0)),
            F::GetUInt8 => plain(api::get_none::<S, u8>(f, "UInt8", c, null(), 0, null_mut(), 0)),
            F::GetInt16 => plain(api::get_none::<S, i16>(f, "Int16", c, null(), 0, null_mut(), 0)),
            F::GetUInt16 => plain(api::get_none::<S, u16>(f, "UInt16", c, null(), 0, null_mut(), 0)),
            F::GetUInt32 => plain(api::get_none::<S, u32>(f, "UInt32", c, null(), 0, null_mut(), 0)),
            F::GetUInt64 => plain(api::get_none::<S, u64>(f, "UInt64", c, null(), 0, null_mut(), 0)),
            F::GetString => plain(api::get_string::<S>(c, null(), 0, null_mut(), 0)),
            F::GetBinary => plain(api::get_binary::<S>(c, null(), 0, null_mut(), null_mut(), 0)),
            F::SetFloat64 => {
                let (name, value) = S::real_input();
                plain(inst.set_f64(&[vr::<S>(name)], &[value]))
            }
            F::SetInt32 => match S::int32() {
                Some((name, value)) if before_steps => plain(inst.set_i32(&[vr::<S>(name)], &[value])),
                _ => empty!(api::set_int32::<S>, *const i32, null::<i32>()),
            },
            F::SetInt64 => match S::enumeration() {
                Some((name, value)) if !between_events => plain(inst.set_i64(&[vr::<S>(name)], &[value])),
                _ => empty!(api::set_int64::<S>, *const i64, null::<i64>()),
            },
            F::SetBoolean => match S::boolean_input() {
                Some((name, value)) if !between_events => plain(inst.set_bool(&[vr::<S>(name)], &[value])),
                _ => empty!(api::set_boolean::<S>, *const u8, null::<u8>()),
            },
            F::SetFloat32 => plain(api::set_none::<S, f32>(f, "Float32", c, null(), 0, null(), 0)),
            F::SetInt8 => plain(api::set_none::<S, i8>(f, "Int8", c, null(), 0, null(), 0)),
            F::SetUInt8 => plain(api::set_none::<S, u8>(f, "UInt8", c, null(), 0, null(), 0)),
            F::SetInt16 => plain(api::set_none::<S, i16>(f, "Int16", c, null(), 0, null(), 0)),
            F::SetUInt16 => plain(api::set_none::<S, u16>(f, "UInt16", c, null(), 0, null(), 0)),
            F::SetUInt32 => plain(api::set_none::<S, u32>(f, "UInt32", c, null(), 0, null(), 0)),
            F::SetUInt64 => plain(api::set_none::<S, u64>(f, "UInt64", c, null(), 0, null(), 0)),
            F::SetString => plain(api::set_string::<S>(c, null(), 0, null(), 0)),
            F::SetBinary => plain(api::set_binary::<S>(c, null(), 0, null(), null(), 0)),
            F::GetFmuState => {
                let mut slot = null_mut();
                let s = inst.get_state(&mut slot);
                created(s, slot)
            }
            F::SetFmuState => plain(inst.set_state(ctx.saved)),
            F::FreeFmuState => {
                let before = ctx.saved;
                let s = inst.free_state(&mut ctx.saved);
                assert!(ctx.saved.is_null() || ctx.saved == before);
                wrote(s, ctx.saved.is_null())
            }
            F::SerializedFmuStateSize => {
                let (s, size) = inst.state_size(ctx.saved);
                if s == Status::Ok {
                    assert_eq!(size, ctx.bytes.len());
                }
                wrote(s, size != usize::MAX)
            }
            F::SerializeFmuState => {
                let mut buf = vec![0xAAu8; ctx.bytes.len()];
                let s = shared::serialize_fmu_state::<S>(f, c, ctx.saved, buf.as_mut_ptr().cast(), buf.len());
                if s == Status::Ok {
                    assert_eq!(buf, ctx.bytes);
                }
                wrote(s, buf.iter().any(|&b| b != 0xAA))
            }
            F::DeserializeFmuState => {
                let mut slot = null_mut();
                let s = inst.deserialize(&ctx.bytes, &mut slot);
                created(s, slot)
            }
            F::DoStep => {
                let (s, out) = inst.do_step(ctx.time, S::H);
                wrote(s, out.last_successful_time.is_some())
            }
            F::EnterEventMode => plain(api::enter_event_mode::<S>(c)),
            F::UpdateDiscreteStates => plain(super::update_discrete_states(inst).0),
            F::EnterContinuousTimeMode => plain(api::enter_continuous_time_mode::<S>(c)),
            F::CompletedIntegratorStep => {
                let (mut enter, mut terminate) = (7, 7);
                let s = api::completed_integrator_step::<S>(c, FALSE, &mut enter, &mut terminate);
                wrote(s, enter != 7 && terminate != 7)
            }
            F::SetTime => plain(api::set_time::<S>(c, ctx.time)),
            F::SetContinuousStates => {
                // The states the instance has, where they can be read (Continuous-Time Mode);
                // elsewhere the call is refused for its state before it reads them.
                let mut x = vec![0.0; nx];
                if between_events {
                    assert_eq!(api::get_continuous_states::<S>(c, x.as_mut_ptr(), nx), Status::Ok);
                }
                plain(api::set_continuous_states::<S>(c, x.as_ptr(), nx))
            }
            F::GetContinuousStateDerivatives => {
                let mut dx = vec![f64::NAN; nx];
                let s = api::get_continuous_state_derivatives::<S>(c, dx.as_mut_ptr(), nx);
                filled(s, &dx)
            }
            F::GetEventIndicators => {
                let mut z = vec![f64::NAN; S::EVENT_INDICATORS];
                let s = api::get_event_indicators::<S>(c, z.as_mut_ptr(), z.len());
                filled(s, &z)
            }
            F::GetContinuousStates => {
                let mut x = vec![f64::NAN; nx];
                let s = api::get_continuous_states::<S>(c, x.as_mut_ptr(), nx);
                filled(s, &x)
            }
            F::GetNominalsOfContinuousStates => {
                let mut x = vec![f64::NAN; nx];
                let s = api::get_nominals_of_continuous_states::<S>(c, x.as_mut_ptr(), nx);
                filled(s, &x)
            }
            F::GetNumberOfEventIndicators => {
                let mut n = usize::MAX;
                let s = api::get_number_of_event_indicators::<S>(c, &mut n);
                wrote(s, n != usize::MAX)
            }
            F::GetNumberOfContinuousStates => {
                let mut n = usize::MAX;
                let s = api::get_number_of_continuous_states::<S>(c, &mut n);
                wrote(s, n != usize::MAX)
            }
            F::GetDirectionalDerivative | F::GetAdjointDerivative => {
                // d output / d input, one of each.
                let u = [vr::<S>(S::real_output())];
                let k = [vr::<S>(S::real_input().0)];
                let (seed, mut out) = ([1.0], [f64::NAN]);
                let j = api::Jacobian {
                    unknowns: (u.as_ptr(), 1),
                    knowns: (k.as_ptr(), 1),
                    seed: (seed.as_ptr(), 1),
                    sensitivity: (out.as_mut_ptr(), 1),
                };
                let s = if f == F::GetDirectionalDerivative {
                    api::get_directional_derivative::<S>(c, j)
                } else {
                    api::get_adjoint_derivative::<S>(c, j)
                };
                wrote(s, !out[0].is_nan())
            }
            // The functions of capabilities the FMUs lack (the macro passes no argument on).
            _ => plain(api::refused::<S>(c, f)),
        }
    }
}
