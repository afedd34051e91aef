//! The `fmi3_call_sequence` target's driver: fuzzed FMI 3.0 calls (src/fmi3/calls.rs) on up to
//! two instances sharing a pool of FMU states, and the layer's promises checked after each.
//!
//! Every instance function of `fmi3::state::Function::ALL` (through the functions behind its C
//! symbol, as `fmi3::export_fmu!` calls them) and the three instantiate functions. After each
//! call: never fmi3Fatal (no panic) and never fmi2Pending; a NULL instance is refused; a call
//! the state table does not allow, or a function refused by design, returns fmi3Error and
//! changes nothing; getters and the FMU-state functions never change the instance, other
//! failed calls neither (a step that stops inside it ends in Terminated); the other instance
//! is untouched; every Discard or Error is logged with that status, under 2000 bytes (the
//! recording callback of `fmi3::testing` checks `#` escaping); a step that succeeds says so in
//! its out-arguments; fmi3Reset gives a fresh instance; a set value reads back; a restored
//! state equals the one taken.

use std::ffi::{c_void, CString};
use std::ptr::{null, null_mut};

use fmu_core::api as shared;
use fmu_core::call::State as Core;
use fmu_core::testing::white_box::{encoded, instance, peek, state_of};
use fmu_core::{Interface, Model, Status};
use fmi3::api;
use fmi3::ffi::FmuState;
use fmi3::state::{Function as F, Rule, State};
use fmi3::testing::{instantiate_raw, logger, HostLog, Instantiation, Recorded};

use crate::input::Input;
use crate::release::Release;
use crate::pools::NAMES;

pub(crate) struct Slot {
    pub(crate) c: *mut c_void,
    pub(crate) log: Box<HostLog>,
}

/// One fuzzed run of FMI 3.0 calls on up to two instances of `M`.
pub struct Fmi3Sequence<M: Model> {
    pub(crate) token: CString,
    pub(crate) foreign: CString,
    pub(crate) slots: [Option<Slot>; 2],
    pub(crate) states: [FmuState; 4],
    /// What each state holds, as the instance core it was taken from, serialized.
    pub(crate) expected: [Option<Vec<u8>>; 4],
    pub(crate) serialized: Vec<Vec<u8>>,
    /// The Model Exchange target: its operation codes, its first instance and its warm start
    /// (src/fmi3/me_call_sequence.rs).
    pub(crate) me_target: bool,
    _model: std::marker::PhantomData<M>,
}

/// What a call may do to its instance's core.
#[derive(PartialEq)]
pub(crate) enum Effect {
    None,
    OnSuccess,
    Any,
}

impl<M: Model> Fmi3Sequence<M> {
    /// Runs calls until the input is used up (at most 200), then frees everything. `Foreign`
    /// is another model, whose token a wrong instantiation passes.
    pub fn run<Foreign: Model>(data: &[u8]) {
        Self::run_as::<Foreign>(data, false)
    }

    /// As [`Fmi3Sequence::run`], for the Co-Simulation target or (`me_target`) the Model
    /// Exchange one, whose first instance is made by fmi3InstantiateModelExchange and whose warm
    /// start is an ME master's.
    pub(crate) fn run_as<Foreign: Model>(data: &[u8], me_target: bool) {
        let mut s = Fmi3Sequence::<M> {
            me_target,
            token: fmi3::testing::token::<M>(),
            foreign: fmi3::testing::token::<Foreign>(),
            slots: [None, None],
            states: [null_mut(); 4],
            expected: [None, None, None, None],
            serialized: Vec::new(),
            _model: std::marker::PhantomData,
        };
        let mut input = Input::new(data);
        if me_target {
            s.instantiate_model_exchange(0, 0);
        } else {
            s.instantiate(0, 0);
        }
        assert!(s.slots[0].is_some(), "the first instance");
        // The first byte: whether the first instance starts in Step Mode (Continuous-Time Mode
        // for Model Exchange), as a master has it after initialization, so that the fuzzer
        // spends its bytes on what follows.
        let warm = input.bool();
        if warm && me_target {
            assert!(s.master_start(0), "the warm start: not in Continuous-Time Mode");
        } else if warm {
            let c = s.c(Some(0));
            // SAFETY: a live instance.
            unsafe {
                assert_eq!(
                    api::enter_initialization_mode::<M>(c, 0, 0.0, 0.0, 0, 0.0),
                    Status::Ok
                );
                assert_eq!(
                    shared::exit_initialization_mode::<M>(F::ExitInitializationMode, c),
                    Status::Ok
                );
            }
        }
        let mut calls = 0;
        while !input.is_empty() && calls < 200 {
            s.call(&mut input);
            calls += 1;
        }
        s.release();
    }

