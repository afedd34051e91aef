//! The fuzz harnesses, generic over the model: each target runs them for every model of the
//! project, so a new model is one more line in each target.
//!
//! Everything goes through `fmi2::api::*::<M>`, the exact functions behind the C ABI, with the
//! C logger of `fmu-host` (which runs every message through `vsnprintf`, as fmpy does). After
//! each call the harness checks what the layer promises, reading the instance's core directly
//! (the `fmi2Component` is a `*mut fmi2::Instance<M>`) and comparing it through its serialized
//! form, which covers every field bit for bit.

use std::ffi::{c_char, c_int, CString};
use std::ptr::{null, null_mut};

use fmi2::api;
use fmi2::ffi::{CallbackFunctions, CallbackLogger, Component, FmuState, ValueReference};
use fmi2::state::{Function, State};
use fmi2::{Core, Fmu, Instance, Kind, Model, Status};
use fmu_host::logger::Environment;

/// The fuzzer's bytes, read front to back; reads past the end give zeros.
pub struct Input<'a> {
    data: &'a [u8],
}

impl<'a> Input<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Input { data }
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    /// True once in `n` byte values.
    pub fn one_in(&mut self, n: u8) -> bool {
        self.byte().is_multiple_of(n)
    }

    pub fn bool(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    pub fn f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        b.iter_mut().for_each(|x| *x = self.byte());
        f64::from_le_bytes(b)
    }

    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.byte() as usize % items.len()]
    }

    /// The rest of the input.
    pub fn rest(&mut self) -> &'a [u8] {
        std::mem::take(&mut self.data)
    }
}

/// The logger as the layer declares it. `fmu_host::logger::c_logger` has the same C signature
/// but for the status, which it takes as `int`: `fmi2::Status` is a `#[repr(C)]` enum of C int
/// size, so both describe the same C function.
pub fn logger() -> CallbackLogger {
    // SAFETY: see above.
    Some(unsafe {
        std::mem::transmute::<
            fmu_host::logger::CallbackLogger,
            unsafe extern "C" fn(
                *mut std::ffi::c_void,
                *const c_char,
                Status,
                *const c_char,
                *const c_char,
                ...
            ),
        >(fmu_host::logger::c_logger())
    })
}

fn callbacks(env: &Environment, with_logger: bool) -> CallbackFunctions {
    CallbackFunctions {
        logger: if with_logger { logger() } else { None },
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env.as_ptr(),
    }
}

/// The instance behind a live component.
fn instance<'a, M: Model>(c: Component) -> &'a Instance<M> {
    // SAFETY: only called with components returned by api::instantiate and not yet freed.
    unsafe { &*(c as *const Instance<M>) }
}

/// The instance's core, serialized: equal bytes mean equal cores, NaN payloads included.
fn encoded<M: Model>(c: Component) -> Vec<u8> {
    let inst = instance::<M>(c);
    fmi2::snapshot::encode(inst.guid(), inst.core()).expect("a core always encodes")
}

fn state_of<M: Model>(c: Component) -> State {
    instance::<M>(c).core().state()
}

/// Reals that break things: signed zeros, the extremes, subnormals, the non-finite.
const REALS: [f64; 18] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1e-3,
    -1e-3,
    2.1,
    1e3,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -1e-300,
];

/// Parameters get values on the scale of their start values (wrong sign, zero and non-finite
/// included) but not arbitrary magnitudes: a model's step cost may scale with a parameter
/// (`solver.h_max = 1e-300` asks for 1e297 integration steps per millisecond), which would be a
/// timeout, not a bug.
const PARAMETER_FACTORS: [f64; 10] = [1.0, 0.5, 2.0, 1.1, 0.9, 0.0, -1.0, f64::NAN, f64::INFINITY, -0.0];

/// Communication step sizes. Finite ones stay small for the same reason: without a stop time,
/// a step of 1e300 s is a legitimate and endless integration.
const STEPS: [f64; 14] = [
    1e-3,
    1e-3,
    1e-3,
    1e-4,
    5e-4,
    2e-3,
    1e-2,
    1e-12,
    5e-324,
    0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

const INTEGERS: [i32; 10] = [0, 1, 2, 3, 4, -1, 42, i32::MAX, i32::MIN, 1000];

const NAMES: [&str; 6] = ["fmu", "other", "%s%s%s%n%n", "ünïcödé name", "", "x"];

const CATEGORIES: [&str; 8] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
    "%n%s",
    "",
];

const RESOURCES: [&str; 5] = [
    "file:///nonexistent/resources/",
    "file:/r%20x/",
    "http://host/x",
    "",
    "file:///%zz",
];

/// A live instance and its logger environment.
struct Slot {
    c: Component,
    env: Box<Environment>,
    logger: bool,
}

/// What a call may do to its instance's core.
#[derive(PartialEq)]
enum Effect {
    /// Never changes the core.
    None,
    /// Changes it only on success.
    OnSuccess,
    /// May change it even when it fails (a step that fails, an initialization that fails).
    Any,
}

