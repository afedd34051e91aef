//! The FMU-state operations on a pool of four states.
//!
//! Get, set, free, size, serialize and deserialize (real bytes, damaged ones, the fuzzer's
//! own), and a state passed as an instance.

use std::ffi::c_char;
use std::ptr::{null, null_mut};

use fmi2::api;
use fmi2::ffi::FmuState;
use fmi2::state::Function;
use fmi2::testing::white_box::encoded;
use fmi2::{Model, Status};

use super::{Checked, Effect, On};
use crate::fmi2::call_sequence::CallSequence;
use crate::input::{Encode, Encoder, Input};

/// A state of the pool, and whether the call's out-parameter (the state's place, or the size)
/// is NULL instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateOut {
    pub state: usize,
    pub null_out: bool,
}

impl StateOut {
    fn decode(input: &mut Input) -> Self {
        StateOut {
            state: input.byte() as usize % 4,
            null_out: input.one_in(8),
        }
    }
}

impl Encode for StateOut {
    fn encode(&self, e: &mut Encoder) {
        e.byte(self.state as u8).one_in(8, self.null_out);
    }
}

/// The buffer fmi2SerializeFMUstate gets, by its size against the one the state needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BufferSize {
    Empty,
    OneShort,
    Larger,
    Exact,
}

/// fmi2SerializeFMUstate's arguments as the fuzzer chooses them, in the order they are read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Serialization {
    pub state: usize,
    pub size: BufferSize,
    pub null_buffer: bool,
}

impl Serialization {
    fn decode(input: &mut Input) -> Self {
        Serialization {
            state: input.byte() as usize % 4,
            size: match input.byte() % 6 {
                0 => BufferSize::Empty,
                1 => BufferSize::OneShort,
                2 => BufferSize::Larger,
                _ => BufferSize::Exact,
            },
            null_buffer: input.one_in(8),
        }
    }
}

impl Encode for Serialization {
    fn encode(&self, e: &mut Encoder) {
        e.byte(self.state as u8);
        e.byte(match self.size {
            BufferSize::Empty => 0,
            BufferSize::OneShort => 1,
            BufferSize::Larger => 2,
            BufferSize::Exact => 3,
        });
        e.one_in(8, self.null_buffer);
    }
}

impl<M: Model> CallSequence<M> {
    pub(crate) unsafe fn get_fmu_state(&mut self, input: &mut Input, on: &On) -> Checked {
        let StateOut { state: k, null_out } = StateOut::decode(input);
        let out: *mut FmuState = if null_out { null_mut() } else { &mut self.states[k] };
        let status = api::get_fmu_state::<M>(Function::GetFmuState, on.c, out);
        if status == Status::Ok {
            assert!(!self.states[k].is_null());
            self.expected[k] = Some(on.before.as_ref().map(|b| b.1.clone()).unwrap_or_default());
        }
        Checked::new(Function::GetFmuState, status, Effect::None)
    }

    pub(crate) unsafe fn set_fmu_state(&mut self, input: &mut Input, on: &On) -> Checked {
        let k = input.byte() as usize % 4;
        // Sometimes the instance itself, as a state of the wrong kind.
        let state = if input.one_in(8) { on.c } else { self.states[k] };
        let status = api::set_fmu_state::<M>(Function::SetFmuState, on.c, state);
        if status == Status::Ok {
            assert!(state == self.states[k]);
            assert!(
                Some(encoded::<M>(on.c)) == self.expected[k],
                "fmi2SetFMUstate did not restore the state"
            );
        }
        Checked::new(Function::SetFmuState, status, Effect::OnSuccess)
    }

    pub(crate) unsafe fn free_fmu_state(&mut self, input: &mut Input, on: &On) -> Checked {
        let StateOut { state: k, null_out } = StateOut::decode(input);
        let out: *mut FmuState = if null_out { null_mut() } else { &mut self.states[k] };
        let status = api::free_fmu_state::<M>(Function::FreeFmuState, on.c, out);
        if status == Status::Ok && !out.is_null() {
            assert!(self.states[k].is_null());
            self.expected[k] = None;
        }
        Checked::new(Function::FreeFmuState, status, Effect::None)
    }

