//! fmi3Get{VariableType} and fmi3Set{VariableType}: C arrays and their lengths checked, then the
//! core's value code with FMI 3.0's numbering ([`crate::dialect::FMI3`]).
//!
//! Every variable of these FMUs is a scalar, so `nValues` must equal `nValueReferences`
//! (3.0.2, 2.2.6.2: `nValues` is the total size of the referenced variables). The types the
//! models have no variable of (Float32, Int8 ... UInt64, String, Binary) take the empty call and
//! refuse any value reference, naming what it is.

use std::ffi::c_void;

use fmu_core::api::guard::{guard, ok};
use fmu_core::api::pointers::{slice, slice_mut};
use fmu_core::dialect::Base;
use fmu_core::instance::{Failure, Outcome};
use fmu_core::{Kind, Model, Status};

use crate::dialect::{self as vr, FMI3};
use crate::ffi::{Binary, Boolean, FmiString, ValueReference};
use crate::state::Function;

type Vr = *const ValueReference;

/// The value references of a call, after the check that there is one value per reference.
unsafe fn references<'a>(vr: Vr, n_vr: usize, n_values: usize) -> Outcome<&'a [ValueReference]> {
    if n_values != n_vr {
        return Err(Failure::refused(format!(
            "nValues = {n_values} differs from nValueReferences = {n_vr} (every variable of this FMU is a scalar)"
        )));
    }
    // SAFETY: an array of n_vr value references per the module contract.
    unsafe { slice(vr, n_vr, "valueReferences") }
}

/// `fmi3GetFloat64` (the variable `time` included).
pub unsafe fn get_float64<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *mut f64,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetFloat64, |inst| {
            let vrs = references(vr, n_vr, n)?;
            ok(inst.get_real_in(&FMI3, vrs, slice_mut(values, n, "values")?))
        })
    }
}

/// `fmi3GetInt32`.
pub unsafe fn get_int32<M: Model>(c: *mut c_void, vr: Vr, n_vr: usize, values: *mut i32, n: usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetInt32, |inst| {
            let vrs = references(vr, n_vr, n)?;
            ok(inst.get_integer_in(&FMI3, Base::Integer, vrs, slice_mut(values, n, "values")?))
        })
    }
}

/// `fmi3GetInt64`: the Enumeration variables (3.0.2, 2.2.6.2), no Int64 ones.
pub unsafe fn get_int64<M: Model>(c: *mut c_void, vr: Vr, n_vr: usize, values: *mut i64, n: usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetInt64, |inst| {
            let vrs = references(vr, n_vr, n)?;
            ok(inst.get_integer_in(&FMI3, Base::Enumeration, vrs, slice_mut(values, n, "values")?))
        })
    }
}

/// `fmi3GetBoolean`.
pub unsafe fn get_boolean<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *mut Boolean,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetBoolean, |inst| {
            let vrs = references(vr, n_vr, n)?;
            ok(inst.get_boolean_in(&FMI3, vrs, slice_mut(values, n, "values")?))
        })
    }
}

/// `fmi3SetFloat64`.
pub unsafe fn set_float64<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *const f64,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetFloat64, |inst| {
            let vrs = references(vr, n_vr, n)?;
            ok(inst.set_real_in(&FMI3, vrs, slice(values, n, "values")?))
        })
    }
}

/// `fmi3SetInt32`.
pub unsafe fn set_int32<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *const i32,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetInt32, |inst| {
            let vrs = references(vr, n_vr, n)?;
            ok(inst.set_integer_in(&FMI3, Base::Integer, vrs, slice(values, n, "values")?, Some))
        })
    }
}

/// `fmi3SetInt64`: the Enumeration variables; a value outside the items is refused.
pub unsafe fn set_int64<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *const i64,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetInt64, |inst| {
            let vrs = references(vr, n_vr, n)?;
            let values = slice(values, n, "values")?;
            ok(inst.set_integer_in(&FMI3, Base::Enumeration, vrs, values, |x| i32::try_from(x).ok()))
        })
    }
}