    pub(crate) fn instantiate(&mut self, k: usize, how: u8) {
        if self.slots[k].is_some() {
            return;
        }
        let name = CString::new(NAMES[how as usize / 8 % NAMES.len()]).unwrap_or_default();
        let fmi2_guid = fmi2::testing::guid::<M>();
        let log = HostLog::new(name.to_str().unwrap_or(""));
        let mut a = Instantiation::valid(&name, &self.token, log.env(), logger());
        let vr = [1u32];
        match how % 8 {
            1 => a.token = self.foreign.as_ptr(),
            2 => a.token = fmi2_guid.as_ptr(),
            3 => a.token = null(),
            4 => a.event_mode_used = true,
            5 => (a.intermediate, a.n_intermediate) = (vr.as_ptr(), 1),
            6 => a.logging_on = false,
            _ => {}
        }
        // SAFETY: valid or NULL pointers; the log outlives the instance (both in the slot).
        let c = unsafe { instantiate_raw::<M>(&a) };
        let records = log.take();
        if c.is_null() {
            assert!(
                records.iter().any(|r| r.status == Status::Error),
                "fmi3InstantiateCoSimulation returned NULL without a message"
            );
        } else {
            assert!(matches!(how % 8, 0 | 6 | 7) && !NAMES[how as usize / 8 % NAMES.len()].trim().is_empty());
            self.slots[k] = Some(Slot { c, log });
        }
    }

    pub(crate) fn c(&self, which: Option<usize>) -> *mut c_void {
        which
            .and_then(|k| self.slots[k].as_ref())
            .map_or(null_mut(), |s| s.c)
    }

    /// One call chosen by the input, then the checks.
    fn call(&mut self, input: &mut Input) {
        if self.me_target {
            return self.model_exchange_call(input);
        }
        let code = input.byte() as usize % (F::ALL.len() + 4);
        let which = match input.byte() % 8 {
            0..=5 => Some(0),
            6 => Some(1),
            _ => None,
        };
        let f = match code.checked_sub(F::ALL.len()) {
            None => F::ALL[code],
            // fmi3DoStep more often, so that runs get somewhere in time.
            Some(0 | 1) => F::DoStep,
            Some(2) => return self.instantiate(usize::from(which == Some(1)), input.byte()),
            Some(_) => {
                let log = HostLog::new("other");
                let name = if input.bool() { c"x".as_ptr() } else { null() };
                // SAFETY: valid or NULL pointers.
                let c = unsafe {
                    api::instantiate_other::<M>("fmi3InstantiateModelExchange", name, log.env(), logger(), 1)
                };
                assert!(c.is_null() && log.take().len() == 1);
                return;
            }
        };
        self.checked(f, which, input)
    }

