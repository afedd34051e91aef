//! The FMI 2.0 Co-Simulation functions, generic over the model. [`crate::export_fmu!`] exports
//! them under their C names.
//!
//! Each function checks its pointers, then runs inside [`guard`], which looks up the instance,
//! applies the state-machine table, catches any panic (logged, fmi2Fatal: no panic crosses the C
//! boundary) and logs every failure with the function's name.
//!
//! # Safety
//! Every function takes the pointers that FMI 2.0 specifies for it. NULL pointers are refused
//! with fmi2Error; non-NULL pointers must point to memory of the size the standard says (for
//! arrays: `nvr` elements), and `c` must be NULL or a value returned by [`instantiate`] and not
//! yet freed: the instance tag catches most violations of that rule, not all.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use libc::{c_int, size_t};

use crate::ffi::{
    Boolean, CallbackFunctions, Component, FmiString, FmuState, Status, ValueReference, CO_SIMULATION,
    LAST_SUCCESSFUL_TIME, MODEL_EXCHANGE, TERMINATED,
};
use crate::instance::{owned_name, Core, Failure, Fmu, Instance, Outcome};
use crate::logging::{Category, Log};
use crate::snapshot;
use crate::state::{Function, State};
use crate::Model;

/// The text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// The instance behind `c`, if it is a live instance of `M`.
unsafe fn instance<'a, M: Model>(c: Component) -> Option<&'a mut Instance<M>> {
    let p = c as *mut Instance<M>;
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: per the module's contract, a non-NULL `c` came from `instantiate`.
    let inst = unsafe { &mut *p };
    inst.tag_is_valid().then_some(inst)
}

/// Runs `body` for the instance `c` if `function` is allowed in its state. Failures are logged
/// as "<function>: <reason>"; a panic is caught, logged and turns the instance Fatal.
unsafe fn guard<M: Model>(
    c: Component,
    function: Function,
    body: impl FnOnce(&mut Instance<M>) -> Outcome<Status>,
) -> Status {
    // SAFETY: forwarded contract.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        // Nothing to log to: without an instance there is no logger.
        return Status::Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.check_state(function)?;
        body(inst)
    }));
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(Failure { status, message })) => {
            inst.log.message(
                status,
                Category::for_status(status),
                &format!("{}: {message}", function.name()),
            );
            status
        }
        Err(payload) => {
            inst.core.state = State::Fatal;
            inst.log.message(
                Status::Fatal,
                Category::Fatal,
                &format!(
                    "{}: internal error ({}); the instance is unusable, only fmi2FreeInstance is allowed",
                    function.name(),
                    panic_message(payload.as_ref())
                ),
            );
            Status::Fatal
        }
    }
}

fn ok(r: Outcome) -> Outcome<Status> {
    r.map(|()| Status::Ok)
}

/// A slice from a C array of `n` elements; NULL is refused unless `n` is 0.
unsafe fn slice<'a, T>(p: *const T, n: size_t, what: &str) -> Outcome<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::refused(format!("{what} is NULL but its length is {n}")));
    }
    if !p.is_aligned() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::refused(format!(
            "{what} is not a valid array of {n} elements"
        )));
    }
    // SAFETY: the caller passes an array of n elements (module contract), checked non-NULL.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice`], for an array the function writes.