/// `fmi3SetBoolean`: any non-zero byte is true, as C's `bool` conversion.
pub unsafe fn set_boolean<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *const Boolean,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetBoolean, |inst| {
            let vrs = references(vr, n_vr, n)?;
            ok(inst.set_boolean_in(&FMI3, vrs, slice(values, n, "values")?))
        })
    }
}

/// What value reference `vr` is, for the refusal of a type the model has no variable of.
fn describe<M: Model>(vr: ValueReference) -> String {
    if vr == vr::TIME {
        return format!("value reference {vr} is the Float64 variable time");
    }
    let vars = M::variables();
    match vr::index_of(vr).and_then(|i| vars.get(i)) {
        Some(v) => {
            let kind = match v.kind {
                Kind::Real { .. } => "a Float64",
                Kind::Integer { .. } => "an Int32",
                Kind::Enumeration { .. } => "an Enumeration (Int64)",
                Kind::Boolean { .. } => "a Boolean",
            };
            format!("value reference {vr} is {kind} variable ({})", v.name)
        }
        None => format!(
            "unknown value reference {vr} (this FMU has value references 0 to {})",
            vars.len()
        ),
    }
}

/// Refuses the first of `vrs`: `M` has no variable of the type `type_name`.
fn none_of<M: Model>(type_name: &str, vrs: &[ValueReference]) -> Outcome<Status> {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(&vr) => Err(Failure::refused(format!(
            "{}; {} has no {type_name} variable",
            describe::<M>(vr),
            M::INFO.model_identifier
        ))),
    }
}

/// `fmi3GetFloat32`, `fmi3GetInt8` ... `fmi3GetUInt64`: types without variables.
pub unsafe fn get_none<M: Model, T>(
    f: Function,
    type_name: &str,
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *mut T,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |_| {
            let vrs = references(vr, n_vr, n)?;
            slice_mut(values, n, "values")?;
            none_of::<M>(type_name, vrs)
        })
    }
}

/// `fmi3SetFloat32`, `fmi3SetInt8` ... `fmi3SetUInt64`: types without variables.
pub unsafe fn set_none<M: Model, T>(
    f: Function,
    type_name: &str,
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *const T,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |_| {
            let vrs = references(vr, n_vr, n)?;
            slice(values, n, "values")?;
            none_of::<M>(type_name, vrs)
        })
    }
}

/// `fmi3GetString`: no String variables.
pub unsafe fn get_string<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *mut FmiString,
    n: usize,
) -> Status {
    unsafe { get_none::<M, FmiString>(Function::GetString, "String", c, vr, n_vr, values, n) }
}

/// `fmi3SetString`: no String variables.
pub unsafe fn set_string<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    values: *const FmiString,
    n: usize,
) -> Status {
    unsafe { set_none::<M, FmiString>(Function::SetString, "String", c, vr, n_vr, values, n) }
}

/// `fmi3GetBinary`: no Binary variables.
pub unsafe fn get_binary<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    sizes: *mut usize,
    values: *mut Binary,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetBinary, |_| {
            let vrs = references(vr, n_vr, n)?;
            slice_mut(sizes, n, "valueSizes")?;
            slice_mut(values, n, "values")?;
            none_of::<M>("Binary", vrs)
        })
    }
}

/// `fmi3SetBinary`: no Binary variables.
pub unsafe fn set_binary<M: Model>(
    c: *mut c_void,
    vr: Vr,
    n_vr: usize,
    sizes: *const usize,
    values: *const Binary,
    n: usize,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetBinary, |_| {
            let vrs = references(vr, n_vr, n)?;
            slice(sizes, n, "valueSizes")?;
            slice(values, n, "values")?;
            none_of::<M>("Binary", vrs)
        })
    }
}