/// One fuzzed run of calls on up to two instances of `M` sharing a pool of FMU states.
pub struct CallSequence<M: Model> {
    fmu: &'static Fmu<M>,
    guid: CString,
    slots: [Option<Slot>; 2],
    states: [FmuState; 4],
    /// What each state holds, serialized, as the layer must give it back.
    expected: [Option<Vec<u8>>; 4],
    /// Serialized states seen, for fmi2DeSerializeFMUstate.
    serialized: Vec<Vec<u8>>,
}

const OPS: u8 = 35;

impl<M: Model> CallSequence<M> {
    pub fn new(fmu: &'static Fmu<M>) -> Self {
        let guid = CString::new(fmu.guid().expect("the GUID builds")).expect("no NUL in the GUID");
        CallSequence {
            fmu,
            guid,
            slots: [None, None],
            states: [null_mut(); 4],
            expected: [None, None, None, None],
            serialized: Vec::new(),
        }
    }

    /// Runs calls until the input is used up, then frees everything. The first instance exists
    /// from the start, so that the fuzzer spends its bytes on what follows.
    pub fn run(fmu: &'static Fmu<M>, data: &[u8]) {
        let mut s = Self::new(fmu);
        let mut input = Input::new(data);
        // Slot 0, a valid name and GUID, with a logger, loggingOn as the input says.
        let start = input.byte();
        s.instantiate(&mut Input::new(&[0, 2, 0, 0, 2, 0, 0, 0, 0, start & 1]));
        assert!(s.slots[0].is_some(), "the first instance");
        if start & 2 != 0 {
            // Half the runs start where a master is after a few steps: initialized, stepped,
            // a state taken and serialized (so fmi2DeSerializeFMUstate has real bytes to get).
            for call in [
                &[33, 0][..],
                &[25, 0, 3, 0, 1],
                &[25, 0, 3, 0, 1],
                &[16, 0, 0, 1],
                &[20, 0, 0, 3, 1],
            ] {
                s.call(&mut Input::new(call));
            }
        }
        let mut calls = 0;
        while !input.is_empty() && calls < 200 {
            s.call(&mut input);
            calls += 1;
        }
        s.finish();
    }

    /// The slot a byte names: mostly the first, sometimes the second, sometimes none (NULL).
    fn slot_index(which: u8) -> Option<usize> {
        match which % 8 {
            0..=5 => Some(0),
            6 => Some(1),
            _ => None,
        }
    }

    fn component(&self, which: Option<usize>) -> Component {
        match which.and_then(|k| self.slots[k].as_ref()) {
            Some(slot) => slot.c,
            None => null_mut(),
        }
    }

    fn slot(&self, c: Component) -> Option<&Slot> {
        self.slots.iter().flatten().find(|s| s.c == c && !c.is_null())
    }

    /// A value reference: mostly valid ones, sometimes just past the table or far off.
    fn vr(input: &mut Input) -> ValueReference {
        let n = M::variables().len() as u32;
        match input.byte() % 8 {
            0 => n,
            1 => u32::MAX,
            2 => input.u32(),
            _ => input.byte() as u32 % n.max(1),
        }
    }

    fn vrs(input: &mut Input) -> Vec<ValueReference> {
        let n = input.byte() % 5;
        (0..n).map(|_| Self::vr(input)).collect()
    }

    fn real_for(input: &mut Input, vr: ValueReference) -> f64 {
        let start = M::variables()
            .get(vr as usize)
            .and_then(|v| match (&v.kind, v.causality) {
                (Kind::Real { start, .. }, model_description::Causality::Parameter) => *start,
                _ => None,
            });
        match start {
            Some(s) => s * input.pick(&PARAMETER_FACTORS),
            None if input.one_in(4) => input.f64(),
            None => input.pick(&REALS),
        }
    }

