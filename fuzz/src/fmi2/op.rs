//! The call-sequence operations and the instance each is called on, decoded from bytes.
//!
//! This is the one place that decodes them (and encodes them back, for the programs).

use fmi2::state::Function;
use Function as F;

use crate::input::{Encode, Encoder};

/// One operation of the call-sequence interpreter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// fmi2Instantiate into a slot (which one follows).
    Instantiate,
    /// An FMI function on an instance, its arguments following in the input. fmi2FreeInstance
    /// empties the slot; the fmi2Get*Status functions come as [`Op::Status`].
    Call(Function),
    /// One of the fmi2Get*Status functions (a later byte picks which).
    Status,
    /// What a master does first: setup at 0, initialize, one step (see
    /// [`crate::fmi2::regressions::master_start`]), each call checked as usual.
    MasterStart,
    /// A state handed over as an instance: the tags must tell them apart.
    StateAsInstance,
}

/// The operation of each byte value, modulo the length: fmi2DoStep four times and the status
/// family three times, so that runs get somewhere in time.
const CODES: [Op; 35] = [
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
    Op::Call(F::GetString),
    Op::Call(F::SetReal),
    Op::Call(F::SetInteger),
    Op::Call(F::SetBoolean),
    Op::Call(F::SetString),
    Op::Call(F::GetFmuState),
    Op::Call(F::SetFmuState),
    Op::Call(F::FreeFmuState),
    Op::Call(F::SerializedFmuStateSize),
    Op::Call(F::SerializeFmuState),
    Op::Call(F::DeSerializeFmuState),
    Op::Call(F::GetDirectionalDerivative),
    Op::Call(F::SetRealInputDerivatives),
    Op::Call(F::GetRealOutputDerivatives),
    Op::Call(F::DoStep),
    Op::Call(F::DoStep),
    Op::Call(F::DoStep),
    Op::Call(F::DoStep),
    Op::Call(F::CancelStep),
    Op::Status,
    Op::Status,
    Op::Status,
    Op::MasterStart,
    Op::StateAsInstance,
];

impl Op {
    /// The operation a byte chooses.
    pub fn decode(byte: u8) -> Op {
        CODES[byte as usize % CODES.len()]
    }

    /// A byte that chooses this operation.
    pub fn code(self) -> u8 {
        CODES
            .iter()
            .position(|&op| op == self)
            .expect("every operation has a code") as u8
    }
}

/// The instance slot a byte names: mostly the first, sometimes the second, sometimes none
/// (NULL).
pub fn slot_of(byte: u8) -> Option<usize> {
    match byte % 8 {
        0..=5 => Some(0),
        6 => Some(1),
        _ => None,
    }
}

/// A byte that names `slot`.
pub fn slot_code(slot: Option<usize>) -> u8 {
    match slot {
        Some(0) => 0,
        Some(1) => 6,
        Some(k) => panic!("no slot {k}"),
        None => 7,
    }
}

/// One call of a program: the operation, the instance, then the arguments.
pub fn call(op: Op, on: Option<usize>, args: &impl Encode) -> Vec<u8> {
    let mut e = Encoder::default();
    e.byte(op.code()).byte(slot_code(on));
    args.encode(&mut e);
    e.bytes()
}