unsafe fn slice_mut<'a, T>(p: *mut T, n: size_t, what: &str) -> Outcome<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure::refused(format!("{what} is NULL but its length is {n}")));
    }
    if !p.is_aligned() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::refused(format!(
            "{what} is not a valid array of {n} elements"
        )));
    }
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A `*mut T` out-parameter, refused when NULL.
unsafe fn out<'a, T>(p: *mut T, what: &str) -> Outcome<&'a mut T> {
    if p.is_null() || !p.is_aligned() {
        return Err(Failure::refused(format!("{what} is NULL")));
    }
    // SAFETY: module contract.
    Ok(unsafe { &mut *p })
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

#[allow(clippy::too_many_arguments)]
/// `fmi2Instantiate`. Any problem is logged through the host's logger, then NULL is returned.
pub unsafe fn instantiate<M: Model>(
    fmu: &'static Fmu<M>,
    instance_name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    if functions.is_null() || !functions.is_aligned() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL and, per the standard, a valid fmi2CallbackFunctions.
    let callbacks = unsafe { *functions };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let name = if instance_name.is_null() {
            None
        } else {
            // SAFETY: a NUL-terminated string per the standard.
            Some(owned_name(unsafe { CStr::from_ptr(instance_name) }))
        };
        let log = Log::new(
            callbacks.logger,
            callbacks.component_environment,
            name.clone().unwrap_or_default(),
            logging_on != 0,
        );
        let fail = |message: String| {
            log.message(
                Status::Error,
                Category::Error,
                &format!("fmi2Instantiate: {message}"),
            );
            std::ptr::null_mut()
        };
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            return fail("instanceName is NULL or empty".into());
        };
        let _ = name;
        if fmu_type != CO_SIMULATION {
            let requested = if fmu_type == MODEL_EXCHANGE {
                "fmi2ModelExchange"
            } else {
                "an unknown fmuType"
            };
            return fail(format!(
                "{} supports fmi2CoSimulation only; {requested} ({fmu_type}) was requested",
                M::INFO.model_identifier
            ));
        }
        // Held by the instance until it is freed: the library's destructor leaves the GUID and
        // the variable table alone while it is held.
        let Some(fmu_use) = fmu.enter() else {
            return fail("the FMU's shared library is being unloaded".into());
        };
        let expected = match fmu.guid() {
            Ok(g) => g,
            Err(e) => return fail(format!("cannot build the model description: {e}")),
        };
        if guid.is_null() {
            return fail(format!("wrong GUID: NULL given, expected {expected}"));
        }
        // SAFETY: a NUL-terminated string per the standard.
        let given = unsafe { CStr::from_ptr(guid) }.to_string_lossy();
        if given != expected {
            return fail(format!(
                "wrong GUID: the FMU was built with {expected}, the caller gave {given} (modelDescription.xml and binary do not match)"
            ));
        }
        let resources = if resource_location.is_null() {
            None
        } else {
            // SAFETY: a NUL-terminated string per the standard.
            let text = unsafe { CStr::from_ptr(resource_location) }.to_string_lossy();
            match crate::uri::file_uri_to_path(&text) {
                Ok(p) => Some(p),
                Err(e) => {
                    log.event(&format!("fmi2Instantiate: resourceLocation ignored: {e}"));
                    None
                }
            }
        };
        log.event(&format!(
            "fmi2Instantiate: {} {expected}, resources {}",
            M::INFO.model_identifier,
            resources
                .as_ref()
                .map_or("none".into(), |p| p.display().to_string())
        ));
        let inst = Box::new(Instance::<M>::holding(expected, log, fmu_use));
        Box::into_raw(inst) as Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// The library's destructor (see [`crate::export_fmu!`]): frees the GUID and the variable table
/// unless an instance still uses them ([`Fmu::unload`]).
///
/// # Safety
/// Only for the destructor of the library that exports `fmu`, which runs once nothing of the
/// library can be called any more, or at process exit.
pub unsafe fn unload<M: Model>(fmu: &'static Fmu<M>) {
    // A destructor must not unwind into the dynamic loader.
    // SAFETY: the caller's contract is `Fmu::unload`'s.
    let _ = catch_unwind(|| unsafe { fmu.unload() });
}

/// `fmi2FreeInstance`: allowed in every state.
pub unsafe fn free_instance<M: Model>(c: Component) {
    // SAFETY: module contract.
    if let Some(inst) = unsafe { instance::<M>(c) } {
        inst.invalidate();
        // SAFETY: created by Box::into_raw in `instantiate`, and the tag was valid.
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: Component,
    logging_on: Boolean,
    n: size_t,
    categories: *const FmiString,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SetDebugLogging, |inst| {
            let ptrs = slice(categories, n, "categories")?;
            let mut names = Vec::with_capacity(ptrs.len());
            for &p in ptrs {
                if p.is_null() {
                    return Err(Failure::refused("a category name is NULL"));
                }
                // SAFETY: a NUL-terminated string per the standard.
                let name = CStr::from_ptr(p)
                    .to_str()
                    .map_err(|_| Failure::refused("a category name is not valid UTF-8"))?;
                names.push(name);
            }
            ok(inst.set_debug_logging(logging_on != 0, &names))
        })
    }
}