    /// Performs one call chosen by the input and checks the layer's promises about it.
    fn call(&mut self, input: &mut Input) {
        let op = input.byte() % OPS;
        let which_byte = input.byte();
        let which = Self::slot_index(which_byte);
        let c = self.component(which);
        let other = self.component(Some(1 - which.unwrap_or(1)));
        let other = if other == c { null_mut() } else { other };
        let live = !c.is_null();
        let before = live.then(|| (state_of::<M>(c), encoded::<M>(c)));
        let other_before = (!other.is_null()).then(|| encoded::<M>(other));
        let seq = self.slot(c).map_or(0, |s| s.env.count());

        let mut checked = Checked {
            function: None,
            status: Status::Ok,
            effect: Effect::None,
        };
        // SAFETY (for every api call below): the pointers are NULL, or point to live memory of
        // the size the standard asks for; components are live instances or NULL.
        unsafe {
            match op {
                0 => return self.instantiate(input),
                1 => return self.free_instance(which),
                33 => {
                    // What a master does first: setup at 0, initialize, one step. Spelled as calls
                    // of this interpreter, so every one is checked as usual.
                    for call in [
                        &[3, which_byte, 0, 0, 0, 0, 0][..],
                        &[4, which_byte],
                        &[5, which_byte],
                        &[25, which_byte, 3, 0, 1],
                    ] {
                        self.call(&mut Input::new(call));
                    }
                    return;
                }
                2 => {
                    let n = input.byte() % 4;
                    let names: Vec<CString> = (0..n)
                        .map(|_| CString::new(input.pick(&CATEGORIES)).unwrap_or_default())
                        .collect();
                    let mut ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
                    if n > 0 && input.one_in(8) {
                        ptrs[0] = null();
                    }
                    let array = if n > 0 && input.one_in(8) {
                        null()
                    } else {
                        ptrs.as_ptr()
                    };
                    checked.status =
                        api::set_debug_logging::<M>(c, input.byte() as c_int % 3, ptrs.len(), array);
                    checked.function = Some(Function::SetDebugLogging);
                }
                3 => {
                    let start = input.pick(&[0.0, 0.0, 1.0, -1.0, 1e3, 1e9, 2.1, f64::NAN, f64::INFINITY]);
                    let stop = input.pick(&[1.0, 10.0, 0.5, 0.0, f64::NAN, f64::INFINITY, -1.0]);
                    let stop_defined = input.byte() as c_int % 3;
                    let tolerance_defined = input.byte() as c_int % 2;
                    let tolerance = input.pick(&REALS);
                    checked.status = api::setup_experiment::<M>(
                        c,
                        tolerance_defined,
                        tolerance,
                        start,
                        stop_defined,
                        stop,
                    );
                    checked.function = Some(Function::SetupExperiment);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        assert_eq!(instance::<M>(c).core().time().to_bits(), start.to_bits());
                    }
                }
                4 => {
                    checked.status = api::enter_initialization_mode::<M>(c);
                    checked.function = Some(Function::EnterInitializationMode);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        assert_eq!(state_of::<M>(c), State::InitializationMode);
                    }
                }
                5 => {
                    checked.status = api::exit_initialization_mode::<M>(c);
                    checked.function = Some(Function::ExitInitializationMode);
                    checked.effect = Effect::Any;
                    if live && Function::ExitInitializationMode.allowed_in(before_state(&before)) {
                        // Refused parameters leave the instance in initialization mode.
                        let want = if checked.status == Status::Ok {
                            State::StepComplete
                        } else {
                            State::InitializationMode
                        };
                        assert_eq!(
                            state_of::<M>(c),
                            want,
                            "after fmi2ExitInitializationMode: {:?}",
                            checked.status
                        );
                    }
                }
                6 => {
                    checked.status = api::terminate::<M>(c);
                    checked.function = Some(Function::Terminate);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        assert_eq!(state_of::<M>(c), State::Terminated);
                    }
                }
                7 => {
                    checked.status = api::reset::<M>(c);
                    checked.function = Some(Function::Reset);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        let fresh =
                            fmi2::snapshot::encode(instance::<M>(c).guid(), &Core::<M>::fresh()).unwrap();
                        assert!(
                            encoded::<M>(c) == fresh,
                            "fmi2Reset does not give a fresh instance"
                        );
                    }
                }
                8..=11 => {
                    let vrs = Self::vrs(input);
                    let null_value = input.one_in(8);
                    let null_vr = input.one_in(8);
                    let vr_ptr = if null_vr { null() } else { vrs.as_ptr() };
                    let (status, function) = match op {
                        8 => {
                            let mut v = vec![0.0; vrs.len()];
                            let p = if null_value { null_mut() } else { v.as_mut_ptr() };
                            (api::get_real::<M>(c, vr_ptr, vrs.len(), p), Function::GetReal)
                        }
                        9 => {
                            let mut v = vec![0; vrs.len()];
                            let p = if null_value { null_mut() } else { v.as_mut_ptr() };
                            (
                                api::get_integer::<M>(c, vr_ptr, vrs.len(), p),
                                Function::GetInteger,
                            )
                        }
                        10 => {
                            let mut v = vec![7; vrs.len()];
                            let p = if null_value { null_mut() } else { v.as_mut_ptr() };
                            let status = api::get_boolean::<M>(c, vr_ptr, vrs.len(), p);
                            if status == Status::Ok && !null_value {
                                assert!(
                                    v.iter().all(|&b| b == 0 || b == 1),
                                    "fmi2Boolean other than 0/1: {v:?}"
                                );
                            }
                            (status, Function::GetBoolean)
                        }
                        _ => {
                            let mut v = vec![null(); vrs.len()];
                            let p = if null_value { null_mut() } else { v.as_mut_ptr() };
                            (api::get_string::<M>(c, vr_ptr, vrs.len(), p), Function::GetString)
                        }
                    };
                    checked.status = status;
                    checked.function = Some(function);
                    // Reading in initialization mode computes the initial outputs.
                    checked.effect = if before_state(&before) == State::InitializationMode {
                        Effect::OnSuccess
                    } else {
                        Effect::None
                    };
                }
                12 => {
                    let vrs = Self::vrs(input);
                    let values: Vec<f64> = vrs.iter().map(|&vr| Self::real_for(input, vr)).collect();
                    checked.status = api::set_real::<M>(c, vrs.as_ptr(), vrs.len(), values.as_ptr());
                    checked.function = Some(Function::SetReal);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        let mut back = vec![0.0; vrs.len()];
                        read_back(
                            api::get_real::<M>(c, vrs.as_ptr(), vrs.len(), back.as_mut_ptr()),
                            &vrs,
                            &values,
                            &back,
                            |a, b| a.to_bits() == b.to_bits(),
                        );
                    }
                }
                13 => {
                    let vrs = Self::vrs(input);
                    let values: Vec<i32> = vrs.iter().map(|_| input.pick(&INTEGERS)).collect();
                    checked.status = api::set_integer::<M>(c, vrs.as_ptr(), vrs.len(), values.as_ptr());
                    checked.function = Some(Function::SetInteger);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        let mut back = vec![0; vrs.len()];
                        read_back(
                            api::get_integer::<M>(c, vrs.as_ptr(), vrs.len(), back.as_mut_ptr()),
                            &vrs,
                            &values,
                            &back,
                            |a, b| a == b,
                        );
                    }
                }
                14 => {
                    let vrs = Self::vrs(input);
                    let values: Vec<c_int> = vrs.iter().map(|_| input.pick(&[0, 1, 2, -1])).collect();
                    checked.status = api::set_boolean::<M>(c, vrs.as_ptr(), vrs.len(), values.as_ptr());
                    checked.function = Some(Function::SetBoolean);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        let mut back = vec![0; vrs.len()];
                        read_back(
                            api::get_boolean::<M>(c, vrs.as_ptr(), vrs.len(), back.as_mut_ptr()),
                            &vrs,
                            &values,
                            &back,
                            |a, b| (*a != 0) == (*b != 0),
                        );
                    }
                }
                15 => {
                    let vrs = Self::vrs(input);
                    let text = CString::new("%s%n").unwrap_or_default();
                    let values: Vec<*const c_char> = vrs
                        .iter()
                        .map(|_| if input.bool() { text.as_ptr() } else { null() })
                        .collect();
                    checked.status = api::set_string::<M>(c, vrs.as_ptr(), vrs.len(), values.as_ptr());
                    checked.function = Some(Function::SetString);
                    checked.effect = Effect::OnSuccess;
                }
                16 => {
                    let k = input.byte() as usize % 4;
                    let null_out = input.one_in(8);
                    let out: *mut FmuState = if null_out { null_mut() } else { &mut self.states[k] };
                    checked.status = api::get_fmu_state::<M>(c, out);
                    checked.function = Some(Function::GetFmuState);
                    if checked.status == Status::Ok {
                        assert!(!self.states[k].is_null());
                        self.expected[k] = Some(before.as_ref().map(|b| b.1.clone()).unwrap_or_default());
                    }
                }
                17 => {
                    let k = input.byte() as usize % 4;
                    // Sometimes the instance itself, as a state of the wrong kind.
                    let state = if input.one_in(8) { c } else { self.states[k] };
                    checked.status = api::set_fmu_state::<M>(c, state);
                    checked.function = Some(Function::SetFmuState);
                    checked.effect = Effect::OnSuccess;
                    if checked.status == Status::Ok {
                        assert!(state == self.states[k]);
                        assert!(
                            Some(encoded::<M>(c)) == self.expected[k],
                            "fmi2SetFMUstate did not restore the state"
                        );
                    }
                }
                18 => {
                    let k = input.byte() as usize % 4;
                    let out: *mut FmuState = if input.one_in(8) {
                        null_mut()
                    } else {
                        &mut self.states[k]
                    };
                    checked.status = api::free_fmu_state::<M>(c, out);
                    checked.function = Some(Function::FreeFmuState);
                    if checked.status == Status::Ok && !out.is_null() {
                        assert!(self.states[k].is_null());
                        self.expected[k] = None;
                    }
                }
                19 => {
                    let k = input.byte() as usize % 4;
                    let mut size = usize::MAX;
                    let out: *mut usize = if input.one_in(8) { null_mut() } else { &mut size };
                    checked.status = api::serialized_fmu_state_size::<M>(c, self.states[k], out);
                    checked.function = Some(Function::SerializedFmuStateSize);
                    if checked.status == Status::Ok {
                        assert_eq!(Some(size), self.expected[k].as_ref().map(Vec::len));
                    }
                }
                20 => {
                    let k = input.byte() as usize % 4;
                    let want = self.expected[k].as_ref().map_or(0, Vec::len);
                    let size = match input.byte() % 6 {
                        0 => 0,
                        1 => want.saturating_sub(1),
                        2 => want + 100,
                        _ => want,
                    };
                    let mut buffer = vec![0u8; size];
                    let p = if input.one_in(8) {
                        null_mut()
                    } else {
                        buffer.as_mut_ptr() as *mut c_char
                    };
                    checked.status = api::serialize_fmu_state::<M>(c, self.states[k], p, size);
                    checked.function = Some(Function::SerializeFmuState);
                    if checked.status == Status::Ok {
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
                        assert_eq!(checked.status, Status::Error, "a too small buffer was accepted");
                    }
                }
                21 => {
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
                    checked.status = api::deserialize_fmu_state::<M>(c, p, bytes.len(), out);
                    checked.function = Some(Function::DeSerializeFmuState);
                    if checked.status == Status::Ok {
                        assert!(!self.states[k].is_null());
                        self.expected[k] = Some(bytes);
                    }
                }
                22 => {
                    checked.status = api::get_directional_derivative::<M>(c);
                    checked.function = Some(Function::GetDirectionalDerivative);
                    assert_eq!(checked.status, Status::Error);
                }
                23 => {
                    checked.status = api::set_real_input_derivatives::<M>(c);
                    checked.function = Some(Function::SetRealInputDerivatives);
                    assert_eq!(checked.status, Status::Error);
                }
                24 => {
                    checked.status = api::get_real_output_derivatives::<M>(c);
                    checked.function = Some(Function::GetRealOutputDerivatives);
                    assert_eq!(checked.status, Status::Error);
                }
                25..=28 => {
                    let time = if live { instance::<M>(c).core().time() } else { 0.0 };
                    let t = match input.byte() % 8 {
                        0 => time + 1.0,
                        1 => input.pick(&REALS),
                        2 => time + 1e-12,
                        _ => time,
                    };
                    let h = input.pick(&STEPS);
                    checked.status = api::do_step::<M>(c, t, h, input.byte() as c_int % 2);
                    checked.function = Some(Function::DoStep);
                    checked.effect = Effect::Any;
                    if live {
                        let core = instance::<M>(c).core();
                        match checked.status {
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
                                let unchanged = before.as_ref().is_some_and(|b| b.1 == encoded::<M>(c));
                                assert!(
                                    unchanged || core.state() == State::Error,
                                    "a failed step left state {:?}",
                                    core.state()
                                );
                            }
                            other => panic!("fmi2DoStep returned {other:?}"),
                        }
                    }
                }
                29 => {
                    checked.status = api::cancel_step::<M>(c);
                    checked.function = Some(Function::CancelStep);
                    assert_eq!(checked.status, Status::Error);
                }
                30..=32 => {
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
                            let mut v = null();
                            let p = if null_out {
                                null_mut()
                            } else {
                                &mut v as *mut *const c_char
                            };
                            (api::get_string_status::<M>(c, kind, p), Function::GetStringStatus)
                        }
                    };
                    checked.status = status;
                    checked.function = Some(function);
                }
                _ => {
                    // A state handed over as an instance: the tags tell them apart.
                    let state = self.states[input.byte() as usize % 4];
                    if !state.is_null() {
                        assert_eq!(api::do_step::<M>(state, 0.0, 1e-3, 1), Status::Error);
                        assert_eq!(api::reset::<M>(state), Status::Error);
                        api::free_instance::<M>(state);
                    }
                    return;
                }
            }
        }
        self.check(c, before, other, other_before, seq, checked);
    }

    /// The promises every call keeps.
    fn check(
        &self,
        c: Component,
        before: Option<(State, Vec<u8>)>,
        other: Component,
        other_before: Option<Vec<u8>>,
        seq: u64,
        checked: Checked,
    ) {
        let Checked {
            function,
            status,
            effect,
        } = checked;
        let function = function.expect("every call names its function");
        if trace() {
            let state = |c: Component| (!c.is_null()).then(|| state_of::<M>(c).name());
            eprintln!(
                "{} on {c:?}: {status:?}, {:?} -> {:?}",
                function.name(),
                before.as_ref().map(|b| b.0.name()),
                state(c)
            );
        }
        assert!(
            status != Status::Fatal,
            "{} returned fmi2Fatal: a panic inside the FMU",
            function.name()
        );
        assert!(
            status != Status::Pending,
            "{} returned fmi2Pending",
            function.name()
        );
        if let (false, Some(b)) = (other.is_null(), other_before) {
            assert!(
                encoded::<M>(other) == b,
                "{} on one instance changed another",
                function.name()
            );
        }
        let Some((state, bytes)) = before else {
            assert_eq!(
                status,
                Status::Error,
                "{} accepted a NULL instance",
                function.name()
            );
            return;
        };
        let unchanged = encoded::<M>(c) == bytes;
        if !function.allowed_in(state) {
            assert_eq!(
                status,
                Status::Error,
                "{} allowed in state {}",
                function.name(),
                state.name()
            );
            assert!(
                unchanged,
                "{} refused in state {} changed the instance",
                function.name(),
                state.name()
            );
        }
        match effect {
            Effect::None => assert!(unchanged, "{} changed the instance", function.name()),
            Effect::OnSuccess if status >= Status::Discard => {
                assert!(
                    unchanged,
                    "{} failed with {status:?} but changed the instance",
                    function.name()
                )
            }
            _ => {}
        }
        if let Some(slot) = self.slot(c) {
            let messages = slot.env.messages_since(seq);
            if slot.logger && status >= Status::Discard {
                let want = fmu_host::Status::from_raw(status as c_int);
                assert!(
                    messages.iter().any(|m| m.status == want),
                    "{} returned {status:?} without a message",
                    function.name()
                );
            }
            check_messages(&slot.env, &messages);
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

    fn instantiate(&mut self, input: &mut Input) {
        let k = input.byte() as usize % 2;
        if self.slots[k].is_some() {
            return;
        }
        let name = match input.byte() % 8 {
            0 => None,
            1 => Some("n".repeat(3000)),
            _ => Some(input.pick(&NAMES).to_string()),
        };
        let fmu_type = input.pick(&[1, 1, 1, 1, 0, 2, -1]);
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap_or_default();
        let guid = match input.byte() % 8 {
            0 => null(),
            1 => wrong.as_ptr(),
            _ => self.guid.as_ptr(),
        };
        let resources = CString::new(input.pick(&RESOURCES)).unwrap_or_default();
        let resources = if input.bool() { resources.as_ptr() } else { null() };
        let functions_kind = input.byte() % 8;
        let env = Environment::new(name.as_deref().unwrap_or(""), false, None);
        let with_logger = functions_kind != 1;
        let callbacks = callbacks(&env, with_logger);
        let functions: *const CallbackFunctions = if functions_kind == 2 { null() } else { &callbacks };
        let c_name = name
            .as_ref()
            .map(|n| CString::new(n.as_str()).unwrap_or_default());
        let name_ptr = c_name.as_ref().map_or(null(), |n| n.as_ptr());
        // SAFETY: valid or NULL pointers.
        let c = unsafe {
            api::instantiate::<M>(
                self.fmu,
                name_ptr,
                fmu_type,
                guid,
                resources,
                functions,
                input.bool() as c_int,
                input.bool() as c_int,
            )
        };
        // Hosts may free their strings after fmi2Instantiate: the instance must not need them.
        drop(c_name);
        let should = !functions.is_null()
            && name.as_ref().is_some_and(|n| !n.is_empty())
            && fmu_type == 1
            && guid == self.guid.as_ptr();
        assert_eq!(!c.is_null(), should, "fmi2Instantiate gave {c:?}");
        let messages = env.messages_since(0);
        check_messages(&env, &messages);
        if c.is_null() {
            if !functions.is_null() && with_logger {
                assert!(
                    messages.iter().any(|m| m.status == fmu_host::Status::Error),
                    "failed fmi2Instantiate without a message"
                );
            }
            return;
        }
        assert_eq!(state_of::<M>(c), State::Instantiated);
        let fresh = fmi2::snapshot::encode(instance::<M>(c).guid(), &Core::<M>::fresh()).unwrap();
        assert!(encoded::<M>(c) == fresh, "a new instance is not fresh");
        self.slots[k] = Some(Slot {
            c,
            env,
            logger: with_logger,
        });
    }

    fn free_instance(&mut self, which: Option<usize>) {
        if let Some(slot) = which.and_then(|k| self.slots[k].take()) {
            // SAFETY: a live instance, freed once.
            unsafe { api::free_instance::<M>(slot.c) };
        } else {
            // SAFETY: NULL is ignored.
            unsafe { api::free_instance::<M>(null_mut()) };
        }
    }

    /// Frees every state (with a live instance, made for that if need be) and every instance.
    fn finish(&mut self) {
        if self.states.iter().any(|s| !s.is_null()) {
            if self.slots.iter().all(Option::is_none) {
                let env = Environment::new("cleanup", false, None);
                let cb = callbacks(&env, true);
                // SAFETY: valid arguments.
                let c = unsafe {
                    api::instantiate::<M>(
                        self.fmu,
                        c"cleanup".as_ptr(),
                        1,
                        self.guid.as_ptr(),
                        null(),
                        &cb,
                        0,
                        0,
                    )
                };
                assert!(!c.is_null());
                self.slots[0] = Some(Slot { c, env, logger: true });
            }
            let c = self
                .slots
                .iter()
                .flatten()
                .next()
                .map(|s| s.c)
                .expect("a live instance");
            for s in &mut self.states {
                if !s.is_null() {
                    // SAFETY: a live state of this model.
                    let status = unsafe { api::free_fmu_state::<M>(c, s) };
                    assert_eq!(status, Status::Ok, "a state could not be freed");
                }
            }
        }
        for slot in self.slots.iter_mut().filter_map(Option::take) {
            // SAFETY: a live instance, freed once.
            unsafe { api::free_instance::<M>(slot.c) };
        }
    }
}

/// `FUZZ_TRACE=1` prints every call (to replay a crash: `FUZZ_TRACE=1 cargo fuzz run TARGET FILE`).
fn trace() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("FUZZ_TRACE").is_some())
}

