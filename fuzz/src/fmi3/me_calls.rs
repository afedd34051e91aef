//! The Model Exchange calls of the `fmi3_me_call_sequence` target, with their arguments read
//! from the input: counts that are right, 0, one off or 1000, NULL arrays and out-pointers,
//! states near the instance's own or from the pool of reals, times ahead, back or non-finite,
//! and directional and adjoint derivatives of fuzzed or valid unknowns and knowns with seeds
//! from the pool. Beside the driver's checks each call is checked for its own promises: a
//! Co-Simulation instance refuses it (the derivatives excepted, which both interfaces have); a
//! successful getter writes a finite value for each of exactly as many states or indicators as
//! the model has, a refused one writes nothing; states set read back bit for bit, the time set
//! is the FMU's; an event update writes flags that are fmi3True or fmi3False and a finite next
//! event time where defined; a completed integrator step asks neither for an event nor to
//! terminate; each mode entered is the instance's state.

use std::ffi::c_void;
use std::ptr::{null, null_mut};

use fmi3::api;
use fmi3::dialect::of_index;
use fmi3::ffi::{Boolean, FALSE, TRUE};
use fmi3::state::Function as F;
use fmu_core::call::State as Core;
use fmu_core::testing::white_box::{instance, state_of, time_of};
use fmu_core::{Interface, Kind, Model, Status};
use model_description::Causality;

use crate::fmi3::call_sequence::{Effect, Fmi3Sequence};
use crate::input::Input;
use crate::me_choice::{Len, Time};
use crate::pools::REALS;

/// Whether `f` is one of the functions this file calls.
pub(crate) fn is_model_exchange(f: F) -> bool {
    matches!(
        f,
        F::EnterEventMode
            | F::UpdateDiscreteStates
            | F::EnterContinuousTimeMode
            | F::CompletedIntegratorStep
            | F::SetTime
            | F::SetContinuousStates
            | F::GetContinuousStateDerivatives
            | F::GetEventIndicators
            | F::GetContinuousStates
            | F::GetNominalsOfContinuousStates
            | F::GetNumberOfEventIndicators
            | F::GetNumberOfContinuousStates
            | F::GetDirectionalDerivative
            | F::GetAdjointDerivative
    )
}

/// The bytes of valid arguments ([`MeArgs::decode`]): the right count, no NULL, a time 1e-3 s
/// ahead, noSetFMUStatePriorToCurrentPoint true, the Jacobian of the derivatives by the states.
pub(crate) const VALID: [u8; 6] = [4, 1, 1, 2, 1, 1];

/// fmi3Boolean bytes, two of them neither fmi3True nor fmi3False.
const BOOLEANS: [Boolean; 4] = [0, 1, 2, 255];

/// The marker an out-argument holds until the layer writes it.
const MARK: Boolean = 7;

/// The arguments of an ME call as the fuzzer chooses them, in the order they are read.
struct MeArgs {
    len: Len,
    /// An array passed as NULL.
    null_array: bool,
    /// The out-argument passed as NULL (by its position, for functions with several).
    null_out: Option<usize>,
    time: Time,
    flag: Boolean,
    /// Which unknowns and knowns (and, with a NULL array, which array is NULL).
    jacobian: u8,
}

impl MeArgs {
    fn decode(input: &mut Input) -> Self {
        MeArgs {
            len: Len::decode(input),
            null_array: input.one_in(10),
            null_out: {
                let b = input.byte();
                b.is_multiple_of(10).then_some(usize::from(b / 10))
            },
            time: Time::decode(input),
            flag: input.pick(&BOOLEANS),
            jacobian: input.byte(),
        }
    }

    /// The out-argument `k` of `n`: NULL if it is the one chosen.
    fn out<T>(&self, k: usize, n: usize, p: *mut T) -> *mut T {
        if self.null_out.is_some_and(|j| j % n == k) {
            null_mut()
        } else {
            p
        }
    }
}

/// A value the layer wrote where it was a NaN marker: none where it refused, all where it
/// succeeded.
fn check_written(f: F, status: Status, values: &[f64], want: usize) {
    if status == Status::Ok {
        assert!(
            values[..want].iter().all(|v| v.is_finite()) && values[want..].iter().all(|v| v.is_nan()),
            "{} succeeded with {values:?} ({want} values expected)",
            f.name()
        );
    } else {
        assert!(
            values.iter().all(|v| v.is_nan()),
            "{} failed but wrote {values:?}",
            f.name()
        );
    }
}

/// The value references of `M`'s Real variables that `keep` chooses, in table order.
fn real_vrs<M: Model>(keep: impl Fn(usize, &fmu_core::Variable<M>) -> bool) -> Vec<u32> {
    M::variables()
        .iter()
        .enumerate()
        .filter(|(i, v)| matches!(v.kind, Kind::Real { .. }) && keep(*i, v))
        .map(|(i, _)| of_index(i))
        .collect()
}

