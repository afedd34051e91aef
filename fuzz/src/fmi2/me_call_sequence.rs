//! The Model Exchange call-sequence target's driver (`fmi2_me_call_sequence`): the harness of
//! [`CallSequence`] on a Model Exchange instance, with the ten ME functions among its
//! operations and fmi2GetDirectionalDerivative with fuzzed unknowns, knowns and seeds.
//!
//! A target of its own, so that the operation codes of `fmi2_call_sequence` (and with them its
//! stored regression inputs) stay as they are. The calls and their arguments are those of
//! `fmi2::testing::call_model_exchange`, the description the layer's call matrix uses; here the
//! arguments come from the pools. Every call is checked by the driver's promises (the state
//! table, a refused call changing nothing, no panic, a message for every error) and by what is
//! particular to it, below.

use std::ptr::{null, null_mut};

use fmi2::api;
use fmi2::ffi::{EventInfo, FALSE, TRUE};
use fmi2::state::{Function, State};
use fmi2::testing::white_box::{instance, time_of};
use fmi2::testing::{call_model_exchange, indicators_of, states_of, MeArgs};
use fmi2::{Model, Status};
use Function as F;

use super::call_sequence::CallSequence;
use super::op::{slot_code, Op};
use super::ops::{vrs, Callbacks, Checked, Effect, Guid, Instantiation, Name, On, Setup};
use crate::input::{Encoder, Input};
use crate::me_choice::{Len, Time};
use crate::pools::{BOOLEANS, REALS, RESOURCES};

/// The operation of each byte value, modulo the length: the common functions once, the ME
/// functions that move a master along in time twice, the Co-Simulation ones (refused on an ME
/// instance) once together.
const CODES: [Op; 40] = [
    Op::Instantiate,
    Op::Call(F::FreeInstance),
    Op::Call(F::SetDebugLogging),
    Op::Call(F::SetupExperiment),
    Op::Call(F::EnterInitializationMode),
    Op::Call(F::ExitInitializationMode),
    Op::Call(F::Terminate),
    Op::Call(F::Reset),
    Op::Call(F::GetReal),
    Op::Call(F::GetInteger),
    Op::Call(F::GetBoolean),
    Op::Call(F::SetReal),
    Op::Call(F::SetInteger),
    Op::Call(F::SetBoolean),
    Op::Call(F::GetFmuState),
    Op::Call(F::SetFmuState),
    Op::Call(F::FreeFmuState),
    Op::Call(F::SerializeFmuState),
    Op::Call(F::DeSerializeFmuState),
    Op::Call(F::GetDirectionalDerivative),
    Op::Call(F::GetDirectionalDerivative),
    Op::Call(F::EnterEventMode),
    Op::Call(F::NewDiscreteStates),
    Op::Call(F::NewDiscreteStates),
    Op::Call(F::EnterContinuousTimeMode),
    Op::Call(F::EnterContinuousTimeMode),
    Op::Call(F::CompletedIntegratorStep),
    Op::Call(F::SetTime),
    Op::Call(F::SetTime),
    Op::Call(F::SetContinuousStates),
    Op::Call(F::SetContinuousStates),
    Op::Call(F::GetDerivatives),
    Op::Call(F::GetDerivatives),
    Op::Call(F::GetEventIndicators),
    Op::Call(F::GetContinuousStates),
    Op::Call(F::GetNominalsOfContinuousStates),
    Op::Call(F::DoStep),
    Op::Status,
    Op::MasterStart,
    Op::StateAsInstance,
];

/// The operation a byte chooses.
pub fn decode(byte: u8) -> Op {
    CODES[byte as usize % CODES.len()]
}

/// A byte that chooses `op`.
pub fn code(op: Op) -> u8 {
    CODES
        .iter()
        .position(|&o| o == op)
        .expect("every operation has a code") as u8
}

/// One call of an ME program: the operation (this target's code), the instance, the arguments.
fn me_call(op: Op, on: Option<usize>, args: &impl crate::input::Encode) -> Vec<u8> {
    let mut e = Encoder::default();
    e.byte(code(op)).byte(slot_code(on));
    args.encode(&mut e);
    e.bytes()
}

/// Slot 0 made for Model Exchange, a valid name and GUID, with a logger.
pub fn first_instance(logging_on: bool) -> Vec<u8> {
    Encoder::of(&Instantiation {
        slot: 0,
        name: Name::Given("fmu"),
        fmu_type: fmi2::ffi::MODEL_EXCHANGE,
        guid: Guid::Right,
        resources: RESOURCES[0],
        pass_resources: false,
        callbacks: Callbacks::WithLogger,
        visible: false,
        logging_on,
    })
}