    /// `f` on the instance of slot `which` (NULL for `None`), its arguments from the input, then
    /// the checks every call gets.
    pub(crate) fn checked(&mut self, f: F, which: Option<usize>, input: &mut Input) {
        if f == F::FreeInstance {
            if let Some(slot) = which.and_then(|k| self.slots[k].take()) {
                // SAFETY: a live instance, freed once; its states stay valid (freed later).
                unsafe { shared::free_instance::<M>(slot.c) };
            }
            return;
        }
        let c = self.c(which);
        let other = self.c(Some(1 - which.unwrap_or(1)));
        let other = if other == c { null_mut() } else { other };
        // SAFETY (white-box reads): NULL (not read) or live instances, no call running.
        let before = (!c.is_null()).then(|| unsafe { (state_of::<M>(c), encoded::<M>(c), peek::<M>(c)) });
        let other_before = (!other.is_null()).then(|| unsafe { encoded::<M>(other) });
        // SAFETY: as above.
        let interface = if c.is_null() {
            Interface::CoSimulation
        } else {
            unsafe { instance::<M>(c) }.interface()
        };
        // SAFETY: `c` is NULL or live; every pointer passed is NULL or live memory of the size
        // passed with it.
        let (status, effect) = unsafe {
            if self.me_target && crate::fmi3::me_calls::is_model_exchange(f) {
                self.perform_model_exchange(f, c, input)
            } else {
                self.perform(f, c, input)
            }
        };
        assert!(
            status != Status::Fatal,
            "{} returned fmi3Fatal: a panic inside the FMU",
            f.name()
        );
        assert!(status != Status::Pending, "{} returned fmi2Pending", f.name());
        if let Some(b) = other_before {
            assert!(
                unsafe { encoded::<M>(other) } == b,
                "{} on one instance changed another",
                f.name()
            );
        }
        let Some((core, bytes, view)) = before else {
            assert_eq!(status, Status::Error, "{} accepted a NULL instance", f.name());
            return;
        };
        // Reading in Initialization Mode computes the initial outputs (3.0.2, 2.3.3); in Event
        // and Continuous-Time Mode it brings them up to the time, states and inputs set since.
        let reads = matches!(f, F::GetFloat64 | F::GetInt32 | F::GetInt64 | F::GetBoolean);
        let computes = matches!(
            core,
            Core::InitializationMode | Core::EventMode | Core::ContinuousTimeMode
        );
        let effect = if reads && computes {
            Effect::OnSuccess
        } else {
            effect
        };
        // SAFETY: as above.
        let (after, after_view) = unsafe { (encoded::<M>(c), peek::<M>(c)) };
        let refused = !f.allowed_in(State::of(core)) || matches!(f.rule(), Rule::Refused(_));
        if refused {
            assert_eq!(status, Status::Error, "{} allowed in {:?}", f.name(), core);
            assert!(
                after_view == view,
                "{} refused in {:?} changed the instance",
                f.name(),
                core
            );
        }
        match effect {
            Effect::None => assert!(after == bytes, "{} changed the instance", f.name()),
            Effect::OnSuccess if status >= Status::Discard => {
                assert!(
                    after_view == view,
                    "{} failed ({status:?}) but changed the instance",
                    f.name()
                )
            }
            _ => {}
        }
        if f == F::DoStep && interface == Interface::ModelExchange {
            assert_eq!(
                status,
                Status::Error,
                "fmi3DoStep accepted a Model Exchange instance"
            );
        }
        if f == F::DoStep {
            let now = unsafe { state_of::<M>(c) };
            match status {
                Status::Discard => assert!(
                    after == bytes && now == Core::StepComplete,
                    "a Discard changed the instance"
                ),
                Status::Error => assert!(after == bytes || now == Core::Error, "a failed step left {now:?}"),
                _ => {}
            }
        }
        if f == F::Reset && status == Status::Ok {
            assert!(
                after == unsafe { crate::inspect::fresh::<M>(c) },
                "fmi3Reset: not a fresh instance"
            );
        }
        let slot = self
            .slots
            .iter()
            .flatten()
            .find(|s| s.c == c)
            .expect("a live slot");
        let records = slot.log.take();
        if status >= Status::Discard {
            assert!(
                records.iter().any(|r| r.status == status),
                "{} returned {status:?} without a message",
                f.name()
            );
        }
        for r in &records {
            assert!(r.message.len() < 2000, "message of {} bytes", r.message.len());
        }
    }
}

impl<M: Model> Release for Fmi3Sequence<M> {
    type Slot = Slot;

    fn parts(&mut self) -> (&mut [Option<Slot>; 2], &mut [FmuState; 4]) {
        (&mut self.slots, &mut self.states)
    }

    fn fresh(&mut self) {
        self.instantiate(0, 0);
    }

    unsafe fn free_state(slot: &Slot, state: &mut FmuState) -> Status {
        // SAFETY: as the caller promises.
        unsafe { shared::free_fmu_state::<M>(F::FreeFmuState, slot.c, state) }
    }

    unsafe fn free_instance(slot: Slot) {
        // SAFETY: as the caller promises.
        unsafe { shared::free_instance::<M>(slot.c) }
    }
}
