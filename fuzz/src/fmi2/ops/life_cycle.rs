//! The life-cycle operations, from fmi2Instantiate to fmi2FreeInstance.
//!
//! Also debug logging, setup, initialization, terminate and reset, and the master's first calls
//! as one operation.

use std::ffi::{c_char, c_int, CString};
use std::ptr::{null, null_mut};

use fmi2::api;
use fmi2::ffi::CallbackFunctions;
use fmi2::state::{Function, State};
use fmi2::testing::white_box::{encoded, instance, state_of, time_of};
use fmi2::{Model, Status};
use fmu_host::logger::Environment;

use super::{Checked, Effect, On};
use crate::fmi2::call_sequence::{CallSequence, Slot};
use crate::fmi2::host::{callbacks, check_messages};
use crate::fmi2::regressions;
use crate::input::{Encode, Encoder, Input};
use crate::inspect::fresh;
use crate::pools::{CATEGORIES, FMU_TYPES, NAMES, REALS, RESOURCES, START_TIMES, STOP_TIMES};

/// fmi2Instantiate's instanceName.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Name {
    Null,
    /// 3000 characters, longer than hosts let a message be.
    Long,
    Given(&'static str),
}

/// fmi2Instantiate's fmuGUID.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Guid {
    Null,
    Wrong,
    Right,
}

/// fmi2Instantiate's functions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Callbacks {
    WithLogger,
    /// The functions without a logger.
    NoLogger,
    /// NULL instead of the functions.
    Null,
}

/// fmi2Instantiate's arguments as the fuzzer chooses them, in the order they are read.
#[derive(Debug, Clone, PartialEq)]
pub struct Instantiation {
    /// The slot to fill; a call for a taken slot ends there.
    pub slot: usize,
    pub name: Name,
    pub fmu_type: c_int,
    pub guid: Guid,
    pub resources: &'static str,
    /// Whether `resources` is passed, or NULL.
    pub pass_resources: bool,
    pub callbacks: Callbacks,
    pub visible: bool,
    pub logging_on: bool,
}

impl Instantiation {
    /// The arguments after the slot.
    fn decode(slot: usize, input: &mut Input) -> Self {
        let name = match input.byte() % 8 {
            0 => Name::Null,
            1 => Name::Long,
            _ => Name::Given(input.pick(&NAMES)),
        };
        let fmu_type = input.pick(&FMU_TYPES);
        let guid = match input.byte() % 8 {
            0 => Guid::Null,
            1 => Guid::Wrong,
            _ => Guid::Right,
        };
        let resources = input.pick(&RESOURCES);
        let pass_resources = input.bool();
        let callbacks = match input.byte() % 8 {
            1 => Callbacks::NoLogger,
            2 => Callbacks::Null,
            _ => Callbacks::WithLogger,
        };
        Instantiation {
            slot,
            name,
            fmu_type,
            guid,
            resources,
            pass_resources,
            callbacks,
            visible: input.bool(),
            logging_on: input.bool(),
        }
    }
}

/// The bytes that [`CallSequence::instantiate`] reads as these arguments, the slot first.
impl Encode for Instantiation {
    fn encode(&self, e: &mut Encoder) {
        e.byte(self.slot as u8);
        match self.name {
            Name::Null => e.byte(0),
            Name::Long => e.byte(1),
            Name::Given(name) => e.byte(2).pick(&NAMES, name),
        };
        e.pick(&FMU_TYPES, self.fmu_type);
        e.byte(match self.guid {
            Guid::Null => 0,
            Guid::Wrong => 1,
            Guid::Right => 2,
        });
        e.pick(&RESOURCES, self.resources).bool(self.pass_resources);
        e.byte(match self.callbacks {
            Callbacks::WithLogger => 0,
            Callbacks::NoLogger => 1,
            Callbacks::Null => 2,
        });
        e.bool(self.visible).bool(self.logging_on);
    }
}

/// fmi2SetupExperiment's arguments as the fuzzer chooses them, in the order they are read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    pub start: f64,
    pub stop: f64,
    /// 0, 1 or 2: a Boolean other than fmi2True must count as true.
    pub stop_defined: c_int,
    pub tolerance_defined: c_int,
    pub tolerance: f64,
}

impl Setup {
    fn decode(input: &mut Input) -> Self {
        Setup {
            start: input.pick(&START_TIMES),
            stop: input.pick(&STOP_TIMES),
            stop_defined: input.byte() as c_int % 3,
            tolerance_defined: input.byte() as c_int % 2,
            tolerance: input.pick(&REALS),
        }
    }
}

impl Encode for Setup {
    fn encode(&self, e: &mut Encoder) {
        e.pick(&START_TIMES, self.start).pick(&STOP_TIMES, self.stop);
        e.byte(self.stop_defined as u8).byte(self.tolerance_defined as u8);
        e.pick(&REALS, self.tolerance);
    }
}

