//! The Model Exchange call-sequence target's driver (`fmi3_me_call_sequence`): the harness of
//! [`Fmi3Sequence`] on a first instance made by fmi3InstantiateModelExchange, with the Model
//! Exchange functions among its operations (their calls and checks in src/fmi3/me_calls.rs).
//!
//! A target of its own, so that the operation codes of `fmi3_call_sequence` (and with them its
//! stored regression inputs) stay as they are. Every call is checked by the driver's promises
//! (the state table, a refused call changing nothing, no fmi3Fatal, the other instance
//! untouched, a message for every error) and by what is particular to it.

use std::ffi::CString;
use std::ptr::null;

use fmi3::api;
use fmi3::ffi::Boolean;
use fmi3::state::{Function as F, State};
use fmi3::testing::{logger, HostLog, Recorded};
use fmu_core::{Model, Status};

use crate::fmi3::call_sequence::{Fmi3Sequence, Slot};
use crate::input::Input;
use crate::pools::NAMES;

/// An operation of this target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// A function of the layer's table, with its arguments from the input.
    Call(F),
    /// fmi3InstantiateModelExchange (or, one time in eight, fmi3InstantiateCoSimulation) into
    /// a free slot, with arguments right or wrong.
    Instantiate,
    /// What an ME master does first, on an instance in Instantiated.
    MasterStart,
    /// One of the table's functions that have no code of their own here (the other value
    /// types, clocks, configuration, ...), chosen by the next byte.
    Other,
}

/// The operation of each byte value, modulo the length: the common functions once, the ME
/// functions that move a master along in time twice, the derivatives twice, fmi3DoStep (refused
/// on an ME instance) once.
const CODES: [Op; 51] = [
    Op::Instantiate,
    Op::Call(F::FreeInstance),
    Op::Call(F::SetDebugLogging),
    Op::Call(F::EnterInitializationMode),
    Op::Call(F::ExitInitializationMode),
    Op::Call(F::Terminate),
    Op::Call(F::Reset),
    Op::Call(F::GetFloat64),
    Op::Call(F::GetInt32),
    Op::Call(F::GetInt64),
    Op::Call(F::GetBoolean),
    Op::Call(F::GetString),
    Op::Call(F::SetFloat64),
    Op::Call(F::SetInt32),
    Op::Call(F::SetInt64),
    Op::Call(F::SetBoolean),
    Op::Call(F::GetFmuState),
    Op::Call(F::SetFmuState),
    Op::Call(F::FreeFmuState),
    Op::Call(F::SerializedFmuStateSize),
    Op::Call(F::SerializeFmuState),
    Op::Call(F::DeserializeFmuState),
    Op::Call(F::GetDirectionalDerivative),
    Op::Call(F::GetDirectionalDerivative),
    Op::Call(F::GetAdjointDerivative),
    Op::Call(F::GetAdjointDerivative),
    Op::Call(F::EnterEventMode),
    Op::Call(F::EnterEventMode),
    Op::Call(F::UpdateDiscreteStates),
    Op::Call(F::UpdateDiscreteStates),
    Op::Call(F::EnterContinuousTimeMode),
    Op::Call(F::EnterContinuousTimeMode),
    Op::Call(F::CompletedIntegratorStep),
    Op::Call(F::CompletedIntegratorStep),
    Op::Call(F::SetTime),
    Op::Call(F::SetTime),
    Op::Call(F::SetContinuousStates),
    Op::Call(F::SetContinuousStates),
    Op::Call(F::GetContinuousStateDerivatives),
    Op::Call(F::GetContinuousStateDerivatives),
    Op::Call(F::GetEventIndicators),
    Op::Call(F::GetEventIndicators),
    Op::Call(F::GetContinuousStates),
    Op::Call(F::GetNominalsOfContinuousStates),
    Op::Call(F::GetNumberOfContinuousStates),
    Op::Call(F::GetNumberOfEventIndicators),
    Op::Call(F::DoStep),
    Op::MasterStart,
    Op::MasterStart,
    Op::Other,
    Op::Other,
];

/// The operation a byte chooses.
pub fn decode(byte: u8) -> Op {
    CODES[byte as usize % CODES.len()]
}

/// The functions of the table without a code of their own, for [`Op::Other`].
fn others() -> Vec<F> {
    F::ALL
        .iter()
        .copied()
        .filter(|&f| !CODES.contains(&Op::Call(f)))
        .collect()
}

impl<M: Model> Fmi3Sequence<M> {
    /// One fuzzed run on Model Exchange instances (see [`Fmi3Sequence::run_as`]). `Foreign` is
    /// another model, whose token a wrong instantiation passes.
    pub fn run_model_exchange<Foreign: Model>(data: &[u8]) {
        Self::run_as::<Foreign>(data, true)
    }

    /// One operation chosen by the input, then the checks.
    pub(crate) fn model_exchange_call(&mut self, input: &mut Input) {
        let op = decode(input.byte());
        let which = match input.byte() % 8 {
            0..=5 => Some(0),
            6 => Some(1),
            _ => None,
        };
        match op {
            Op::Instantiate => {
                let how = input.byte();
                self.instantiate_model_exchange(usize::from(which == Some(1)), how)
            }
            Op::MasterStart => {
                if let Some(k) = which.filter(|&k| self.is_instantiated_model_exchange(k)) {
                    let _ = self.master_start(k);
                }
            }
            Op::Other => {
                let others = others();
                let f = others[input.byte() as usize % others.len()];
                self.checked(f, which, input)
            }
            Op::Call(f) => self.checked(f, which, input),
        }
    }

