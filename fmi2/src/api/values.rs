//! fmi2Get and fmi2Set for Real, Integer, Boolean and String: C arrays checked, then handed on.

use std::ffi::CStr;

use libc::{c_int, size_t};

use fmu_core::api::guard::{guard, ok};
use fmu_core::api::pointers::{slice, slice_mut};
use fmu_core::dialect::Base;

use crate::dialect::FMI2;
use crate::ffi::{Boolean, Component, FmiString, Status, ValueReference};
use crate::state::Function;
use fmu_core::outcome::{Failure, Outcome};
use fmu_core::Model;

/// `fmi2GetReal`.
pub unsafe fn get_real<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: size_t,
    value: *mut f64,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetReal, |inst| {
            ok(inst.get_real_in(&FMI2, slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?))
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
        guard::<M, _>(c, Function::GetInteger, |inst| {
            ok(inst.get_integer_in(
                &FMI2,
                Base::Integer,
                slice(vr, nvr, "vr")?,
                slice_mut(value, nvr, "value")?,
            ))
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
        guard::<M, _>(c, Function::GetBoolean, |inst| {
            ok(inst.get_boolean_in(&FMI2, slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?))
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
        guard::<M, _>(c, Function::GetString, |_| {
            let vrs = slice(vr, nvr, "vr")?;
            slice_mut(value, nvr, "value")?;
            no_strings::<M>(vrs)
        })
    }
}

fn no_strings<M: Model>(vrs: &[ValueReference]) -> Outcome<Status> {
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
        guard::<M, _>(c, Function::SetReal, |inst| {
            ok(inst.set_real_in(&FMI2, slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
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
        guard::<M, _>(c, Function::SetInteger, |inst| {
            ok(inst.set_integer_in(
                &FMI2,
                Base::Integer,
                slice(vr, nvr, "vr")?,
                slice(value, nvr, "value")?,
                Some,
            ))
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
        guard::<M, _>(c, Function::SetBoolean, |inst| {
            let values = slice(value, nvr, "value")?;
            ok(inst.set_boolean_in(&FMI2, slice(vr, nvr, "vr")?, values))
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
        guard::<M, _>(c, Function::SetString, |_| {
            let vrs = slice(vr, nvr, "vr")?;
            for &s in slice(value, nvr, "value")? {
                if s.is_null() {
                    return Err(Failure::refused("a string value is NULL"));
                }
                if CStr::from_ptr(s).to_str().is_err() {
                    return Err(Failure::refused("a string value is not valid UTF-8"));
                }
            }
            no_strings::<M>(vrs)
        })
    }
}
