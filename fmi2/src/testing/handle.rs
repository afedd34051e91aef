//! [`Inst`]: one instance made through the C functions, with its host log; freed on drop.

use std::ffi::{c_int, CString};
use std::marker::PhantomData;
use std::ptr::null;

use fmu_core::testing::{white_box, Recorded, Records};

use super::{guid, instantiate_raw, HostLog};
use crate::api;
use crate::ffi::{Boolean, Component, FmiString, CO_SIMULATION, FALSE, MODEL_EXCHANGE, TRUE};
use crate::state::State;
use crate::{Model, Status};

/// The instanceName of the instances [`Inst`] makes.
pub const INSTANCE_NAME: &str = "toy1";

/// One instance and its host log. Every call goes through `crate::api`, the functions behind
/// the C symbols; the white-box reads look at the instance itself.
pub struct Inst<M: Model> {
    c: Component,
    host: Box<HostLog>,
    _model: PhantomData<M>,
}

impl<M: Model> Inst<M> {
    /// An instance with logging on, its instantiation messages dropped.
    // Not `Default`: each call instantiates.
    #[allow(clippy::new_without_default)]
    pub fn new() -> Self {
        Self::with_logging(true)
    }

    pub fn with_logging(on: bool) -> Self {
        Self::of_type(CO_SIMULATION, on)
    }

    /// An instance made for Model Exchange, with logging on, its instantiation messages dropped.
    pub fn model_exchange() -> Self {
        Self::of_type(MODEL_EXCHANGE, true)
    }

    fn of_type(fmu_type: c_int, on: bool) -> Self {
        let host = HostLog::new();
        let name = CString::new(INSTANCE_NAME).unwrap();
        let guid = guid::<M>();
        let cb = host.callbacks();
        // SAFETY: valid strings and callbacks; the host log lives as long as the instance.
        let c = unsafe { instantiate_raw::<M>(name.as_ptr(), fmu_type, guid.as_ptr(), null(), &cb, on) };
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", host.records());
        host.take();
        Inst {
            c,
            host,
            _model: PhantomData,
        }
    }

    /// An instance that fmi2Instantiate returned with this host.
    ///
    /// # Safety
    /// `c` was returned by `api::instantiate::<M>` and is not freed elsewhere; the callbacks
    /// it was made with log into `host` or nowhere.
    pub unsafe fn adopt(c: Component, host: Box<HostLog>) -> Self {
        assert!(!c.is_null());
        Inst {
            c,
            host,
            _model: PhantomData,
        }
    }

    /// The component, for calls of `crate::api` the handle does not wrap.
    pub fn c(&self) -> Component {
        self.c
    }

    // --- white box -------------------------------------------------------------------------

    /// The FMI state, read from the instance itself.
    pub fn state(&self) -> State {
        // SAFETY: the handle owns a live component; no call runs during the read.
        unsafe { white_box::state_of::<M>(self.c) }
    }

    pub fn time(&self) -> f64 {
        // SAFETY: as in `state`.
        unsafe { white_box::time_of::<M>(self.c) }
    }

    /// Everything the instance holds, read from the instance itself: its core in the
    /// serialized-state format, then which log categories are enabled.
    pub fn peek(&self) -> Vec<u8> {
        // SAFETY: as in `state`.
        unsafe { white_box::peek::<M>(self.c) }
    }

    /// The instance as the host sees it: fmi2GetFMUstate + fmi2SerializeFMUstate (where those
    /// are allowed), and the white-box view. The log is left as it was.
    pub fn fingerprint(&self) -> (Option<Vec<u8>>, Vec<u8>) {
        let before = self.records();
        let api = (!matches!(self.state(), State::Fatal)).then(|| self.snapshot());
        assert_eq!(self.records(), before, "taking a snapshot logged something");
        (api, self.peek())
    }

    // --- life cycle ------------------------------------------------------------------------
    // SAFETY (every call below): the handle owns a live component, and every pointer passed
    // points to a live value or array of the length passed with it.

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        unsafe {
            api::setup_experiment::<M>(
                self.c,
                FALSE,
                0.0,
                start,
                Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter(&self) -> Status {
        unsafe { api::enter_initialization_mode::<M>(self.c) }
    }

    pub fn exit(&self) -> Status {
        unsafe { api::exit_initialization_mode::<M>(crate::state::Function::ExitInitializationMode, self.c) }
    }

    /// Setup at `start`, enter and exit initialization mode, each asserted fmi2OK.
    pub fn init(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), Status::Ok, "{:?}", self.records());
        assert_eq!(self.enter(), Status::Ok, "{:?}", self.records());
        assert_eq!(self.exit(), Status::Ok, "{:?}", self.records());
    }

    pub fn step(&self, t: f64, h: f64) -> Status {
        unsafe { api::do_step::<M>(self.c, t, h, TRUE) }
    }

    pub fn terminate(&self) -> Status {
        unsafe { api::terminate::<M>(crate::state::Function::Terminate, self.c) }
    }

    pub fn reset(&self) -> Status {
        unsafe { api::reset::<M>(crate::state::Function::Reset, self.c) }
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ptrs: Vec<FmiString> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe {
            api::set_debug_logging::<M>(
                crate::state::Function::SetDebugLogging,
                self.c,
                Boolean::from(on),
                ptrs.len(),
                if ptrs.is_empty() { null() } else { ptrs.as_ptr() },
            )
        }
    }

    pub fn real_status(&self, kind: c_int) -> (Status, f64) {
        let mut v = f64::NAN;
        let s = unsafe { api::get_real_status::<M>(self.c, kind, &mut v) };
        (s, v)
    }

    pub fn boolean_status(&self, kind: c_int) -> (Status, Boolean) {
        let mut v = -7;
        let s = unsafe { api::get_boolean_status::<M>(self.c, kind, &mut v) };
        (s, v)
    }
}

impl<M: Model> Recorded for Inst<M> {
    fn log(&self) -> &Records {
        &self.host.records
    }
}

impl<M: Model> Drop for Inst<M> {
    fn drop(&mut self) {
        // SAFETY: the handle owns the component, and it is not used again.
        unsafe { api::free_instance::<M>(self.c) }
    }
}
