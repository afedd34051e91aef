//! The programs the call-sequence target runs on purpose, written with operations.
//!
//! The first instance, the warm start of half the runs and a master's first calls
//! ([`Op::MasterStart`]), with their arguments; and tests that replay them (the inputs kept in
//! `regressions/` are replayed by the tests of [`crate::targets`], for every target).

use fmi2::state::Function;

use crate::input::Encoder;
use crate::fmi2::op::{call, Op};
use crate::fmi2::ops::{
    BufferSize, Callbacks, Guid, Instantiation, Name, Serialization, Setup, StateOut, Step, StepTime,
};
use crate::pools::RESOURCES;

/// A step of 1e-3 s from the FMU's time, as a master makes it.
const STEP: Step = Step {
    t: StepTime::Current,
    h: 1e-3,
    no_set_fmu_state_prior: 1,
};

/// Slot 0, a valid name and GUID, with a logger, loggingOn as the input says.
pub fn first_instance(logging_on: bool) -> Vec<u8> {
    Encoder::of(&Instantiation {
        slot: 0,
        name: Name::Given("fmu"),
        fmu_type: 1,
        guid: Guid::Right,
        resources: RESOURCES[0],
        pass_resources: false,
        callbacks: Callbacks::WithLogger,
        visible: false,
        logging_on,
    })
}

/// Half the runs start where a master is after a few steps: initialized, stepped, a state
/// taken and serialized (so fmi2DeSerializeFMUstate has real bytes to get).
pub fn warm_start() -> Vec<Vec<u8>> {
    let first = Some(0);
    vec![
        call(Op::MasterStart, first, &()),
        call(Op::Call(Function::DoStep), first, &STEP),
        call(Op::Call(Function::DoStep), first, &STEP),
        call(
            Op::Call(Function::GetFmuState),
            first,
            &StateOut {
                state: 0,
                null_out: false,
            },
        ),
        call(
            Op::Call(Function::SerializeFmuState),
            first,
            &Serialization {
                state: 0,
                size: BufferSize::Exact,
                null_buffer: false,
            },
        ),
    ]
}

/// What a master does first: setup at 0, initialize, one step.
pub fn master_start(on: Option<usize>) -> Vec<Vec<u8>> {
    let setup = Setup {
        start: 0.0,
        stop: 1.0,
        stop_defined: 0,
        tolerance_defined: 0,
        tolerance: 0.0,
    };
    vec![
        call(Op::Call(Function::SetupExperiment), on, &setup),
        call(Op::Call(Function::EnterInitializationMode), on, &()),
        call(Op::Call(Function::ExitInitializationMode), on, &()),
        call(Op::Call(Function::DoStep), on, &STEP),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::op::{slot_code, slot_of};
    use crate::targets;

    /// The programs as they were first written, in bytes: each translation reads the same.
    #[test]
    fn programs_are_the_bytes_they_replaced() {
        assert_eq!(first_instance(false), [0, 2, 0, 0, 2, 0, 0, 0, 0, 0]);
        assert_eq!(first_instance(true), [0, 2, 0, 0, 2, 0, 0, 0, 0, 1]);
        let warm: [&[u8]; 5] = [
            &[33, 0],
            &[25, 0, 3, 0, 1],
            &[25, 0, 3, 0, 1],
            &[16, 0, 0, 1],
            &[20, 0, 0, 3, 1],
        ];
        assert_eq!(warm_start(), warm);
        for (on, b) in [(Some(0), 0), (Some(1), 6), (None, 7)] {
            let master: [&[u8]; 4] = [&[3, b, 0, 0, 0, 0, 0], &[4, b], &[5, b], &[25, b, 3, 0, 1]];
            assert_eq!(master_start(on), master);
        }
    }

    #[test]
    fn every_operation_and_slot_has_a_code_that_reads_back() {
        for byte in 0..=u8::MAX {
            let op = Op::decode(byte);
            assert_eq!(Op::decode(op.code()), op);
            let slot = slot_of(byte);
            assert_eq!(slot_of(slot_code(slot)), slot);
        }
    }

    /// The warm start and a master's first calls, on both models, with logging off and on.
    #[test]
    fn programs_run_clean() {
        for start in 0..4u8 {
            for model in 0..2u8 {
                // The warm start (start & 2), then a master start on each slot and on NULL, a
                // second instance between them.
                let mut data = vec![model, start];
                data.extend(call(Op::MasterStart, Some(0), &()));
                data.extend(call(Op::Instantiate, None, &second_instance()));
                data.extend(call(Op::MasterStart, Some(1), &()));
                data.extend(call(Op::MasterStart, None, &()));
                targets::fmi2_call_sequence(&data);
            }
        }
    }

    fn second_instance() -> Instantiation {
        Instantiation {
            slot: 1,
            name: Name::Given("other"),
            fmu_type: 1,
            guid: Guid::Right,
            resources: RESOURCES[0],
            pass_resources: true,
            callbacks: Callbacks::WithLogger,
            visible: false,
            logging_on: true,
        }
    }
}