/// `fmi2SetupExperiment`.
pub unsafe fn setup_experiment<M: Model>(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SetupExperiment, |inst| {
            ok(inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            ))
        })
    }
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M>(c, Function::EnterInitializationMode, |inst| {
            ok(inst.enter_initialization_mode())
        })
    }
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M>(c, Function::ExitInitializationMode, |inst| {
            ok(inst.exit_initialization_mode())
        })
    }
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(c: Component) -> Status {
    unsafe { guard::<M>(c, Function::Terminate, |inst| ok(inst.terminate())) }
}

/// `fmi2Reset`.
pub unsafe fn reset<M: Model>(c: Component) -> Status {
    unsafe { guard::<M>(c, Function::Reset, |inst| ok(inst.reset())) }
}

/// `fmi2GetReal`.
pub unsafe fn get_real<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *mut f64,
) -> Status {
    unsafe {
        guard::<M>(c, Function::GetReal, |inst| {
            ok(inst.get_real(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?))
        })
    }
}

/// `fmi2GetInteger`.
pub unsafe fn get_integer<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *mut c_int,
) -> Status {
    unsafe {
        guard::<M>(c, Function::GetInteger, |inst| {
            ok(inst.get_integer(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?))
        })
    }
}

/// `fmi2GetBoolean`.
pub unsafe fn get_boolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *mut Boolean,
) -> Status {
    unsafe {
        guard::<M>(c, Function::GetBoolean, |inst| {
            ok(inst.get_boolean_c(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?))
        })
    }
}

/// `fmi2GetString`: the models of this layer have no String variable.
pub unsafe fn get_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *mut FmiString,
) -> Status {
    unsafe {
        guard::<M>(c, Function::GetString, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            slice_mut(value, nvr, "value")?;
            no_strings(inst, vrs)
        })
    }
}

fn no_strings<M: Model>(_inst: &Instance<M>, vrs: &[ValueReference]) -> Outcome<Status> {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(vr) => Err(Failure::refused(format!(
            "value reference {vr} is not a String variable ({} has none)",
            M::INFO.model_identifier
        ))),
    }
}

/// `fmi2SetReal`.
pub unsafe fn set_real<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *const f64,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SetReal, |inst| {
            ok(inst.set_real(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
        })
    }
}

/// `fmi2SetInteger`.
pub unsafe fn set_integer<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *const c_int,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SetInteger, |inst| {
            ok(inst.set_integer(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
        })
    }
}

/// `fmi2SetBoolean`.
pub unsafe fn set_boolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *const Boolean,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SetBoolean, |inst| {
            let values = slice(value, nvr, "value")?;
            ok(inst.set_boolean_c(slice(vr, nvr, "vr")?, values))
        })
    }
}

/// `fmi2SetString`: the models of this layer have no String variable.
pub unsafe fn set_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *const FmiString,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SetString, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            for &s in slice(value, nvr, "value")? {
                if s.is_null() {
                    return Err(Failure::refused("a string value is NULL"));
                }
                if CStr::from_ptr(s).to_str().is_err() {
                    return Err(Failure::refused("a string value is not valid UTF-8"));
                }
            }
            no_strings(inst, vrs)
        })
    }
}

/// A saved FMU state: the instance core, tagged with the model so that a state of another
/// model (or a freed one) is refused.
#[repr(C)]
struct Snapshot<M: Model> {
    tag: u64,
    core: Core<M>,
}

impl<M: Model> Snapshot<M> {
    const TAG: u64 = !Instance::<M>::TAG;
}