/// What an ME master does first: setup at 0, initialize, the event update, Continuous-Time
/// Mode.
pub fn master_start(on: Option<usize>) -> Vec<Vec<u8>> {
    let setup = Setup {
        start: 0.0,
        stop: 1.0,
        stop_defined: 0,
        tolerance_defined: 0,
        tolerance: 0.0,
    };
    let valid = MeCall {
        len: Len::Right,
        null_array: false,
        time: Time::Ahead,
        null_out: false,
        no_set_fmu_state_prior: 1,
    };
    vec![
        me_call(Op::Call(F::SetupExperiment), on, &setup),
        me_call(Op::Call(F::EnterInitializationMode), on, &()),
        me_call(Op::Call(F::ExitInitializationMode), on, &()),
        me_call(Op::Call(F::NewDiscreteStates), on, &valid),
        me_call(Op::Call(F::EnterContinuousTimeMode), on, &valid),
    ]
}

/// The arguments of an ME call as the fuzzer chooses them, in the order they are read (the
/// states fmi2SetContinuousStates passes follow, one choice each).
#[derive(Debug, Clone, Copy, PartialEq)]
struct MeCall {
    len: Len,
    null_array: bool,
    time: Time,
    null_out: bool,
    no_set_fmu_state_prior: i32,
}

impl MeCall {
    fn decode(input: &mut Input) -> Self {
        MeCall {
            len: Len::decode(input),
            null_array: input.one_in(10),
            time: Time::decode(input),
            null_out: input.one_in(10),
            no_set_fmu_state_prior: input.pick(&BOOLEANS),
        }
    }
}

impl crate::input::Encode for MeCall {
    fn encode(&self, e: &mut Encoder) {
        self.len.encode(e);
        e.byte(if self.null_array { 0 } else { 1 });
        self.time.encode(e);
        e.byte(if self.null_out { 0 } else { 1 })
            .pick(&BOOLEANS, self.no_set_fmu_state_prior);
    }
}

/// Values a getter left as NaN markers: none where it succeeded.
fn all_written(values: &[f64]) -> bool {
    values.iter().all(|v| !v.is_nan())
}

impl<M: Model> CallSequence<M> {
    /// One fuzzed run on a Model Exchange instance (see [`CallSequence::run_as`]).
    pub fn run_model_exchange(data: &[u8]) {
        Self::run_as(data, true)
    }

    /// An ME function with arguments from the input, checked for what it promises beside the
    /// driver's checks.
    ///
    /// # Safety
    /// `on.c` is NULL or a live instance of `M`.
    pub(crate) unsafe fn model_exchange(function: Function, input: &mut Input, on: &On) -> Checked {
        let choice = MeCall::decode(input);
        // SAFETY (the white-box reads): `on.c` is live where read, no call running.
        let (x, t) = if on.live() {
            let mut x = vec![0.0; states_of::<M>()];
            unsafe { instance::<M>(on.c) }
                .core()
                .model()
                .continuous_states(&mut x);
            (x, unsafe { time_of::<M>(on.c) })
        } else {
            (vec![0.0; states_of::<M>()], 0.0)
        };
        let mut args = MeArgs::valid::<M>(function, &x, t);
        args.len = choice.len.of(args.len);
        args.null_array = choice.null_array;
        args.null_out = choice.null_out;
        args.no_set_fmu_state_prior = choice.no_set_fmu_state_prior;
        args.time = choice.time.at(t);
        // The states set: mostly the instance's own, moved a little; sometimes any real.
        args.values = (0..args.len)
            .map(|i| {
                let own = x.get(i).copied().unwrap_or(0.0);
                match input.byte() % 8 {
                    0 => input.pick(&REALS),
                    b => own + 1e-3 * f64::from(b),
                }
            })
            .collect();
        let r = unsafe { call_model_exchange::<M>(on.c, function, &args) };
        let ok = r.status == Status::Ok;
        let state = on.state_before();
        let effect = match function {
            F::GetDerivatives | F::GetEventIndicators | F::GetContinuousStates
                if state == State::InitializationMode =>
            {
                // Reading there computes the initial state (kept only if it succeeds).
                Effect::OnSuccess
            }
            F::GetDerivatives
            | F::GetEventIndicators
            | F::GetContinuousStates
            | F::GetNominalsOfContinuousStates => Effect::None,
            _ => Effect::OnSuccess,
        };
        if !ok {
            assert!(
                r.info.is_none() && r.flags.is_none(),
                "{} failed but wrote {:?} {:?}",
                function.name(),
                r.info,
                r.flags
            );
        }
        if ok {
            match function {
                F::GetDerivatives
                | F::GetEventIndicators
                | F::GetContinuousStates
                | F::GetNominalsOfContinuousStates => {
                    assert!(
                        all_written(&r.values) && r.values.iter().all(|v| v.is_finite()),
                        "{} succeeded with {:?}",
                        function.name(),
                        r.values
                    );
                    let want = if function == F::GetEventIndicators {
                        indicators_of::<M>()
                    } else {
                        states_of::<M>()
                    };
                    assert_eq!(
                        r.values.len(),
                        want,
                        "{} succeeded with a wrong count",
                        function.name()
                    );
                }
                F::NewDiscreteStates => check_event_info(r.info),
                F::CompletedIntegratorStep => {
                    // The models have no step events and never ask to terminate.
                    assert_eq!(r.flags, Some((FALSE, FALSE)), "fmi2CompletedIntegratorStep");
                }
                F::SetTime => {
                    // SAFETY: as above.
                    let now = unsafe { time_of::<M>(on.c) };
                    assert_eq!(now.to_bits(), args.time.to_bits(), "fmi2SetTime");
                }
                F::SetContinuousStates => {
                    let mut back = vec![f64::NAN; args.len];
                    // SAFETY: as above.
                    unsafe { instance::<M>(on.c) }
                        .core()
                        .model()
                        .continuous_states(&mut back);
                    assert_eq!(back, args.values, "fmi2SetContinuousStates read back");
                }
                _ => {}
            }
        } else if matches!(
            function,
            F::GetDerivatives
                | F::GetEventIndicators
                | F::GetContinuousStates
                | F::GetNominalsOfContinuousStates
        ) {
            assert!(
                r.values.iter().all(|v| v.is_nan()),
                "{} failed but wrote {:?}",
                function.name(),
                r.values
            );
        }
        Checked::new(function, r.status, effect)
    }