struct Checked {
    function: Option<Function>,
    status: Status,
    effect: Effect,
}

fn before_state(before: &Option<(State, Vec<u8>)>) -> State {
    before.as_ref().map_or(State::Fatal, |b| b.0)
}

/// After a successful set in a state where reading is allowed too, each variable reads back as
/// the last value written to it.
fn read_back<T: std::fmt::Debug>(
    status: Status,
    vrs: &[u32],
    values: &[T],
    back: &[T],
    same: impl Fn(&T, &T) -> bool,
) {
    if status != Status::Ok {
        return;
    }
    for (i, vr) in vrs.iter().enumerate() {
        let last = vrs.iter().rposition(|v| v == vr).unwrap_or(i);
        assert!(
            same(&values[last], &back[i]),
            "value reference {vr}: set {:?}, read {:?}",
            values[last],
            back[i]
        );
    }
}

/// What every message must be: from this instance, UTF-8, under the length hosts cut at.
fn check_messages(env: &Environment, messages: &[fmu_host::logger::Message]) {
    let anomalies = env.anomalies();
    assert!(anomalies.is_empty(), "logger anomalies: {anomalies:?}");
    for m in messages {
        assert!(
            (0..2000).contains(&m.length),
            "message of {} bytes: {:.80}",
            m.length,
            m.text
        );
    }
}

