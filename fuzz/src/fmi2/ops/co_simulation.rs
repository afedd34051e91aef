//! The co-simulation operations: fmi2DoStep, fmi2CancelStep, status, derivatives.
//!
//! Steps at the FMU's time or off it; the derivative functions the layer must always refuse.

use std::ffi::{c_char, c_int};
use std::ptr::null_mut;

use fmi2::api;
use fmi2::state::{Function, State};
use fmi2::testing::white_box::{encoded, instance, time_of};
use fmi2::{Model, Status};

use super::{Checked, Effect, On};
use crate::fmi2::call_sequence::CallSequence;
use crate::input::{Encode, Encoder, Input};
use crate::pools::{REALS, STEPS};

/// fmi2DoStep's currentCommunicationPoint, by where it is against the FMU's time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepTime {
    /// The FMU's time plus 1 s.
    Later,
    /// A value of [`REALS`], whatever the FMU's time.
    Real(f64),
    /// The FMU's time plus 1e-12 s.
    Nudged,
    /// The FMU's time.
    Current,
}

/// fmi2DoStep's arguments as the fuzzer chooses them, in the order they are read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub t: StepTime,
    /// A value of [`STEPS`].
    pub h: f64,
    pub no_set_fmu_state_prior: c_int,
}

impl Step {
    fn decode(input: &mut Input) -> Self {
        Step {
            t: match input.byte() % 8 {
                0 => StepTime::Later,
                1 => StepTime::Real(input.pick(&REALS)),
                2 => StepTime::Nudged,
                _ => StepTime::Current,
            },
            h: input.pick(&STEPS),
            no_set_fmu_state_prior: input.byte() as c_int % 2,
        }
    }
}

impl Encode for Step {
    fn encode(&self, e: &mut Encoder) {
        match self.t {
            StepTime::Later => e.byte(0),
            StepTime::Real(t) => e.byte(1).pick(&REALS, t),
            StepTime::Nudged => e.byte(2),
            StepTime::Current => e.byte(3),
        };
        e.pick(&STEPS, self.h).byte(self.no_set_fmu_state_prior as u8);
    }
}

impl<M: Model> CallSequence<M> {
    /// fmi2GetDirectionalDerivative (with no unknowns and no knowns), fmi2SetRealInputDerivatives
    /// or fmi2GetRealOutputDerivatives: the input and output derivatives are not offered, nor the
    /// directional derivatives of a model without them, so those are refused; the harness checks
    /// that a call in a state that forbids it is refused.
    pub(crate) unsafe fn derivative(function: Function, on: &On) -> Checked {
        let status = match function {
            Function::GetDirectionalDerivative => api::get_directional_derivative::<M>(
                on.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut(),
            ),
            Function::SetRealInputDerivatives => api::set_real_input_derivatives::<M>(on.c),
            Function::GetRealOutputDerivatives => api::get_real_output_derivatives::<M>(on.c),
            other => unreachable!("{} is not a derivative function", other.name()),
        };
        if !(function == Function::GetDirectionalDerivative && M::DIRECTIONAL_DERIVATIVES) {
            assert_eq!(status, Status::Error);
        }
        let effect = if function == Function::GetDirectionalDerivative {
            on.derivative_effect()
        } else {
            Effect::None
        };
        Checked::new(function, status, effect)
    }

    pub(crate) unsafe fn do_step(input: &mut Input, on: &On) -> Checked {
        let time = if on.live() { time_of::<M>(on.c) } else { 0.0 };
        let step = Step::decode(input);
        let t = match step.t {
            StepTime::Later => time + 1.0,
            StepTime::Real(t) => t,
            StepTime::Nudged => time + 1e-12,
            StepTime::Current => time,
        };
        let h = step.h;
        let status = api::do_step::<M>(on.c, t, h, step.no_set_fmu_state_prior);
        if on.live() {
            let core = instance::<M>(on.c).core();
            match status {
                Status::Ok => {
                    assert_eq!(core.state(), State::StepComplete);
                    assert_eq!(
                        core.time().to_bits(),
                        (t + h).to_bits(),
                        "time after fmi2DoStep({t}, {h})"
                    );
                }
                Status::Discard => assert_eq!(core.state(), State::StepFailed),
                Status::Error => {
                    let unchanged = on.before.as_ref().is_some_and(|b| b.1 == encoded::<M>(on.c));
                    assert!(
                        unchanged || core.state() == State::Error,
                        "a failed step left state {:?}",
                        core.state()
                    );
                }
                other => panic!("fmi2DoStep returned {other:?}"),
            }
        }
        Checked::new(Function::DoStep, status, Effect::Any)
    }

    pub(crate) unsafe fn cancel_step(on: &On) -> Checked {
        let status = api::cancel_step::<M>(on.c);
        assert_eq!(status, Status::Error);
        Checked::new(Function::CancelStep, status, Effect::None)
    }

    /// One of the fmi2Get*Status functions, with any status kind, the out-parameter sometimes
    /// NULL.
    pub(crate) unsafe fn status(input: &mut Input, on: &On) -> Checked {
        let c = on.c;
        let kind = input.byte() as c_int % 6 - 1;
        let null_out = input.one_in(8);
        let (status, function) = match input.byte() % 5 {
            0 => {
                let mut v = Status::Ok;
                let p = if null_out {
                    null_mut()
                } else {
                    &mut v as *mut Status
                };
                (api::get_status::<M>(c, kind, p), Function::GetStatus)
            }
            1 => {
                let mut v = f64::NAN;
                let p = if null_out { null_mut() } else { &mut v as *mut f64 };
                let s = api::get_real_status::<M>(c, kind, p);
                if s == Status::Ok {
                    assert!(!v.is_nan(), "fmi2LastSuccessfulTime is NaN");
                }
                (s, Function::GetRealStatus)
            }
            2 => {
                let mut v = 0;
                let p = if null_out {
                    null_mut()
                } else {
                    &mut v as *mut c_int
                };
                (
                    api::get_integer_status::<M>(c, kind, p),
                    Function::GetIntegerStatus,
                )
            }
            3 => {
                let mut v = 7;
                let p = if null_out {
                    null_mut()
                } else {
                    &mut v as *mut c_int
                };
                let s = api::get_boolean_status::<M>(c, kind, p);
                if s == Status::Ok {
                    assert_eq!(v, 0, "fmi2Terminated is only ever false");
                }
                (s, Function::GetBooleanStatus)
            }
            _ => {
                let mut v = std::ptr::null();
                let p = if null_out {
                    null_mut()
                } else {
                    &mut v as *mut *const c_char
                };
                (api::get_string_status::<M>(c, kind, p), Function::GetStringStatus)
            }
        };
        Checked::new(function, status, Effect::None)
    }
}