unsafe fn snapshot<'a, M: Model>(s: FmuState) -> Outcome<&'a mut Snapshot<M>> {
    let p = s as *mut Snapshot<M>;
    if p.is_null() {
        return Err(Failure::refused("FMUstate is NULL"));
    }
    if !p.is_aligned() {
        return Err(Failure::refused("FMUstate is not a state of this FMU"));
    }
    // SAFETY: module contract: a state pointer handed out by this FMU.
    let snap = unsafe { &mut *p };
    if snap.tag != Snapshot::<M>::TAG {
        return Err(Failure::refused("FMUstate is not a live state of this FMU"));
    }
    Ok(snap)
}

/// Stores `core` in `*slot`: reuses the state there, or allocates one if it is NULL.
unsafe fn store<M: Model>(slot: &mut FmuState, core: Core<M>) -> Outcome<Status> {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(Snapshot {
            tag: Snapshot::<M>::TAG,
            core,
        })) as FmuState;
    } else {
        // SAFETY: forwarded contract.
        unsafe { snapshot::<M>(*slot) }?.core = core;
    }
    Ok(Status::Ok)
}

/// `fmi2GetFMUstate`.
pub unsafe fn get_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> Status {
    unsafe {
        guard::<M>(c, Function::GetFmuState, |inst| {
            let slot = out(state, "FMUstate")?;
            store(slot, inst.save())
        })
    }
}

