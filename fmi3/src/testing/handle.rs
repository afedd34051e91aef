//! [`Inst`]: one FMI 3.0 instance made through the functions of [`crate::api`], with its host
//! log; freed on drop.

use std::ffi::{c_void, CString};
use std::marker::PhantomData;
use std::ptr::{null, null_mut};

use fmu_core::api as shared;
use fmu_core::call::State as Core;
use fmu_core::testing::{white_box, Recorded, Records};
use fmu_core::{Model, Status};

use super::{instantiate_raw, logger, token, HostLog, Instantiation};
use crate::api;
use crate::ffi::{Boolean, FmuState, FALSE, TRUE};
use crate::state::{Function as F, State};

/// The instanceName of the instances [`Inst`] makes.
pub const INSTANCE_NAME: &str = "inst3";

/// What fmi3DoStep wrote into its out-arguments (`None`: left as the marker it was given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOut {
    pub event_handling_needed: Option<bool>,
    pub terminate_simulation: Option<bool>,
    pub early_return: Option<bool>,
    pub last_successful_time: Option<f64>,
}

/// One instance and its host log. Every call goes through `crate::api` (the functions behind
/// the C symbols) or `fmu_core::api` with this layer's table, as [`crate::export_fmu!`] calls them;
/// the white-box reads look at the instance itself.
pub struct Inst<M: Model> {
    c: *mut c_void,
    host: Box<HostLog>,
    _model: PhantomData<M>,
}

// SAFETY (every call below): the handle owns a live instance, and every pointer passed points
// to a live value or array of the length passed with it; FMU states passed are NULL or were
// made by the layer (of this FMU or another), which is what the layer checks for.
#[allow(clippy::not_unsafe_ptr_arg_deref, clippy::new_without_default)]
impl<M: Model> Inst<M> {
    /// An instance with logging on, its instantiation messages dropped.
    pub fn new() -> Self {
        Self::with_logging(true)
    }

    pub fn with_logging(on: bool) -> Self {
        let host = HostLog::new(INSTANCE_NAME);
        let name = CString::new(INSTANCE_NAME).unwrap();
        let token = token::<M>();
        let mut a = Instantiation::valid(&name, &token, host.env(), logger());
        a.logging_on = on;
        let c = unsafe { instantiate_raw::<M>(&a) };
        assert!(
            !c.is_null(),
            "fmi3InstantiateCoSimulation failed: {:?}",
            host.records()
        );
        host.take();
        Inst {
            c,
            host,
            _model: PhantomData,
        }
    }

    /// An instance made by fmi3InstantiateModelExchange, with logging on, its instantiation
    /// messages dropped.
    pub fn model_exchange() -> Self {
        let host = HostLog::new(INSTANCE_NAME);
        let name = CString::new(INSTANCE_NAME).unwrap();
        let token = token::<M>();
        let c = unsafe {
            api::instantiate_model_exchange::<M>(
                super::fmu::<M>(),
                api::ModelExchangeArguments {
                    instance_name: name.as_ptr(),
                    token: token.as_ptr(),
                    resource_path: null(),
                    logging_on: TRUE,
                    environment: host.env(),
                    log_message: logger(),
                },
            )
        };
        assert!(
            !c.is_null(),
            "fmi3InstantiateModelExchange failed: {:?}",
            host.records()
        );
        host.take();
        Inst {
            c,
            host,
            _model: PhantomData,
        }
    }

    /// The instance pointer, for calls the handle does not wrap.
    pub fn c(&self) -> *mut c_void {
        self.c
    }

    // --- white box -------------------------------------------------------------------------

    /// The shared core's stage, read from the instance itself.
    pub fn core_state(&self) -> Core {
        unsafe { white_box::state_of::<M>(self.c) }
    }

    /// The FMI 3.0 state.
    pub fn state(&self) -> State {
        State::of(self.core_state())
    }

    pub fn time(&self) -> f64 {
        unsafe { white_box::time_of::<M>(self.c) }
    }

    /// Everything the instance holds (core and enabled log categories).
    pub fn peek(&self) -> Vec<u8> {
        unsafe { white_box::peek::<M>(self.c) }
    }

    /// The instance as the host sees it (fmi3GetFMUState + fmi3SerializeFMUState, where
    /// allowed) and the white-box view. The log is left as it was.
    pub fn fingerprint(&self) -> (Option<Vec<u8>>, Vec<u8>) {
        let before = self.records();
        let api = (self.state() != State::Fatal).then(|| self.snapshot());
        assert_eq!(self.records(), before, "taking a snapshot logged something");
        (api, self.peek())
    }

    // --- life cycle ------------------------------------------------------------------------

