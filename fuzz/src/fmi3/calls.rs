//! The calls of the `fmi3_call_sequence` target, with their arguments read from the input:
//! value references (`time`, the table's, past it, far off), counts that differ from them,
//! NULL arrays, values from pools, FMU states from the pool of four, serialized states with a
//! flipped byte. Each returns its status and what it may do to the instance; what is
//! particular to a call (a restored state, a successful step's out-arguments) is checked here.

use std::ffi::{c_void, CString};
use std::ptr::{null, null_mut};

use fmu_core::api as shared;
use fmu_core::call::State;
use fmu_core::testing::white_box::encoded;
use fmu_core::{Model, Status};
use fmi3::api;
use fmi3::ffi::FmuState;
use fmi3::state::Function as F;

use crate::fmi3::call_sequence::{Effect, Fmi3Sequence};
use crate::input::Input;
use crate::pools::{CATEGORIES, REALS, START_TIMES, STEPS, STOP_TIMES};

/// Int64 values for the enumeration: items, non-items, the ends of Int32 and of Int64.
const INT64S: [i64; 9] = [1, 2, 3, 0, -1, 4, i64::MAX, i64::MIN, 1 << 32];
const INT32S: [i32; 6] = [0, 1, 7, -1, i32::MAX, i32::MIN];
/// fmi3Boolean bytes, two of them neither fmi3True nor fmi3False.
const BOOLEANS: [u8; 4] = [0, 1, 2, 255];

impl<M: Model> Fmi3Sequence<M> {
    /// Value references: `time`, the table's, just past it, far off.
    pub(crate) fn references(input: &mut Input) -> Vec<u32> {
        let n = M::variables().len() as u32;
        (0..input.byte() % 4)
            .map(|_| match input.byte() % 8 {
                7 => u32::MAX,
                _ => u32::from(input.byte()) % (n + 2),
            })
            .collect()
    }

    /// nValues: mostly nValueReferences.
    fn count(input: &mut Input, n: usize) -> usize {
        if input.one_in(8) {
            input.byte() as usize % 4
        } else {
            n
        }
    }