/// `fmi2SetFMUstate`.
pub unsafe fn set_fmu_state<M: Model>(c: Component, state: FmuState) -> Status {
    unsafe {
        guard::<M>(c, Function::SetFmuState, |inst| {
            let snap = snapshot::<M>(state)?;
            inst.restore(&snap.core);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2FreeFMUstate`: sets `*state` to NULL.
pub unsafe fn free_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> Status {
    unsafe {
        guard::<M>(c, Function::FreeFmuState, |_| {
            let slot = out(state, "FMUstate")?;
            if slot.is_null() {
                return Ok(Status::Ok);
            }
            let snap = snapshot::<M>(*slot)?;
            snap.tag = 0;
            drop(Box::from_raw(*slot as *mut Snapshot<M>));
            *slot = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Component,
    state: FmuState,
    size: *mut size_t,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SerializedFmuStateSize, |inst| {
            let size = out(size, "size")?;
            let snap = snapshot::<M>(state)?;
            *size = snapshot::encode(inst.guid(), &snap.core)?.len();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least fmi2SerializedFMUstateSize.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Component,
    state: FmuState,
    bytes: *mut c_char,
    size: size_t,
) -> Status {
    unsafe {
        guard::<M>(c, Function::SerializeFmuState, |inst| {
            let snap = snapshot::<M>(state)?;
            let data = snapshot::encode(inst.guid(), &snap.core)?;
            if size < data.len() {
                return Err(Failure::refused(format!(
                    "size = {size} is too small: the state needs {} bytes (fmi2SerializedFMUstateSize)",
                    data.len()
                )));
            }
            let dest = slice_mut(bytes as *mut u8, data.len(), "serializedState")?;
            dest.copy_from_slice(&data);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: creates a state (or overwrites `*state`); the instance itself is
/// not changed.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Component,
    bytes: *const c_char,
    size: size_t,
    state: *mut FmuState,
) -> Status {
    unsafe {
        guard::<M>(c, Function::DeSerializeFmuState, |inst| {
            let slot = out(state, "FMUstate")?;
            let data = slice(bytes as *const u8, size, "serializedState")?;
            let core: Core<M> = snapshot::decode(inst.guid(), data)?;
            core.check_restorable()?;
            store(slot, core)
        })
    }
}

fn unsupported(what: &str) -> Outcome<Status> {
    Err(Failure::refused(format!("not supported: {what}")))
}

/// `fmi2GetDirectionalDerivative`: not offered (providesDirectionalDerivative="false").
pub unsafe fn get_directional_derivative<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M>(c, Function::GetDirectionalDerivative, |_| {
            unsupported(
                "the FMU provides no directional derivatives (providesDirectionalDerivative=\"false\")",
            )
        })
    }
}

/// `fmi2SetRealInputDerivatives`: not offered (canInterpolateInputs="false").
pub unsafe fn set_real_input_derivatives<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M>(c, Function::SetRealInputDerivatives, |_| {
            unsupported("inputs are held constant over a step (canInterpolateInputs=\"false\")")
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not offered (maxOutputDerivativeOrder="0").
pub unsafe fn get_real_output_derivatives<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M>(c, Function::GetRealOutputDerivatives, |_| {
            unsupported("the FMU provides no output derivatives (maxOutputDerivativeOrder=\"0\")")
        })
    }
}

/// `fmi2DoStep`.
pub unsafe fn do_step<M: Model>(c: Component, t: f64, h: f64, _no_set_fmu_state_prior: Boolean) -> Status {
    unsafe {
        guard::<M>(c, Function::DoStep, |inst| {
            if inst.log.is_enabled(Category::Calls) {
                inst.log.message(
                    Status::Ok,
                    Category::Calls,
                    &format!("fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h})"),
                );
            }
            ok(inst.do_step(t, h))
        })
    }
}

/// `fmi2CancelStep`: steps are synchronous, so there is never one to cancel.
pub unsafe fn cancel_step<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M>(c, Function::CancelStep, |_| {
            unsupported("no asynchronous step to cancel")
        })
    }
}

/// `fmi2GetStatus`: only fmi2DoStepStatus exists, and only after fmi2Pending, which never happens.
pub unsafe fn get_status<M: Model>(c: Component, kind: c_int, value: *mut Status) -> Status {
    unsafe {
        guard::<M>(c, Function::GetStatus, |_| {
            out(value, "value")?;
            Err(Failure::refused(format!(
                "status kind {kind} is not available: fmi2DoStep never returns fmi2Pending (canRunAsynchronuously=\"false\")"
            )))
        })
    }
}

/// `fmi2GetRealStatus`: fmi2LastSuccessfulTime.
pub unsafe fn get_real_status<M: Model>(c: Component, kind: c_int, value: *mut f64) -> Status {
    unsafe {
        guard::<M>(c, Function::GetRealStatus, |inst| {
            let value = out(value, "value")?;
            if kind != LAST_SUCCESSFUL_TIME {
                return Err(Failure::refused(format!(
                    "status kind {kind} has no Real value (only fmi2LastSuccessfulTime = {LAST_SUCCESSFUL_TIME})"
                )));
            }
            *value = inst.last_successful_time();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetIntegerStatus`: FMI 2.0 defines no Integer status.
pub unsafe fn get_integer_status<M: Model>(c: Component, kind: c_int, value: *mut c_int) -> Status {
    unsafe {
        guard::<M>(c, Function::GetIntegerStatus, |_| {
            out(value, "value")?;
            Err(Failure::refused(format!(
                "status kind {kind} has no Integer value"
            )))
        })
    }
}

/// `fmi2GetBooleanStatus`: fmi2Terminated is always false (the FMU never asks to stop).
pub unsafe fn get_boolean_status<M: Model>(c: Component, kind: c_int, value: *mut Boolean) -> Status {
    unsafe {
        guard::<M>(c, Function::GetBooleanStatus, |_| {
            let value = out(value, "value")?;
            if kind != TERMINATED {
                return Err(Failure::refused(format!(
                    "status kind {kind} has no Boolean value (only fmi2Terminated = {TERMINATED})"
                )));
            }
            *value = 0;
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetStringStatus`: fmi2PendingStatus exists only for asynchronous steps.
pub unsafe fn get_string_status<M: Model>(c: Component, kind: c_int, value: *mut FmiString) -> Status {
    unsafe {
        guard::<M>(c, Function::GetStringStatus, |_| {
            out(value, "value")?;
            Err(Failure::refused(format!(
                "status kind {kind} is not available: fmi2DoStep never returns fmi2Pending"
            )))
        })
    }
}
