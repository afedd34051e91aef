//! One FMU instance: the model, its FMI state, its logger, and every operation of the API as a
//! safe method. The C functions in [`crate::api`] check pointers and convert, then call these.

use std::ffi::CString;
use std::marker::PhantomData;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use model_description::{Causality, Variability};
use serde::{Deserialize, Serialize};

use crate::ffi::{Boolean, Status};
use crate::logging::Log;
use crate::per_load::PerLoad;
use crate::state::{Function, State};
use crate::{Kind, Model, StepFailure, Variable};

/// Per-FMU constants computed once per load of the library: the GUID (a hash of the generated
/// modelDescription); and a count of what uses it and the variable table, so that the library's
/// destructor frees both only when nothing does. The constants are immutable while used; the
/// count is all that instances share, and nothing they compute depends on it.
pub struct Fmu<M> {
    guid: PerLoad<Result<String, String>>,
    /// Live instances made by fmi2Instantiate, plus the calls of it in progress.
    users: AtomicUsize,
    /// Set by [`Fmu::unload`]: fmi2Instantiate refuses from then on.
    unloading: AtomicBool,
    _model: PhantomData<fn() -> M>,
}

impl<M: Model> Fmu<M> {
    /// For a `static` in the exporting crate.
    pub const fn new() -> Self {
        Fmu {
            guid: PerLoad::new(),
            users: AtomicUsize::new(0),
            unloading: AtomicBool::new(false),
            _model: PhantomData,
        }
    }

    /// The GUID of the modelDescription generated from `M`'s variable table.
    pub fn guid(&self) -> Result<&str, String> {
        self.guid
            .get_or_init(|| {
                let md = crate::description::model_description::<M>();
                Ok(md.guid)
            })
            .as_deref()
            .map_err(Clone::clone)
    }

    /// A use of the GUID and the variable table, held by an fmi2Instantiate call and then by the
    /// instance it makes; `None` once the library is being unloaded.
    pub(crate) fn enter(&'static self) -> Option<FmuUse> {
        // SeqCst on both sides (here and in `unload`): either `unload` sees this use, or this
        // sees `unloading`.
        self.users.fetch_add(1, Ordering::SeqCst);
        let user = FmuUse(&self.users);
        (!self.unloading.load(Ordering::SeqCst)).then_some(user)
    }

    /// Frees the GUID and the variable table if no instance is alive and no fmi2Instantiate is
    /// running; refuses fmi2Instantiate from then on. Called by the destructor that
    /// [`crate::export_fmu!`] registers, which runs when the library is unloaded (`dlclose`) or
    /// the process exits. At exit, live instances (a host that did not free them, or other
    /// threads still running) keep both, so nothing in use is freed.
    ///
    /// # Safety
    /// No reference to the variable table or the GUID obtained outside an instance or an
    /// fmi2Instantiate call may be used afterwards.
    pub unsafe fn unload(&self) {
        self.unloading.store(true, Ordering::SeqCst);
        if self.users.load(Ordering::SeqCst) == 0 {
            // SAFETY: nothing uses them (no instance, no fmi2Instantiate, and none can start),
            // and the caller's contract covers any other holder.
            unsafe {
                self.guid.release();
                M::variable_table().release();
            }
        }
    }

    /// Whether the GUID has been computed (and not freed since).
    pub fn is_loaded(&self) -> bool {
        self.guid.is_built()
    }
}

impl<M: Model> Default for Fmu<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// One use of an [`Fmu`]'s per-load data, given back when dropped.
pub(crate) struct FmuUse(&'static AtomicUsize);

impl Drop for FmuUse {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Why a call did not succeed: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// fmi2Error for refusals; fmi2Discard or fmi2Error for failed steps.
    pub status: Status,
    /// The reason, without the function name (the caller prefixes it).
    pub message: String,
}

impl Failure {
    /// A refused call: fmi2Error, nothing changed.
    pub fn refused(message: impl Into<String>) -> Self {
        Failure {
            status: Status::Error,
            message: message.into(),
        }
    }
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::refused(message)
    }
}

/// Result of an instance operation.
pub type Outcome<T = ()> = Result<T, Failure>;

/// A text that only libraries built with the `idle` feature contain: packaging looks for it, so
/// that an idle library is never packaged as a normal FMU, nor a normal one as idle.
pub const IDLE_MARKER: &str = "fmi2-idle-build: fmi2DoStep advances the time and computes nothing";

/// The base type a get or set function handles (Enumerations go through Integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Base {
    Real,
    Integer,
    Boolean,
}