impl<M: Model> CallSequence<M> {
    pub(crate) fn instantiate(&mut self, input: &mut Input) {
        let k = input.byte() as usize % 2;
        if self.slots[k].is_some() {
            return;
        }
        let args = Instantiation::decode(k, input);
        let name = match args.name {
            Name::Null => None,
            Name::Long => Some("n".repeat(3000)),
            Name::Given(name) => Some(name.to_string()),
        };
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap_or_default();
        let guid = match args.guid {
            Guid::Null => null(),
            Guid::Wrong => wrong.as_ptr(),
            Guid::Right => self.guid.as_ptr(),
        };
        let resources = CString::new(args.resources).unwrap_or_default();
        let resources = if args.pass_resources {
            resources.as_ptr()
        } else {
            null()
        };
        let env = Environment::new(name.as_deref().unwrap_or(""), false, None);
        let with_logger = args.callbacks != Callbacks::NoLogger;
        let callbacks = callbacks(&env, with_logger);
        let functions: *const CallbackFunctions = if args.callbacks == Callbacks::Null {
            null()
        } else {
            &callbacks
        };
        let c_name = name
            .as_ref()
            .map(|n| CString::new(n.as_str()).unwrap_or_default());
        let name_ptr = c_name.as_ref().map_or(null(), |n| n.as_ptr());
        // SAFETY: valid or NULL pointers.
        let c = unsafe {
            // Not `fmi2::testing::instantiate_raw`: `visible` is fuzzed too.
            api::instantiate::<M>(
                self.fmu,
                name_ptr,
                args.fmu_type,
                guid,
                resources,
                functions,
                args.visible as c_int,
                args.logging_on as c_int,
            )
        };
        // Hosts may free their strings after fmi2Instantiate: the instance must not need them.
        drop(c_name);
        let should = !functions.is_null()
            && name.as_ref().is_some_and(|n| !n.is_empty())
            && (args.fmu_type == 1 || (args.fmu_type == 0 && self.model_exchange))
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
        // SAFETY: a live instance of `M`, no call running.
        unsafe {
            assert_eq!(state_of::<M>(c), State::Instantiated);
            assert!(encoded::<M>(c) == fresh::<M>(c), "a new instance is not fresh");
        }
        self.slots[k] = Some(Slot {
            c,
            env,
            logger: with_logger,
        });
    }

    pub(crate) fn free_instance(&mut self, which: Option<usize>) {
        if let Some(slot) = which.and_then(|k| self.slots[k].take()) {
            // SAFETY: a live instance, freed once.
            unsafe { api::free_instance::<M>(slot.c) };
        } else {
            // SAFETY: NULL is ignored.
            unsafe { api::free_instance::<M>(null_mut()) };
        }
    }

    /// What a master does first, as calls of this interpreter, so every one is checked as usual.
    pub(crate) fn master_start(&mut self, which: Option<usize>) {
        let program = if self.me_target {
            crate::fmi2::me_call_sequence::master_start(which)
        } else {
            regressions::master_start(which)
        };
        for call in program {
            self.call(&mut Input::new(&call));
        }
    }

    pub(crate) unsafe fn set_debug_logging(input: &mut Input, on: &On) -> Checked {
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
        let status = api::set_debug_logging::<M>(
            Function::SetDebugLogging,
            on.c,
            input.byte() as c_int % 3,
            ptrs.len(),
            array,
        );
        Checked::new(Function::SetDebugLogging, status, Effect::None)
    }

    pub(crate) unsafe fn setup_experiment(input: &mut Input, on: &On) -> Checked {
        let a = Setup::decode(input);
        let status = api::setup_experiment::<M>(
            on.c,
            a.tolerance_defined,
            a.tolerance,
            a.start,
            a.stop_defined,
            a.stop,
        );
        if status == Status::Ok {
            assert_eq!(time_of::<M>(on.c).to_bits(), a.start.to_bits());
        }
        Checked::new(Function::SetupExperiment, status, Effect::OnSuccess)
    }

    pub(crate) unsafe fn enter_initialization_mode(on: &On) -> Checked {
        let status = api::enter_initialization_mode::<M>(on.c);
        if status == Status::Ok {
            assert_eq!(state_of::<M>(on.c), State::InitializationMode);
        }
        Checked::new(Function::EnterInitializationMode, status, Effect::OnSuccess)
    }

    pub(crate) unsafe fn exit_initialization_mode(on: &On) -> Checked {
        let status = api::exit_initialization_mode::<M>(Function::ExitInitializationMode, on.c);
        if on.live() && Function::ExitInitializationMode.allowed_in(on.state_before()) {
            // Refused parameters leave the instance in initialization mode; a Model Exchange
            // instance goes on in Event Mode.
            let model_exchange = instance::<M>(on.c).interface() == fmu_core::Interface::ModelExchange;
            let want = if status == Status::Ok && model_exchange {
                State::EventMode
            } else if status == Status::Ok {
                State::StepComplete
            } else {
                State::InitializationMode
            };
            assert_eq!(
                state_of::<M>(on.c),
                want,
                "after fmi2ExitInitializationMode: {status:?}"
            );
        }
        Checked::new(Function::ExitInitializationMode, status, Effect::Any)
    }

    pub(crate) unsafe fn terminate(on: &On) -> Checked {
        let status = api::terminate::<M>(Function::Terminate, on.c);
        if status == Status::Ok {
            assert_eq!(state_of::<M>(on.c), State::Terminated);
        }
        Checked::new(Function::Terminate, status, Effect::OnSuccess)
    }

    pub(crate) unsafe fn reset(on: &On) -> Checked {
        let status = api::reset::<M>(Function::Reset, on.c);
        if status == Status::Ok {
            assert!(
                encoded::<M>(on.c) == fresh::<M>(on.c),
                "fmi2Reset does not give a fresh instance"
            );
        }
        Checked::new(Function::Reset, status, Effect::OnSuccess)
    }
}