    pub fn enter(&self, start: f64, stop: Option<f64>) -> Status {
        unsafe {
            api::enter_initialization_mode::<M>(
                self.c,
                FALSE,
                0.0,
                start,
                Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn exit(&self) -> Status {
        unsafe { shared::exit_initialization_mode::<M>(F::ExitInitializationMode, self.c) }
    }

    /// Enter and exit Initialization Mode at `start`, each asserted fmi3OK.
    pub fn init(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.enter(start, stop), Status::Ok, "{:?}", self.records());
        assert_eq!(self.exit(), Status::Ok, "{:?}", self.records());
    }

    /// fmi3DoStep, with what it wrote.
    pub fn do_step(&self, t: f64, h: f64) -> (Status, StepOut) {
        let (mut event, mut terminate, mut early, mut reached) = (7u8, 7u8, 7u8, f64::NAN);
        let s = unsafe {
            api::do_step::<M>(
                self.c,
                t,
                h,
                TRUE,
                &mut event,
                &mut terminate,
                &mut early,
                &mut reached,
            )
        };
        let flag = |b: u8| (b != 7).then_some(b != 0);
        let out = StepOut {
            event_handling_needed: flag(event),
            terminate_simulation: flag(terminate),
            early_return: flag(early),
            last_successful_time: (!reached.is_nan()).then_some(reached),
        };
        (s, out)
    }

    pub fn step(&self, t: f64, h: f64) -> Status {
        self.do_step(t, h).0
    }

    pub fn terminate(&self) -> Status {
        unsafe { shared::terminate::<M>(F::Terminate, self.c) }
    }

    pub fn reset(&self) -> Status {
        unsafe { shared::reset::<M>(F::Reset, self.c) }
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ptrs: Vec<*const std::ffi::c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let p = if ptrs.is_empty() { null() } else { ptrs.as_ptr() };
        unsafe { shared::set_debug_logging::<M>(F::SetDebugLogging, self.c, on, ptrs.len(), p) }
    }

    // --- values ----------------------------------------------------------------------------

    pub fn get_f64(&self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe { api::get_float64::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> Status {
        unsafe { api::set_float64::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }

    pub fn get_i32(&self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut v = vec![i32::MIN; vrs.len()];
        let s = unsafe { api::get_int32::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    pub fn set_i32(&self, vrs: &[u32], values: &[i32]) -> Status {
        unsafe { api::set_int32::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }

    pub fn get_i64(&self, vrs: &[u32]) -> (Status, Vec<i64>) {
        let mut v = vec![i64::MIN; vrs.len()];
        let s = unsafe { api::get_int64::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    pub fn set_i64(&self, vrs: &[u32], values: &[i64]) -> Status {
        unsafe { api::set_int64::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }

    /// fmi3GetBoolean; a value the layer did not write reads as `None`.
    pub fn get_bool(&self, vrs: &[u32]) -> (Status, Vec<Option<bool>>) {
        let mut v = vec![7u8; vrs.len()];
        let s = unsafe { api::get_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v.into_iter().map(|b| (b != 7).then_some(b != 0)).collect())
    }

    pub fn set_bool(&self, vrs: &[u32], values: &[bool]) -> Status {
        let v: Vec<u8> = values.iter().map(|&b| u8::from(b)).collect();
        unsafe { api::set_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }

    // --- FMU state -------------------------------------------------------------------------

    pub fn get_state(&self, s: &mut FmuState) -> Status {
        unsafe { shared::get_fmu_state::<M>(F::GetFmuState, self.c, s) }
    }

    pub fn set_state(&self, s: FmuState) -> Status {
        unsafe { shared::set_fmu_state::<M>(F::SetFmuState, self.c, s) }
    }

    pub fn free_state(&self, s: &mut FmuState) -> Status {
        unsafe { shared::free_fmu_state::<M>(F::FreeFmuState, self.c, s) }
    }

    pub fn state_size(&self, s: FmuState) -> (Status, usize) {
        let mut size = usize::MAX;
        let st = unsafe {
            shared::serialized_fmu_state_size::<M>(F::SerializedFmuStateSize, self.c, s, &mut size)
        };
        (st, size)
    }

    /// fmi3SerializedFMUStateSize + fmi3SerializeFMUState, both asserted fmi3OK.
    pub fn serialize(&self, s: FmuState) -> Vec<u8> {
        let (st, size) = self.state_size(s);
        assert_eq!(st, Status::Ok, "{:?}", self.records());
        let mut bytes = vec![0u8; size];
        let st = unsafe {
            shared::serialize_fmu_state::<M>(F::SerializeFmuState, self.c, s, bytes.as_mut_ptr().cast(), size)
        };
        assert_eq!(st, Status::Ok, "{:?}", self.records());
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8], s: &mut FmuState) -> Status {
        unsafe {
            shared::deserialize_fmu_state::<M>(
                F::DeserializeFmuState,
                self.c,
                bytes.as_ptr().cast(),
                bytes.len(),
                s,
            )
        }
    }

    /// The instance's serialized FMU state, taken through the API (a temporary FMU state).
    pub fn snapshot(&self) -> Vec<u8> {
        let mut s = null_mut();
        assert_eq!(self.get_state(&mut s), Status::Ok, "{:?}", self.records());
        let bytes = self.serialize(s);
        assert_eq!(self.free_state(&mut s), Status::Ok);
        assert!(s.is_null());
        bytes
    }
}

impl<M: Model> Recorded for Inst<M> {
    fn log(&self) -> &Records {
        &self.host.records
    }
}

impl<M: Model> Drop for Inst<M> {
    fn drop(&mut self) {
        unsafe { shared::free_instance::<M>(self.c) }
    }
}