/// The deserialize harness: bytes into fmi2DeSerializeFMUstate on an initialized instance.
///
/// The first byte chooses how the bytes are built: as given (almost always refused: the layer's
/// checksum and GUID stand in the way), as the payload of a correctly framed and checksummed
/// state (so the fuzzer reaches the decoding of the instance core itself), or as edits to a real
/// state, reframed. Whatever happens the instance must be unchanged, and an accepted state must
/// be usable: it can be set, serialized back to the same bytes, stepped (or the step refused
/// cleanly) and reset.
pub fn deserialize<M: Model>(fmu: &'static Fmu<M>, data: &[u8]) {
    let mut input = Input::new(data);
    let mode = input.byte();
    let steps = input.byte() % 4;
    let guid = CString::new(fmu.guid().expect("the GUID builds")).expect("no NUL in the GUID");
    let env = Environment::new("fmu", false, None);
    let cb = callbacks(&env, true);
    // SAFETY (for every api call below): valid pointers and a live instance.
    unsafe {
        let c = api::instantiate::<M>(fmu, c"fmu".as_ptr(), 1, guid.as_ptr(), null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(api::enter_initialization_mode::<M>(c), Status::Ok);
        assert_eq!(api::exit_initialization_mode::<M>(c), Status::Ok);
        for k in 0..steps {
            assert_eq!(api::do_step::<M>(c, f64::from(k) * 1e-3, 1e-3, 1), Status::Ok);
        }
        let real = encoded::<M>(c);
        let mut edit = |mut bytes: Vec<u8>| {
            while !input.is_empty() {
                let at = (input.byte() as usize) << 8 | input.byte() as usize;
                let n = bytes.len().max(1);
                match input.byte() % 4 {
                    0 => bytes.truncate(at % (n + 1)),
                    1 => bytes.insert(at % (bytes.len() + 1), input.byte()),
                    _ => {
                        if let Some(x) = bytes.get_mut(at % n) {
                            *x = input.byte();
                        }
                    }
                }
            }
            bytes
        };
        let crafted = matches!(mode % 4, 1 | 2);
        let bytes = match mode % 4 {
            0 => input.rest().to_vec(),
            1 => frame(&guid, input.rest()),
            2 => frame(&guid, &edit(payload_of(&real).to_vec())),
            _ => edit(real.clone()),
        };
        let before = encoded::<M>(c);
        let mut state: FmuState = null_mut();
        let status =
            api::deserialize_fmu_state::<M>(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut state);
        assert!(
            encoded::<M>(c) == before,
            "fmi2DeSerializeFMUstate changed the instance"
        );
        check_messages(&env, &env.messages_since(0));
        match status {
            Status::Ok => assert!(!state.is_null()),
            Status::Error => assert!(state.is_null(), "a refused state was stored"),
            other => panic!("fmi2DeSerializeFMUstate returned {other:?}"),
        }
        if !crafted && status == Status::Ok {
            // Without a recomputed checksum only the layer's own bytes get through.
            assert!(bytes == real, "damaged bytes were accepted as a state");
        }
        if status == Status::Ok {
            let mut size = 0;
            assert_eq!(
                api::serialized_fmu_state_size::<M>(c, state, &mut size),
                Status::Ok
            );
            let mut again = vec![0u8; size];
            assert_eq!(
                api::serialize_fmu_state::<M>(c, state, again.as_mut_ptr() as *mut c_char, size),
                Status::Ok
            );
            // One state, one encoding: what is accepted serializes back to the same bytes.
            // postcard takes over-long varints, so a crafted state may re-serialize shorter; the
            // re-serialized form is canonical: it reads back to itself.
            if again != bytes {
                let mut state2: FmuState = null_mut();
                let s2 = api::deserialize_fmu_state::<M>(
                    c,
                    again.as_ptr() as *const c_char,
                    again.len(),
                    &mut state2,
                );
                assert_eq!(s2, Status::Ok, "a re-serialized state is refused");
                let mut again2 = vec![0u8; size];
                assert_eq!(
                    api::serialize_fmu_state::<M>(c, state2, again2.as_mut_ptr() as *mut c_char, size),
                    Status::Ok
                );
                assert!(again2 == again, "serialization is not canonical");
                assert_eq!(api::free_fmu_state::<M>(c, &mut state2), Status::Ok);
            }
            assert_eq!(api::set_fmu_state::<M>(c, state), Status::Ok);
            assert!(
                encoded::<M>(c) == again,
                "the restored instance differs from the state"
            );
            let core = instance::<M>(c).core();
            let (t, s) = (core.time(), core.state());
            let seq = env.count();
            let status = if !steppable::<M>(core.model()) {
                Status::Error
            } else if crafted && !strict() {
                panics_caught_by_the_layer(|| api::do_step::<M>(c, t, 1e-3, 1))
            } else {
                api::do_step::<M>(c, t, 1e-3, 1)
            };
            if !Function::DoStep.allowed_in(s) {
                assert_eq!(status, Status::Error);
            }
            if status == Status::Fatal {
                // A crafted state can hold what the model never produces itself; a panic the
                // model then hits must end in the layer's guard: logged, the instance Fatal,
                // everything but fmi2FreeInstance refused.
                let logged = env.messages_since(seq);
                assert!(
                    logged.iter().any(|m| m.status == fmu_host::Status::Fatal),
                    "fmi2Fatal without a message"
                );
                assert_eq!(state_of::<M>(c), State::Fatal);
                assert_eq!(api::reset::<M>(c), Status::Error);
                report_model_panic(&logged);
                // Only a live instance frees states: a second one, as the first is Fatal.
                let c2 = api::instantiate::<M>(fmu, c"fmu".as_ptr(), 1, guid.as_ptr(), null(), &cb, 0, 0);
                assert_eq!(api::free_fmu_state::<M>(c2, &mut state), Status::Ok);
                api::free_instance::<M>(c2);
            } else {
                assert_eq!(api::reset::<M>(c), Status::Ok);
                assert_eq!(api::free_fmu_state::<M>(c, &mut state), Status::Ok);
            }
        }
        api::free_instance::<M>(c);
    }
}

thread_local! {
    static CAUGHT_BY_THE_LAYER: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` letting a panic reach the layer's guard. libFuzzer's panic hook aborts on every
/// panic, caught or not, which is what every other call wants.
fn panics_caught_by_the_layer<T>(f: impl FnOnce() -> T) -> T {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CAUGHT_BY_THE_LAYER.with(std::cell::Cell::get) {
                previous(info);
            }
        }));
    });
    CAUGHT_BY_THE_LAYER.with(|c| c.set(true));
    let result = f();
    CAUGHT_BY_THE_LAYER.with(|c| c.set(false));
    result
}

/// `FUZZ_STRICT=1`: a model panic while stepping a crafted state aborts the run too (see
/// `deserialize`).
fn strict() -> bool {
    static STRICT: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *STRICT.get_or_init(|| std::env::var_os("FUZZ_STRICT").is_some())
}

/// Prints the first caught model panic of the process, so that a run shows it once.
fn report_model_panic(messages: &[fmu_host::logger::Message]) {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let text = messages
            .iter()
            .map(|m| m.text.as_str())
            .collect::<Vec<_>>()
            .join("; ");
        eprintln!("note: a crafted state made the model panic, caught by the layer: {text}");
    });
}

/// Whether a step of 1e-3 s costs what it normally does: every Real parameter with a positive
/// start value is within three decades of it (see [`PARAMETER_FACTORS`]).
fn steppable<M: Model>(model: &M) -> bool {
    M::variables().iter().all(|v| match (&v.kind, v.causality) {
        (
            Kind::Real {
                start: Some(s), get, ..
            },
            model_description::Causality::Parameter,
        ) if *s > 0.0 => {
            let x = get(model, v.index);
            x >= s * 1e-3 && x <= s * 1e3
        }
        _ => true,
    })
}

/// The layer's framing (fmi2::snapshot) around `payload`, with the right checksum.
fn frame(guid: &CString, payload: &[u8]) -> Vec<u8> {
    let guid = guid.as_bytes();
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 30);
    out.extend_from_slice(b"FMI2STATE\0");
    out.extend_from_slice(&fmi2::snapshot::FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// The payload of a framed state (empty if the bytes are too short to hold one).
fn payload_of(bytes: &[u8]) -> &[u8] {
    let guid_len = bytes
        .get(14..18)
        .map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    let start = 18 + guid_len + 8;
    bytes.get(start..bytes.len().saturating_sub(4)).unwrap_or(&[])
}
