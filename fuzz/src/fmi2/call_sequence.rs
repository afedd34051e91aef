//! The call-sequence target's driver: fuzzed calls, and the promises checked after each.
//!
//! A run makes up to two instances sharing a pool of FMU states; every call is checked against
//! what the layer promises for every call (the operations check what is particular to them).

use std::ffi::{c_int, CString};
use std::ptr::{null, null_mut};

use fmi2::ffi::{Component, FmuState};
use fmi2::state::Function;
use fmi2::testing::instantiate_raw;
use fmi2::testing::white_box::{encoded, state_of};
use fmi2::{Fmu, Model, Status};
use fmu_host::logger::Environment;

use crate::fmi2::host::{callbacks, check_messages};
use crate::fmi2::op::{slot_of, Op};
use crate::fmi2::ops::{Checked, Effect, On};
use crate::fmi2::{me_call_sequence, regressions};
use crate::input::Input;
use crate::release::Release;

/// A live instance and its logger environment.
pub(crate) struct Slot {
    pub(crate) c: Component,
    pub(crate) env: Box<Environment>,
    pub(crate) logger: bool,
}

/// One fuzzed run of calls on up to two instances of `M` sharing a pool of FMU states.
pub struct CallSequence<M: Model> {
    /// `M`'s library in this process.
    pub(crate) fmu: &'static Fmu<M>,
    /// `M`'s GUID, the one [`crate::fmi2::ops::Guid::Right`] passes.
    pub(crate) guid: CString,
    pub(crate) slots: [Option<Slot>; 2],
    pub(crate) states: [FmuState; 4],
    /// What each state holds, serialized, as the layer must give it back.
    pub(crate) expected: [Option<Vec<u8>>; 4],
    /// Serialized states seen, for fmi2DeSerializeFMUstate.
    pub(crate) serialized: Vec<Vec<u8>>,
    /// Whether `M`'s modelDescription declares Model Exchange: then fmi2Instantiate makes ME
    /// instances too.
    pub(crate) model_exchange: bool,
    /// The Model Exchange target: its operation codes, its first instance and master start
    /// ([`crate::fmi2::me_call_sequence`]).
    pub(crate) me_target: bool,
}

impl<M: Model> CallSequence<M> {
    fn new(me_target: bool) -> Self {
        CallSequence {
            me_target,
            fmu: fmi2::testing::fmu::<M>(),
            guid: fmi2::testing::guid::<M>(),
            slots: [None, None],
            states: [null_mut(); 4],
            expected: [None, None, None, None],
            serialized: Vec::new(),
            model_exchange: fmi2::description::model_description_xml::<M>()
                .is_ok_and(|xml| xml.contains("<ModelExchange")),
        }
    }

    /// Runs calls until the input is used up, then frees everything. The first instance exists
    /// from the start, so that the fuzzer spends its bytes on what follows.
    pub fn run(data: &[u8]) {
        Self::run_as(data, false)
    }