    /// Whether slot `k` holds a Model Exchange instance in Instantiated.
    fn is_instantiated_model_exchange(&self, k: usize) -> bool {
        self.slots[k].as_ref().is_some_and(|s| {
            // SAFETY: a live instance, no call running.
            let inst = unsafe { fmu_core::testing::white_box::instance::<M>(s.c) };
            inst.interface() == fmu_core::Interface::ModelExchange
                && State::of(inst.core().state()) == State::Instantiated
        })
    }

    /// fmi3InstantiateModelExchange into slot `k` if it is free: `how` chooses the name and
    /// which argument is wrong (another FMU's token, the FMI 2.0 GUID, NULL), or logging off,
    /// or a Co-Simulation instance instead. NULL, with a message, exactly for wrong arguments.
    pub(crate) fn instantiate_model_exchange(&mut self, k: usize, how: u8) {
        if self.slots[k].is_some() {
            return;
        }
        if how % 8 == 4 {
            // A Co-Simulation instance beside the ME one: the ME functions must refuse it, and
            // the states of each interface the other.
            return self.instantiate(k, how / 8 * 8);
        }
        let text = NAMES[how as usize / 8 % NAMES.len()];
        let name = CString::new(text).unwrap_or_default();
        let fmi2_guid = fmi2::testing::guid::<M>();
        let log = HostLog::new(name.to_str().unwrap_or(""));
        let mut a = api::ModelExchangeArguments {
            instance_name: if how % 8 == 5 { null() } else { name.as_ptr() },
            token: self.token.as_ptr(),
            resource_path: null(),
            logging_on: Boolean::from(how % 8 != 6),
            environment: log.env(),
            log_message: logger(),
        };
        match how % 8 {
            1 => a.token = self.foreign.as_ptr(),
            2 => a.token = fmi2_guid.as_ptr(),
            3 => a.token = null(),
            _ => {}
        }
        // SAFETY: valid or NULL pointers; the log outlives the instance (both in the slot).
        let c = unsafe { api::instantiate_model_exchange::<M>(fmi3::testing::fmu::<M>(), a) };
        let records = log.take();
        let valid = matches!(how % 8, 0 | 6 | 7) && !text.trim().is_empty();
        if c.is_null() {
            assert!(
                !valid,
                "fmi3InstantiateModelExchange refused valid arguments: {records:?}"
            );
            assert!(
                records.iter().any(|r| r.status == Status::Error),
                "fmi3InstantiateModelExchange returned NULL without a message"
            );
        } else {
            assert!(
                valid,
                "fmi3InstantiateModelExchange accepted wrong arguments ({how})"
            );
            self.slots[k] = Some(Slot { c, log });
        }
    }

    /// What an ME master does first (Initialization Mode at 0, its end, the event update,
    /// Continuous-Time Mode), each call through the driver's checks with valid arguments.
    /// Whether the instance reached Continuous-Time Mode (it may not: the fuzzer may have set
    /// invalid parameters before).
    pub(crate) fn master_start(&mut self, k: usize) -> bool {
        let which = Some(k);
        // fmi3EnterInitializationMode (the common arguments: no references, right counts, no
        // NULL; then no tolerance, start time 0, no stop time) and fmi3ExitInitializationMode.
        self.checked(
            F::EnterInitializationMode,
            which,
            &mut Input::new(&[0, 1, 1, 1, 0, 0, 0, 0, 0, 0]),
        );
        self.checked(
            F::ExitInitializationMode,
            which,
            &mut Input::new(&[0, 1, 1, 1, 0]),
        );
        let valid = crate::fmi3::me_calls::VALID;
        self.checked(F::UpdateDiscreteStates, which, &mut Input::new(&valid));
        self.checked(F::EnterContinuousTimeMode, which, &mut Input::new(&valid));
        self.slots[k].as_ref().is_some_and(|s| {
            // SAFETY: a live instance, no call running.
            State::of(unsafe { fmu_core::testing::white_box::state_of::<M>(s.c) })
                == State::ContinuousTimeMode
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::targets;

    /// Every ME function of the table has a code of its own; the others are reached by
    /// [`Op::Other`].
    #[test]
    fn every_model_exchange_function_has_a_code() {
        for &f in F::ALL {
            if crate::fmi3::me_calls::is_model_exchange(f) {
                assert!(CODES.contains(&Op::Call(f)), "{}", f.name());
            }
        }
        assert!(!others().is_empty());
    }

    /// The warm start reaches Continuous-Time Mode on both models (the driver checks every
    /// call of it), and one valid call of each ME function then runs clean.
    #[test]
    fn master_start_reaches_continuous_time_mode() {
        fn run<M: Model, Foreign: Model>() {
            let mut data = vec![1u8];
            for (i, op) in CODES.iter().enumerate() {
                if matches!(op, Op::Call(f) if crate::fmi3::me_calls::is_model_exchange(*f)) {
                    data.extend([i as u8, 0]);
                    data.extend(crate::fmi3::me_calls::VALID);
                    // The states set and the seeds: the instance's own moved by 1e-3, ones.
                    data.extend([1; 32]);
                }
            }
            Fmi3Sequence::<M>::run_model_exchange::<Foreign>(&data);
        }
        run::<fmu_plant::Plant, fmu_controller::Controller>();
        run::<fmu_controller::Controller, fmu_plant::Plant>();
        targets::fmi3_me_call_sequence(&[0, 1]);
    }
}