impl<M: Model> Fmi3Sequence<M> {
    /// An ME function with arguments from the input, checked for what it promises beside the
    /// driver's checks.
    ///
    /// # Safety
    /// `c` is NULL or a live instance of `M`.
    pub(crate) unsafe fn perform_model_exchange(
        &mut self,
        f: F,
        c: *mut c_void,
        input: &mut Input,
    ) -> (Status, Effect) {
        let a = MeArgs::decode(input);
        let n = fmi2::testing::states_of::<M>();
        let ni = M::EVENT_INDICATORS;
        // SAFETY (the white-box reads): `c` is live where read, no call running.
        let read = |c: *mut c_void| unsafe {
            let mut x = vec![0.0; n];
            instance::<M>(c).core().model().continuous_states(&mut x);
            (x, time_of::<M>(c), state_of::<M>(c), instance::<M>(c).interface())
        };
        let before = (!c.is_null()).then(|| read(c));
        let (x, t) = before
            .as_ref()
            .map_or((vec![0.0; n], 0.0), |b| (b.0.clone(), b.1));
        let init = before.as_ref().is_some_and(|b| b.2 == Core::InitializationMode);
        let computes = if init { Effect::OnSuccess } else { Effect::None };
        let now = |c: *mut c_void| (!c.is_null()).then(|| read(c));
        let (status, effect) = unsafe {
            match f {
                F::EnterEventMode | F::EnterContinuousTimeMode => {
                    let (status, mode) = if f == F::EnterEventMode {
                        (api::enter_event_mode::<M>(c), Core::EventMode)
                    } else {
                        (api::enter_continuous_time_mode::<M>(c), Core::ContinuousTimeMode)
                    };
                    if status == Status::Ok {
                        assert_eq!(now(c).map(|b| b.2), Some(mode), "{} left another state", f.name());
                    }
                    (status, Effect::OnSuccess)
                }
                F::UpdateDiscreteStates => {
                    let mut flags = [MARK; 5];
                    let mut next = f64::NAN;
                    let [need, terminate, nominals, values, defined] = &mut flags;
                    let status = api::update_discrete_states::<M>(
                        c,
                        api::DiscreteStatesOut {
                            need_update: a.out(0, 6, need),
                            terminate: a.out(1, 6, terminate),
                            nominals_changed: a.out(2, 6, nominals),
                            values_changed: a.out(3, 6, values),
                            next_defined: a.out(4, 6, defined),
                            next_time: a.out(5, 6, &mut next),
                        },
                    );
                    if status == Status::Ok {
                        assert!(
                            flags.iter().all(|&b| b == TRUE || b == FALSE),
                            "fmi3UpdateDiscreteStates wrote {flags:?}"
                        );
                        assert!(
                            flags[4] == FALSE || next.is_finite(),
                            "fmi3UpdateDiscreteStates: next event time {next}"
                        );
                        assert_eq!(now(c).map(|b| b.2), Some(Core::EventMode));
                    } else {
                        assert!(
                            flags == [MARK; 5] && next.is_nan(),
                            "fmi3UpdateDiscreteStates failed but wrote {flags:?} {next}"
                        );
                    }
                    (status, Effect::OnSuccess)
                }
                F::CompletedIntegratorStep => {
                    let (mut enter, mut terminate) = (MARK, MARK);
                    let status = api::completed_integrator_step::<M>(
                        c,
                        a.flag,
                        a.out(0, 2, &mut enter),
                        a.out(1, 2, &mut terminate),
                    );
                    let want = if status == Status::Ok { FALSE } else { MARK };
                    // The models have no step events and never ask to terminate.
                    assert_eq!(
                        (enter, terminate),
                        (want, want),
                        "fmi3CompletedIntegratorStep ({status:?})"
                    );
                    (status, Effect::OnSuccess)
                }
                F::SetTime => {
                    let time = a.time.at(t);
                    let status = api::set_time::<M>(c, time);
                    if status == Status::Ok {
                        assert_eq!(now(c).map(|b| b.1.to_bits()), Some(time.to_bits()), "fmi3SetTime");
                    }
                    (status, Effect::OnSuccess)
                }
                F::SetContinuousStates => {
                    let len = a.len.of(n);
                    // Mostly the instance's own, moved a little; sometimes any real.
                    let values: Vec<f64> = (0..len)
                        .map(|i| match (i <= n).then(|| input.byte()) {
                            Some(0) => input.pick(&REALS),
                            Some(b) => x.get(i).copied().unwrap_or(0.0) + 1e-3 * f64::from(b % 8),
                            None => 0.0,
                        })
                        .collect();
                    let p = if a.null_array { null() } else { values.as_ptr() };
                    let status = api::set_continuous_states::<M>(c, p, len);
                    if status == Status::Ok {
                        let back = now(c).map(|b| b.0).unwrap_or_default();
                        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                        assert!(
                            values.iter().all(|v| v.is_finite()) && bits(&back) == bits(&values),
                            "fmi3SetContinuousStates accepted {values:?}, reads back {back:?}"
                        );
                    }
                    (status, Effect::OnSuccess)
                }
                F::GetContinuousStateDerivatives
                | F::GetEventIndicators
                | F::GetContinuousStates
                | F::GetNominalsOfContinuousStates => {
                    let want = if f == F::GetEventIndicators { ni } else { n };
                    let len = a.len.of(want);
                    let mut v = vec![f64::NAN; len.max(want)];
                    let p = if a.null_array { null_mut() } else { v.as_mut_ptr() };
                    let status = match f {
                        F::GetContinuousStateDerivatives => {
                            api::get_continuous_state_derivatives::<M>(c, p, len)
                        }
                        F::GetEventIndicators => api::get_event_indicators::<M>(c, p, len),
                        F::GetContinuousStates => api::get_continuous_states::<M>(c, p, len),
                        _ => api::get_nominals_of_continuous_states::<M>(c, p, len),
                    };
                    if status == Status::Ok {
                        assert_eq!(len, want, "{} succeeded with a wrong count", f.name());
                    }
                    check_written(f, status, &v, want);
                    let effect = if f == F::GetNominalsOfContinuousStates {
                        Effect::None
                    } else {
                        computes
                    };
                    (status, effect)
                }
                F::GetNumberOfContinuousStates | F::GetNumberOfEventIndicators => {
                    let mut count = usize::MAX;
                    let p = a.out(0, 1, &mut count);
                    let (status, want) = if f == F::GetNumberOfContinuousStates {
                        (api::get_number_of_continuous_states::<M>(c, p), n)
                    } else {
                        (api::get_number_of_event_indicators::<M>(c, p), ni)
                    };
                    let want = if status == Status::Ok { want } else { usize::MAX };
                    assert_eq!(count, want, "{} ({status:?})", f.name());
                    (status, Effect::None)
                }
                F::GetDirectionalDerivative | F::GetAdjointDerivative => {
                    (self.derivative(f, c, &a, input), computes)
                }
                _ => unreachable!("{} is not a Model Exchange call", f.name()),
            }
        };
        // Each interface refuses the other's functions; the derivatives are both interfaces'.
        let derivative = matches!(f, F::GetDirectionalDerivative | F::GetAdjointDerivative);
        if before.is_some_and(|b| b.3 == Interface::CoSimulation) && !derivative {
            assert_eq!(
                status,
                Status::Error,
                "{} accepted a Co-Simulation instance",
                f.name()
            );
        }
        (status, effect)
    }