    pub(crate) unsafe fn serialized_fmu_state_size(&mut self, input: &mut Input, on: &On) -> Checked {
        let StateOut { state: k, null_out } = StateOut::decode(input);
        let mut size = usize::MAX;
        let out: *mut usize = if null_out { null_mut() } else { &mut size };
        let status = api::serialized_fmu_state_size::<M>(Function::SerializedFmuStateSize, on.c, self.states[k], out);
        if status == Status::Ok {
            assert_eq!(Some(size), self.expected[k].as_ref().map(Vec::len));
        }
        Checked::new(Function::SerializedFmuStateSize, status, Effect::None)
    }

    pub(crate) unsafe fn serialize_fmu_state(&mut self, input: &mut Input, on: &On) -> Checked {
        let args = Serialization::decode(input);
        let k = args.state;
        let want = self.expected[k].as_ref().map_or(0, Vec::len);
        let size = match args.size {
            BufferSize::Empty => 0,
            BufferSize::OneShort => want.saturating_sub(1),
            BufferSize::Larger => want + 100,
            BufferSize::Exact => want,
        };
        let mut buffer = vec![0u8; size];
        let p = if args.null_buffer {
            null_mut()
        } else {
            buffer.as_mut_ptr() as *mut c_char
        };
        let status = api::serialize_fmu_state::<M>(Function::SerializeFmuState, on.c, self.states[k], p, size);
        if status == Status::Ok {
            let expected = self.expected[k].as_ref().expect("only a live state serializes");
            assert!(
                &buffer[..want] == expected.as_slice(),
                "serialized state differs from the state taken"
            );
            if self.serialized.len() < 4 {
                self.serialized.push(expected.clone());
            }
        }
        if size < want && self.expected[k].is_some() {
            assert_eq!(status, Status::Error, "a too small buffer was accepted");
        }
        Checked::new(Function::SerializeFmuState, status, Effect::None)
    }

    pub(crate) unsafe fn deserialize_fmu_state(&mut self, input: &mut Input, on: &On) -> Checked {
        let k = input.byte() as usize % 4;
        let bytes = self.state_bytes(input);
        let out: *mut FmuState = if input.one_in(8) {
            null_mut()
        } else {
            &mut self.states[k]
        };
        let p = if input.one_in(16) {
            null()
        } else {
            bytes.as_ptr() as *const c_char
        };
        let status = api::deserialize_fmu_state::<M>(Function::DeSerializeFmuState, on.c, p, bytes.len(), out);
        if status == Status::Ok {
            assert!(!self.states[k].is_null());
            self.expected[k] = Some(bytes);
        }
        Checked::new(Function::DeSerializeFmuState, status, Effect::None)
    }

    /// A state handed over as an instance: the tags tell them apart.
    pub(crate) fn state_as_instance(&mut self, input: &mut Input) {
        let state = self.states[input.byte() as usize % 4];
        if !state.is_null() {
            // SAFETY: a live state where an instance belongs is what the tags must refuse.
            unsafe {
                assert_eq!(api::do_step::<M>(state, 0.0, 1e-3, 1), Status::Error);
                assert_eq!(api::reset::<M>(Function::Reset, state), Status::Error);
                api::free_instance::<M>(state);
            }
        }
    }

    /// Bytes for fmi2DeSerializeFMUstate: a state serialized before, one of those damaged, or
    /// the fuzzer's own.
    fn state_bytes(&self, input: &mut Input) -> Vec<u8> {
        let known = if self.serialized.is_empty() {
            None
        } else {
            Some(self.serialized[input.byte() as usize % self.serialized.len()].clone())
        };
        match (input.byte() % 4, known) {
            (0 | 1, Some(b)) => b,
            (2, Some(mut b)) => {
                match input.byte() % 3 {
                    0 => b.truncate(input.u32() as usize % (b.len() + 1)),
                    1 => b.push(input.byte()),
                    _ => {
                        let i = input.u32() as usize % b.len().max(1);
                        if let Some(x) = b.get_mut(i) {
                            *x ^= input.byte() | 1;
                        }
                    }
                }
                b
            }
            _ => {
                let n = input.byte() as usize;
                (0..n).map(|_| input.byte()).collect()
            }
        }
    }
}