impl Base {
    fn of<M>(kind: &Kind<M>) -> Base {
        match kind {
            Kind::Real { .. } => Base::Real,
            Kind::Integer { .. } | Kind::Enumeration { .. } => Base::Integer,
            Kind::Boolean { .. } => Base::Boolean,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Base::Real => "Real",
            Base::Integer => "Integer",
            Base::Boolean => "Boolean",
        }
    }
}

/// What an FMU state holds: everything of an instance but its host-side settings (logger,
/// name), so that restoring a state gives back exactly the simulation it was taken from.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Core<M> {
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) last_successful_time: f64,
    /// In initialization mode: inputs or parameters changed since the outputs were computed.
    pub(crate) outputs_stale: bool,
    /// In initialization mode: the last computation of the initial outputs succeeded, so
    /// fmi2ExitInitializationMode need not repeat it (nor its log messages).
    pub(crate) outputs_ready: bool,
    pub(crate) model: M,
}

impl<M: Model> Core<M> {
    /// A model as fmi2Instantiate and fmi2Reset leave it: every variable at its start value.
    pub fn fresh() -> Self {
        let mut model = M::new();
        for v in M::variables() {
            match v.kind {
                Kind::Real {
                    start: Some(s),
                    set: Some(set),
                    ..
                } => set(&mut model, v.index, s),
                Kind::Integer {
                    start: Some(s),
                    set: Some(set),
                    ..
                }
                | Kind::Enumeration {
                    start: Some(s),
                    set: Some(set),
                    ..
                } => set(&mut model, v.index, s),
                Kind::Boolean {
                    start: Some(s),
                    set: Some(set),
                    ..
                } => set(&mut model, v.index, s),
                _ => {}
            }
        }
        Core {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            outputs_stale: true,
            outputs_ready: false,
            model,
        }
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The FMI state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The FMU's time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Refuses a deserialized core that no run of this FMU can produce: non-finite times, or
    /// parameters that fmi2ExitInitializationMode would have refused in a state after it. (The
    /// checksum already refuses damaged bytes; this guards against crafted ones.)
    pub(crate) fn check_restorable(&self) -> Result<(), String> {
        if matches!(self.state, State::Fatal | State::StepInProgress) {
            return Err(format!(
                "serialized state is in state {}, which cannot be restored",
                self.state.name()
            ));
        }
        for (name, t) in [
            ("time", self.time),
            ("startTime", self.start_time),
            ("last successful time", self.last_successful_time),
        ] {
            if !t.is_finite() {
                return Err(format!("serialized state has a non-finite {name} ({t})"));
            }
        }
        if !matches!(self.state, State::Instantiated | State::InitializationMode) {
            validate(&self.model).map_err(|errors| {
                format!(
                    "serialized state has parameters this FMU refuses: {}",
                    join(&errors)
                )
            })?;
        }
        Ok(())
    }
}

/// A 64-bit FNV-1a hash, to give each model type its own tag in instance and state memory.
pub(crate) const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    h
}

/// An instance as handed to the host (`fmi2Component`).
///
/// The first field is a tag derived from the model identifier: a pointer that is not a live
/// instance of this model (a freed one, one of another FMU) is refused in most cases instead of
/// being used.
#[repr(C)]
pub struct Instance<M: Model> {
    tag: u64,
    guid: &'static str,
    pub(crate) log: Log,
    pub(crate) core: Core<M>,
    /// For an instance made by fmi2Instantiate: its use of the library's per-load data.
    fmu_use: Option<FmuUse>,
}

impl<M: Model> Instance<M> {
    pub(crate) const TAG: u64 = fnv1a(M::INFO.model_identifier.as_bytes());

    /// A new instance in state Instantiated.
    pub fn new(guid: &'static str, log: Log) -> Self {
        Instance {
            tag: Self::TAG,
            guid,
            log,
            core: Core::fresh(),
            fmu_use: None,
        }
    }

    /// As `new`, holding `fmu_use` until the instance is dropped.
    pub(crate) fn holding(guid: &'static str, log: Log, fmu_use: FmuUse) -> Self {
        Instance {
            fmu_use: Some(fmu_use),
            ..Self::new(guid, log)
        }
    }

    /// Whether the tag identifies a live instance of `M`.
    pub(crate) fn tag_is_valid(&self) -> bool {
        self.tag == Self::TAG
    }

    /// Clears the tag before the memory is released.
    pub(crate) fn invalidate(&mut self) {
        self.tag = 0;
    }