    /// fmi3GetDirectionalDerivative or fmi3GetAdjointDerivative: unknowns and knowns fuzzed or
    /// valid (the state derivatives by the states, the outputs by the inputs, both), seeds from
    /// the pool, counts and NULL arrays from the arguments. Where it succeeds every sensitivity
    /// is written and finite; where it fails none.
    ///
    /// # Safety
    /// `c` is NULL or a live instance of `M`.
    unsafe fn derivative(&mut self, f: F, c: *mut c_void, a: &MeArgs, input: &mut Input) -> Status {
        let derivatives = || real_vrs::<M>(|_, v| v.derivative_of.is_some());
        let states = || {
            let of: Vec<usize> = M::variables().iter().filter_map(|v| v.derivative_of).collect();
            real_vrs::<M>(|i, _| of.contains(&i))
        };
        let outputs = || real_vrs::<M>(|_, v| v.causality == Causality::Output);
        let inputs = || real_vrs::<M>(|_, v| v.causality == Causality::Input);
        let (unknowns, knowns) = match a.jacobian % 4 {
            0 => (Self::references(input), Self::references(input)),
            1 => (derivatives(), states()),
            2 => (outputs(), inputs()),
            _ => ([derivatives(), outputs()].concat(), [states(), inputs()].concat()),
        };
        let adjoint = f == F::GetAdjointDerivative;
        let (n_seed, n_out) = if adjoint {
            (unknowns.len(), knowns.len())
        } else {
            (knowns.len(), unknowns.len())
        };
        let len = a.len.of(n_seed);
        let seed: Vec<f64> = (0..len)
            .map(|i| match (i <= n_seed).then(|| input.byte()) {
                Some(0) => input.pick(&REALS),
                _ => 1.0,
            })
            .collect();
        let mut out = vec![f64::NAN; n_out];
        let null_one = |k: u8| a.null_array && a.jacobian / 4 % 3 == k;
        let j = api::Jacobian {
            unknowns: (
                if null_one(0) { null() } else { unknowns.as_ptr() },
                unknowns.len(),
            ),
            knowns: (if null_one(1) { null() } else { knowns.as_ptr() }, knowns.len()),
            seed: (if null_one(2) { null() } else { seed.as_ptr() }, len),
            sensitivity: (a.out(0, 1, out.as_mut_ptr()), n_out),
        };
        // SAFETY: the caller's contract; every array is NULL or of the length passed with it.
        let status = unsafe {
            if adjoint {
                api::get_adjoint_derivative::<M>(c, j)
            } else {
                api::get_directional_derivative::<M>(c, j)
            }
        };
        check_written(f, status, &out, n_out);
        status
    }
}