    /// As [`CallSequence::run`], for the Co-Simulation target or (`me_target`) the Model
    /// Exchange one, whose first instance is made for Model Exchange and whose warm start is
    /// an ME master's.
    pub(crate) fn run_as(data: &[u8], me_target: bool) {
        let mut s = Self::new(me_target);
        let mut input = Input::new(data);
        // The first byte: loggingOn of the first instance, and whether the warm start follows.
        let start = input.byte();
        let first = if me_target {
            me_call_sequence::first_instance(start & 1 != 0)
        } else {
            regressions::first_instance(start & 1 != 0)
        };
        s.instantiate(&mut Input::new(&first));
        assert!(s.slots[0].is_some(), "the first instance");
        if start & 2 != 0 {
            let warm = if me_target {
                me_call_sequence::master_start(Some(0))
            } else {
                regressions::warm_start()
            };
            for call in warm {
                s.call(&mut Input::new(&call));
            }
        }
        let mut calls = 0;
        while !input.is_empty() && calls < 200 {
            s.call(&mut input);
            calls += 1;
        }
        s.release();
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

    /// Performs one call chosen by the input and checks the layer's promises about it.
    pub(crate) fn call(&mut self, input: &mut Input) {
        let op = if self.me_target {
            me_call_sequence::decode(input.byte())
        } else {
            Op::decode(input.byte())
        };
        let which = slot_of(input.byte());
        // The harness's own moves check what they do themselves; the rest are checked below.
        // `None`: the status family.
        let function = match op {
            Op::Instantiate => return self.instantiate(input),
            Op::Call(Function::FreeInstance) => return self.free_instance(which),
            Op::MasterStart => return self.master_start(which),
            Op::StateAsInstance => return self.state_as_instance(input),
            Op::Call(function) => Some(function),
            Op::Status => None,
        };
        let c = self.component(which);
        let other = self.component(Some(1 - which.unwrap_or(1)));
        let other = if other == c { null_mut() } else { other };
        // SAFETY (the white-box reads here and in `check`): `c` and `other` are NULL (not read)
        // or live instances of `M`, and no call runs during a read.
        let on = On {
            c,
            before: (!c.is_null()).then(|| unsafe { (state_of::<M>(c), encoded::<M>(c)) }),
        };
        let other_before = (!other.is_null()).then(|| unsafe { encoded::<M>(other) });
        let seq = self.slot(c).map_or(0, |s| s.env.count());
        // SAFETY: `c` is NULL or a live instance of `M`; every operation passes pointers that
        // are NULL or point to live memory of the size the standard asks for.
        let checked = unsafe {
            match function {
                Some(function) => self.perform(function, input, &on),
                None => Self::status(input, &on),
            }
        };
        self.check(on, other, other_before, seq, checked);
    }

    /// Calls `function` with arguments from the input.
    ///
    /// # Safety
    /// `on.c` is NULL or a live instance of `M`.
    unsafe fn perform(&mut self, function: Function, input: &mut Input, on: &On) -> Checked {
        match function {
            Function::SetDebugLogging => Self::set_debug_logging(input, on),
            Function::SetupExperiment => Self::setup_experiment(input, on),
            Function::EnterInitializationMode => Self::enter_initialization_mode(on),
            Function::ExitInitializationMode => Self::exit_initialization_mode(on),
            Function::Terminate => Self::terminate(on),
            Function::Reset => Self::reset(on),
            Function::GetReal => Self::get_real(input, on),
            Function::GetInteger => Self::get_integer(input, on),
            Function::GetBoolean => Self::get_boolean(input, on),
            Function::GetString => Self::get_string(input, on),
            Function::SetReal => Self::set_real(input, on),
            Function::SetInteger => Self::set_integer(input, on),
            Function::SetBoolean => Self::set_boolean(input, on),
            Function::SetString => Self::set_string(input, on),
            Function::GetFmuState => self.get_fmu_state(input, on),
            Function::SetFmuState => self.set_fmu_state(input, on),
            Function::FreeFmuState => self.free_fmu_state(input, on),
            Function::SerializedFmuStateSize => self.serialized_fmu_state_size(input, on),
            Function::SerializeFmuState => self.serialize_fmu_state(input, on),
            Function::DeSerializeFmuState => self.deserialize_fmu_state(input, on),
            Function::GetDirectionalDerivative if self.me_target => Self::directional_derivative(input, on),
            Function::GetDirectionalDerivative
            | Function::SetRealInputDerivatives
            | Function::GetRealOutputDerivatives => Self::derivative(function, on),
            Function::DoStep => Self::do_step(input, on),
            Function::CancelStep => Self::cancel_step(on),
            Function::FreeInstance
            | Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => {
                unreachable!("{} is not an Op::Call of its own", function.name())
            }
            Function::EnterEventMode
            | Function::NewDiscreteStates
            | Function::EnterContinuousTimeMode
            | Function::CompletedIntegratorStep
            | Function::SetTime
            | Function::SetContinuousStates
            | Function::GetDerivatives
            | Function::GetEventIndicators
            | Function::GetContinuousStates
            | Function::GetNominalsOfContinuousStates => Self::model_exchange(function, input, on),
        }
    }

    /// The promises every call keeps.
    fn check(&self, on: On, other: Component, other_before: Option<Vec<u8>>, seq: u64, checked: Checked) {
        let Checked {
            function,
            status,
            effect,
        } = checked;
        let On { c, before } = on;
        if trace() {
            let state = |c: Component| (!c.is_null()).then(|| unsafe { state_of::<M>(c) }.name());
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
                unsafe { encoded::<M>(other) } == b,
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
        let unchanged = unsafe { encoded::<M>(c) } == bytes;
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
}

impl<M: Model> Release for CallSequence<M> {
    type Slot = Slot;

    fn parts(&mut self) -> (&mut [Option<Slot>; 2], &mut [FmuState; 4]) {
        (&mut self.slots, &mut self.states)
    }

    fn fresh(&mut self) {
        let env = Environment::new("cleanup", false, None);
        let cb = callbacks(&env, true);
        // SAFETY: valid arguments.
        let c =
            unsafe { instantiate_raw::<M>(c"cleanup".as_ptr(), 1, self.guid.as_ptr(), null(), &cb, false) };
        assert!(!c.is_null());
        self.slots[0] = Some(Slot { c, env, logger: true });
    }

    unsafe fn free_state(slot: &Slot, state: &mut FmuState) -> Status {
        // SAFETY: as the caller promises.
        unsafe { fmi2::api::free_fmu_state::<M>(Function::FreeFmuState, slot.c, state) }
    }

    unsafe fn free_instance(slot: Slot) {
        // SAFETY: as the caller promises.
        unsafe { fmi2::api::free_instance::<M>(slot.c) }
    }
}

/// `FUZZ_TRACE=1` prints every call (to replay a crash: `FUZZ_TRACE=1 cargo fuzz run TARGET FILE`).
fn trace() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("FUZZ_TRACE").is_some())
}