    pub(crate) unsafe fn perform(&mut self, f: F, c: *mut c_void, input: &mut Input) -> (Status, Effect) {
        let vrs = Self::references(input);
        let n = Self::count(input, vrs.len());
        let len = vrs.len().max(n);
        let vr_ptr = if input.one_in(16) { null() } else { vrs.as_ptr() };
        let null_values = input.one_in(16);
        macro_rules! get {
            ($function:expr, $zero:expr) => {{
                let mut v = vec![$zero; len];
                let p = if null_values {
                    null_mut()
                } else {
                    v.as_mut_ptr()
                };
                (($function)(c, vr_ptr, vrs.len(), p, n), Effect::None)
            }};
        }
        macro_rules! set {
            ($function:expr, $pool:expr) => {{
                let v: Vec<_> = (0..len).map(|_| input.pick(&$pool)).collect();
                let p = if null_values { null() } else { v.as_ptr() };
                (($function)(c, vr_ptr, vrs.len(), p, n), Effect::OnSuccess)
            }};
        }
        let k = input.byte() as usize % 4;
        unsafe {
            match f {
                F::SetDebugLogging => {
                    let cats: Vec<CString> = (0..input.byte() % 3)
                        .map(|_| CString::new(input.pick(&CATEGORIES)).unwrap_or_default())
                        .collect();
                    let ptrs: Vec<_> = cats.iter().map(|s| s.as_ptr()).collect();
                    let p = if null_values { null() } else { ptrs.as_ptr() };
                    (
                        shared::set_debug_logging::<M>(f, c, input.bool(), ptrs.len(), p),
                        Effect::None,
                    )
                }
                F::EnterInitializationMode => {
                    let (td, tol) = (input.pick(&BOOLEANS), input.pick(&REALS));
                    let (start, sd, stop) = (
                        input.pick(&START_TIMES),
                        input.pick(&BOOLEANS),
                        input.pick(&STOP_TIMES),
                    );
                    (
                        api::enter_initialization_mode::<M>(c, td, tol, start, sd, stop),
                        Effect::Any,
                    )
                }
                F::ExitInitializationMode => (shared::exit_initialization_mode::<M>(f, c), Effect::Any),
                F::Terminate => (shared::terminate::<M>(f, c), Effect::OnSuccess),
                F::Reset => (shared::reset::<M>(f, c), Effect::OnSuccess),
                F::GetFloat64 => get!(api::get_float64::<M>, f64::NAN),
                F::GetInt32 => get!(api::get_int32::<M>, 0i32),
                F::GetInt64 => get!(api::get_int64::<M>, 0i64),
                F::GetBoolean => get!(api::get_boolean::<M>, 7u8),
                F::GetString => get!(api::get_string::<M>, null()),
                F::GetBinary => {
                    let (mut sizes, mut v) = (vec![0usize; len], vec![null(); len]);
                    (
                        api::get_binary::<M>(c, vr_ptr, vrs.len(), sizes.as_mut_ptr(), v.as_mut_ptr(), n),
                        Effect::None,
                    )
                }
                F::GetFloat32
                | F::GetInt8
                | F::GetUInt8
                | F::GetInt16
                | F::GetUInt16
                | F::GetUInt32
                | F::GetUInt64 => {
                    get!(
                        |c, vr, nvr, p, n| api::get_none::<M, u64>(f, "other", c, vr, nvr, p, n),
                        0u64
                    )
                }
                F::SetFloat64 => set!(api::set_float64::<M>, REALS),
                F::SetInt32 => set!(api::set_int32::<M>, INT32S),
                F::SetInt64 => set!(api::set_int64::<M>, INT64S),
                F::SetBoolean => set!(api::set_boolean::<M>, BOOLEANS),
                F::SetString => {
                    let v = vec![c"abc".as_ptr(); len];
                    (
                        api::set_string::<M>(c, vr_ptr, vrs.len(), v.as_ptr(), n),
                        Effect::OnSuccess,
                    )
                }
                F::SetBinary => {
                    let (sizes, v) = (vec![1usize; len], vec![c"a".as_ptr().cast::<u8>(); len]);
                    (
                        api::set_binary::<M>(c, vr_ptr, vrs.len(), sizes.as_ptr(), v.as_ptr(), n),
                        Effect::OnSuccess,
                    )
                }
                F::SetFloat32
                | F::SetInt8
                | F::SetUInt8
                | F::SetInt16
                | F::SetUInt16
                | F::SetUInt32
                | F::SetUInt64 => {
                    set!(
                        |c, vr, nvr, p, n| api::set_none::<M, u8>(f, "other", c, vr, nvr, p, n),
                        BOOLEANS
                    )
                }
                F::GetFmuState => self.get_fmu_state(c, k, null_values),
                F::SetFmuState => {
                    let s = if input.one_in(8) { c } else { self.states[k] };
                    let status = shared::set_fmu_state::<M>(f, c, s);
                    if status == Status::Ok {
                        let expected = self.expected[k].as_ref().expect("a live state's core");
                        assert!(
                            encoded::<M>(c) == *expected,
                            "fmi3SetFMUState: not the state taken"
                        );
                    }
                    (status, Effect::OnSuccess)
                }
                F::FreeFmuState => {
                    let status = shared::free_fmu_state::<M>(f, c, &mut self.states[k]);
                    if self.states[k].is_null() {
                        self.expected[k] = None;
                    }
                    (status, Effect::None)
                }
                F::SerializedFmuStateSize => {
                    let mut size = 0usize;
                    let p = if null_values {
                        null_mut()
                    } else {
                        &mut size as *mut usize
                    };
                    (
                        shared::serialized_fmu_state_size::<M>(f, c, self.states[k], p),
                        Effect::None,
                    )
                }
                F::SerializeFmuState => {
                    let mut size = 0;
                    let _ = shared::serialized_fmu_state_size::<M>(
                        F::SerializedFmuStateSize,
                        c,
                        self.states[k],
                        &mut size,
                    );
                    let size = size.saturating_sub(usize::from(input.one_in(4)));
                    let mut buf = vec![0u8; size];
                    let status =
                        shared::serialize_fmu_state::<M>(f, c, self.states[k], buf.as_mut_ptr().cast(), size);
                    if status == Status::Ok && self.serialized.len() < 8 {
                        self.serialized.push(buf);
                    }
                    (status, Effect::None)
                }
                F::DeserializeFmuState => {
                    let mut bytes = match self.serialized.len() {
                        0 => Vec::new(),
                        m => self.serialized[input.byte() as usize % m].clone(),
                    };
                    if input.one_in(4) && !bytes.is_empty() {
                        let at = input.byte() as usize % bytes.len();
                        bytes[at] ^= input.byte() | 1;
                    }
                    // Into an empty place: the one chosen is emptied first, through an instance
                    // that can free it (a NULL or fatally failed one refuses the call anyway).
                    let live =
                        fmu_core::api::guard::instance::<M>(c).is_some_and(|i| i.core().state() != State::Fatal);
                    if live && !self.states[k].is_null() {
                        assert_eq!(
                            shared::free_fmu_state::<M>(F::FreeFmuState, c, &mut self.states[k]),
                            Status::Ok
                        );
                        self.expected[k] = None;
                    }
                    let status = shared::deserialize_fmu_state::<M>(
                        f,
                        c,
                        bytes.as_ptr().cast(),
                        bytes.len(),
                        &mut self.states[k],
                    );
                    if status == Status::Ok {
                        // Only the layer's own bytes pass its checksum: they are the core.
                        self.expected[k] = Some(bytes);
                    }
                    (status, Effect::None)
                }
                F::DoStep => {
                    let t = if input.one_in(8) || c.is_null() {
                        input.pick(&START_TIMES)
                    } else {
                        fmu_core::testing::white_box::time_of::<M>(c)
                    };
                    let h = input.pick(&STEPS);
                    let (mut e, mut term, mut early, mut reached) = (7u8, 7u8, 7u8, f64::NAN);
                    let out = if input.one_in(16) {
                        null_mut()
                    } else {
                        &mut reached as *mut f64
                    };
                    let status =
                        api::do_step::<M>(c, t, h, input.pick(&BOOLEANS), &mut e, &mut term, &mut early, out);
                    if status == Status::Ok {
                        assert_eq!((e, term, early), (0, 0, 0), "fmi3DoStep: a flag set");
                        let now = fmu_core::testing::white_box::time_of::<M>(c);
                        assert_eq!(
                            reached.to_bits(),
                            now.to_bits(),
                            "lastSuccessfulTime is not the time reached"
                        );
                    }
                    (status, Effect::Any)
                }
                _ => (api::refused::<M>(c, f), Effect::None),
            }
        }
    }

    unsafe fn get_fmu_state(&mut self, c: *mut c_void, k: usize, null_out: bool) -> (Status, Effect) {
        let had = self.states[k];
        let p = if null_out {
            null_mut()
        } else {
            &mut self.states[k] as *mut FmuState
        };
        // SAFETY: the caller's contract.
        let status = unsafe { shared::get_fmu_state::<M>(F::GetFmuState, c, p) };
        if status == Status::Ok {
            assert!(
                had.is_null() || self.states[k] == had,
                "fmi3GetFMUState moved a state"
            );
            self.expected[k] = Some(unsafe { encoded::<M>(c) });
        }
        (status, Effect::None)
    }
}