    /// The GUID this instance was created for.
    pub fn guid(&self) -> &'static str {
        self.guid
    }

    /// The instance's state and model.
    pub fn core(&self) -> &Core<M> {
        &self.core
    }

    /// The logger.
    pub fn log(&self) -> &Log {
        &self.log
    }

    /// Refuses `function` unless the state machine allows it now.
    pub fn check_state(&self, function: Function) -> Outcome {
        if function.allowed_in(self.core.state) {
            Ok(())
        } else {
            Err(Failure::refused(format!(
                "illegal call sequence in state {}",
                self.core.state.name()
            )))
        }
    }

    /// The variable with value reference `vr` in `vars` (the model's table, fetched once per
    /// call by the caller), if it has the base type `wanted`. On the path of every value of every
    /// get and set: inlined, with the messages out of line.
    #[inline]
    fn variable(vars: &'static [Variable<M>], vr: u32, wanted: Base) -> Outcome<&'static Variable<M>> {
        match vars.get(vr as usize) {
            Some(v) if Base::of(&v.kind) == wanted => Ok(v),
            found => Err(Self::no_such_variable(vars, vr, found, wanted)),
        }
    }

    #[cold]
    #[inline(never)]
    fn no_such_variable(vars: &[Variable<M>], vr: u32, found: Option<&Variable<M>>, wanted: Base) -> Failure {
        Failure::refused(match found {
            None => format!(
                "unknown value reference {vr} (this FMU has value references 0 to {})",
                vars.len().saturating_sub(1)
            ),
            Some(v) => {
                let wanted = wanted.name();
                format!(
                    "value reference {vr} is {} {}, not {} {wanted} variable",
                    article(v.type_name()),
                    v.type_name(),
                    article(wanted)
                )
            }
        })
    }

    /// Refuses writing `v` in the current state.
    fn check_writable(&self, vr: u32, v: &Variable<M>) -> Outcome {
        let where_ = || format!("{} (value reference {vr})", v.name);
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter => match (v.variability, self.core.state) {
                (Variability::Fixed, State::Instantiated | State::InitializationMode) => Ok(()),
                (Variability::Tunable, _) => Ok(()),
                _ => Err(Failure::refused(format!(
                    "fixed parameter {} can only be set before fmi2ExitInitializationMode",
                    where_()
                ))),
            },
            Causality::Output => Err(Failure::refused(format!("cannot set output {}", where_()))),
            _ => Err(Failure::refused(format!("cannot set {}", where_()))),
        }
    }

    /// In initialization mode, computes the outputs from the current parameters and inputs if
    /// they changed since the last computation.
    fn refresh_initial_outputs(&mut self) {
        if self.core.state != State::InitializationMode || !self.core.outputs_stale {
            return;
        }
        self.core.outputs_stale = false;
        let core = &mut self.core;
        let result = match validate(&core.model) {
            Ok(()) => core.model.initialize(core.start_time, &self.log),
            Err(errors) => Err(join(&errors)),
        };
        core.outputs_ready = result.is_ok();
        if let Err(e) = result {
            self.log.warning(&format!(
                "initial outputs not computed, they keep their previous values: {e}"
            ));
        }
    }

    /// Writes each value (converted by `convert`) with the setter that `check` accepts, after
    /// checking every one: a refused value leaves every variable as it was. The checks run again
    /// while writing instead of being collected, so that a call allocates nothing; they are
    /// pure table lookups and cannot fail the second time.
    fn set_values<T: Copy, U: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        convert: impl Fn(T) -> U,
        wanted: Base,
        check: impl Fn(&Variable<M>, U) -> Outcome<fn(&mut M, usize, U)>,
    ) -> Outcome {
        let vars = M::variables();
        let mut tunable = false;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = Self::variable(vars, vr, wanted)?;
            self.check_writable(vr, v)?;
            tunable |= v.causality == Causality::Parameter && v.variability == Variability::Tunable;
            check(v, convert(value))?;
        }
        let before = (tunable && self.core.state == State::StepComplete).then(|| self.core.model.clone());
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = Self::variable(vars, vr, wanted)?;
            let value = convert(value);
            check(v, value)?(&mut self.core.model, v.index, value);
        }
        if let Some(before) = before {
            if let Err(errors) = validate(&self.core.model) {
                self.core.model = before;
                return Err(Failure::refused(format!(
                    "refused, nothing changed: {}",
                    join(&errors)
                )));
            }
        }
        if matches!(self.core.state, State::Instantiated | State::InitializationMode) {
            self.core.outputs_stale = true;
        }
        Ok(())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        self.set_values(
            vrs,
            values,
            |x| x,
            Base::Real,
            |v, x| match v.kind {
                Kind::Real { set: Some(set), .. } if x.is_finite() => Ok(set),
                Kind::Real { set: Some(_), .. } => Err(Failure::refused(format!(
                    "{} = {x} is not a finite number",
                    v.name
                ))),
                _ => Err(Failure::refused(format!("cannot set {}", v.name))),
            },
        )
    }

    /// fmi2SetInteger (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        self.set_values(
            vrs,
            values,
            |x| x,
            Base::Integer,
            |v, x| match v.kind {
                Kind::Integer { set: Some(set), .. } => Ok(set),
                Kind::Enumeration {
                    declared,
                    set: Some(set),
                    ..
                } => match declared.item(x) {
                    Some(_) => Ok(set),
                    None => Err(Failure::refused(format!(
                        "{} = {x} is not an item of {} (legal: {})",
                        v.name,
                        declared.name,
                        declared
                            .items
                            .iter()
                            .map(|i| format!("{} = {}", i.1, i.0))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))),
                },
                _ => Err(Failure::refused(format!("cannot set {}", v.name))),
            },
        )
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Outcome {
        self.set_values(vrs, values, |b| b, Base::Boolean, Self::boolean_setter)
    }

    /// fmi2SetBoolean with the C values: any non-zero value is true, as in C.
    pub(crate) fn set_boolean_c(&mut self, vrs: &[u32], values: &[Boolean]) -> Outcome {
        self.set_values(vrs, values, |b| b != 0, Base::Boolean, Self::boolean_setter)
    }

    fn boolean_setter(v: &Variable<M>, _: bool) -> Outcome<fn(&mut M, usize, bool)> {
        match v.kind {
            Kind::Boolean { set: Some(set), .. } => Ok(set),
            _ => Err(Failure::refused(format!("cannot set {}", v.name))),
        }
    }

    fn get_values<T>(
        &mut self,
        vrs: &[u32],
        out: &mut [T],
        wanted: Base,
        get: impl Fn(&Variable<M>, &M) -> T,
    ) -> Outcome {
        // Check every reference before computing anything, so a refused call changes nothing.
        let vars = M::variables();
        for &vr in vrs {
            Self::variable(vars, vr, wanted)?;
        }
        self.refresh_initial_outputs();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = Self::variable(vars, vr, wanted)?;
            *slot = get(v, &self.core.model);
        }
        Ok(())
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Outcome {
        self.get_values(vrs, out, Base::Real, |v, m| match v.kind {
            Kind::Real { get, .. } => get(m, v.index),
            _ => f64::NAN,
        })
    }

    /// fmi2GetInteger (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Outcome {
        self.get_values(vrs, out, Base::Integer, |v, m| match v.kind {
            Kind::Integer { get, .. } | Kind::Enumeration { get, .. } => get(m, v.index),
            _ => 0,
        })
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Outcome {
        self.get_values(vrs, out, Base::Boolean, |v, m| match v.kind {
            Kind::Boolean { get, .. } => get(m, v.index),
            _ => false,
        })
    }

    /// fmi2GetBoolean into the C values (fmi2True = 1, fmi2False = 0).
    pub(crate) fn get_boolean_c(&mut self, vrs: &[u32], out: &mut [Boolean]) -> Outcome {
        self.get_values(vrs, out, Base::Boolean, |v, m| match v.kind {
            Kind::Boolean { get, .. } => Boolean::from(get(m, v.index)),
            _ => 0,
        })
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return Err(Failure::refused(format!(
                "startTime = {start} is not a finite number"
            )));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(Failure::refused(format!(
                    "stopTime = {stop} must be finite and >= startTime = {start}"
                )));
            }
        }
        if let Some(tol) = tolerance {
            self.log.event(&format!(
                "tolerance {tol} ignored: the model computes with fixed steps, not to a tolerance"
            ));
        }
        self.core.start_time = start;
        self.core.time = start;
        self.core.last_successful_time = start;
        self.core.stop_time = stop;
        self.core.outputs_stale = true;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.core.state = State::InitializationMode;
        self.core.outputs_stale = true;
        Ok(())
    }

    /// fmi2ExitInitializationMode: validates the parameters and computes the initial state.
    /// Invalid parameters are refused and the instance stays in initialization mode, so the
    /// host can correct them and call again.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let core = &mut self.core;
        validate(&core.model)
            .map_err(|errors| Failure::refused(format!("invalid parameters: {}", join(&errors))))?;
        if core.outputs_stale || !core.outputs_ready {
            core.model
                .initialize(core.start_time, &self.log)
                .map_err(|e| Failure::refused(format!("initialization failed: {e}")))?;
        }
        core.outputs_stale = false;
        core.outputs_ready = false;
        core.state = State::StepComplete;
        core.time = core.start_time;
        core.last_successful_time = core.start_time;
        self.log.event(&format!("initialized at t = {}", core.start_time));
        Ok(())
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        let core = &mut self.core;
        if !t.is_finite() {
            return Err(Failure::refused(format!(
                "currentCommunicationPoint = {t} is not a finite number"
            )));
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(Failure::refused(format!(
                "communicationStepSize = {h} is invalid: must be a finite number > 0"
            )));
        }
        if (t - core.time).abs() > facts::same_instant_tolerance(core.time) {
            return Err(Failure::refused(format!(
                "currentCommunicationPoint = {t} does not match the FMU's time {}",
                core.time
            )));
        }
        if let Some(stop) = core.stop_time {
            if t + h > stop + facts::same_instant_tolerance(stop) {
                return Err(Failure::refused(format!(
                    "a step to t = {} goes past stopTime = {stop}",
                    t + h
                )));
            }
        }
        #[cfg(not(feature = "idle"))]
        let stepped = core.model.do_step(t, h, &self.log);
        // The benchmarks' idle build: the same checks and time keeping, no model work.
        #[cfg(feature = "idle")]
        let stepped: Result<(), StepFailure> = {
            // Referenced so that the marker is in every idle library (see IDLE_MARKER).
            std::hint::black_box(IDLE_MARKER.as_ptr());
            Ok(())
        };
        match stepped {
            Ok(()) => {
                core.time = t + h;
                core.last_successful_time = core.time;
                Ok(())
            }
            Err(StepFailure::Discard { reached, message }) => {
                core.state = State::StepFailed;
                core.time = reached;
                core.last_successful_time = reached;
                Err(Failure {
                    status: Status::Discard,
                    message,
                })
            }
            Err(StepFailure::Error { message }) => {
                core.state = State::Error;
                Err(Failure {
                    status: Status::Error,
                    message,
                })
            }
        }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Outcome {
        self.core.state = State::Terminated;
        Ok(())
    }

    /// fmi2Reset: back to Instantiated with every variable at its start value.
    pub fn reset(&mut self) -> Outcome {
        self.core = Core::fresh();
        Ok(())
    }

    /// fmi2SetDebugLogging. Unknown category names are refused and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome {
        let mut mask = 0u32;
        for name in categories {
            let i = crate::logging::CATEGORIES
                .iter()
                .position(|c| c.0 == *name)
                .ok_or_else(|| {
                    format!(
                        "unknown log category \"{name}\" (known: {})",
                        crate::logging::CATEGORIES.map(|c| c.0).join(", ")
                    )
                })?;
            mask |= 1 << i;
        }
        // FMI 2.0.4, 2.1.5: loggingOn = false switches debug logging off; loggingOn = true
        // with categories outputs "only debug messages according to the categories argument".
        self.log.logging_on = on;
        if on {
            self.log.enabled = if categories.is_empty() {
                crate::logging::ALL_CATEGORIES
            } else {
                mask
            };
        }
        Ok(())
    }

    /// The current core, to save as an FMU state.
    pub fn save(&self) -> Core<M> {
        self.core.clone()
    }

    /// Restores a saved core.
    pub fn restore(&mut self, core: &Core<M>) {
        self.core = core.clone();
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> f64 {
        self.core.last_successful_time
    }
}

/// The table's range rules, then the model's own checks.
pub(crate) fn validate<M: Model>(model: &M) -> Result<(), Vec<crate::ParameterError>> {
    let mut checks = crate::Checks::default();
    checks.rules(M::variables(), model);
    let mut errors = checks.finish().err().unwrap_or_default();
    if let Err(more) = model.validate() {
        errors.extend(more);
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['A', 'E', 'I', 'O', 'U']) {
        "an"
    } else {
        "a"
    }
}

fn join(errors: &[crate::ParameterError]) -> String {
    errors
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

/// Copies the host's instance name (hosts may free theirs after fmi2Instantiate).
pub(crate) fn owned_name(name: &std::ffi::CStr) -> CString {
    name.to_owned()
}