    /// fmi2GetDirectionalDerivative with fuzzed unknowns, knowns and seeds (each array
    /// sometimes NULL); where it succeeds every sensitivity is written and finite.
    ///
    /// # Safety
    /// `on.c` is NULL or a live instance of `M`.
    pub(crate) unsafe fn directional_derivative(input: &mut Input, on: &On) -> Checked {
        let unknowns = vrs::<M>(input);
        let knowns = vrs::<M>(input);
        let seed: Vec<f64> = knowns
            .iter()
            .map(|_| if input.one_in(4) { input.pick(&REALS) } else { 1.0 })
            .collect();
        let mut out = vec![f64::NAN; unknowns.len()];
        let (null_u, null_k, null_seed, null_out) = (
            input.one_in(10),
            input.one_in(10),
            input.one_in(10),
            input.one_in(10),
        );
        let pick = |absent: bool, p: *const u32| if absent { null() } else { p };
        let status = unsafe {
            api::get_directional_derivative::<M>(
                on.c,
                pick(null_u, unknowns.as_ptr()),
                unknowns.len(),
                pick(null_k, knowns.as_ptr()),
                knowns.len(),
                if null_seed { null() } else { seed.as_ptr() },
                if null_out { null_mut() } else { out.as_mut_ptr() },
            )
        };
        if status == Status::Ok {
            assert!(
                out.iter().all(|v| v.is_finite()),
                "fmi2GetDirectionalDerivative succeeded with {out:?}"
            );
        }
        Checked::new(Function::GetDirectionalDerivative, status, on.derivative_effect())
    }
}

/// A successful event update's eventInfo: written, every flag fmi2True or fmi2False, a next
/// event time that is a number where defined.
fn check_event_info(info: Option<EventInfo>) {
    let info = info.expect("fmi2NewDiscreteStates succeeded without writing eventInfo");
    for flag in [
        info.new_discrete_states_needed,
        info.terminate_simulation,
        info.nominals_of_continuous_states_changed,
        info.values_of_continuous_states_changed,
        info.next_event_time_defined,
    ] {
        assert!(flag == TRUE || flag == FALSE, "eventInfo flag {flag}: {info:?}");
    }
    if info.next_event_time_defined == TRUE {
        assert!(info.next_event_time.is_finite(), "{info:?}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::targets;

    #[test]
    fn every_operation_has_a_code_that_reads_back() {
        for byte in 0..=u8::MAX {
            let op = decode(byte);
            assert_eq!(decode(code(op)), op);
        }
        // Every ME function is an operation.
        for f in fmi2::testing::ME_FUNCTIONS {
            assert!(CODES.contains(&Op::Call(f)), "{}", f.name());
        }
    }

    /// An ME master's start brings the first instance to Continuous-Time Mode: a run of it and
    /// then one call of each ME function with valid arguments on both models, logging off and
    /// on, runs clean (every call checked by the driver).
    #[test]
    fn programs_run_clean() {
        let valid = MeCall {
            len: Len::Right,
            null_array: false,
            time: Time::Ahead,
            null_out: false,
            no_set_fmu_state_prior: 1,
        };
        for start in 0..4u8 {
            for model in 0..2u8 {
                let mut data = vec![model, start];
                for call in master_start(Some(0)) {
                    data.extend(call);
                }
                for f in fmi2::testing::ME_FUNCTIONS {
                    data.extend(me_call(Op::Call(f), Some(0), &valid));
                    // The states each set: the instance's own, moved by 1e-3 (one byte each).
                    data.extend([1; 10]);
                }
                targets::fmi2_me_call_sequence(&data);
            }
        }
    }
}
