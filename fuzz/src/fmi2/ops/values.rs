//! The value operations: fmi2Get and fmi2Set for Real, Integer, Boolean and String.
//!
//! Value references valid, just past the table or far off; values read back after a set.

use std::ffi::{c_char, c_int, CString};
use std::ptr::{null, null_mut};

use fmi2::api;
use fmi2::ffi::{Component, ValueReference};
use fmi2::state::{Function, State};
use fmu_core::{Kind, Model, Status};

use super::{Checked, Effect, On};
use crate::fmi2::call_sequence::CallSequence;
use crate::input::Input;
use crate::pools::{BOOLEANS, INTEGERS, PARAMETER_FACTORS, REALS};

/// An fmi2Get* function of the layer.
type Getter<T> = unsafe fn(Component, *const ValueReference, usize, *mut T) -> Status;
/// An fmi2Set* function of the layer.
type Setter<T> = unsafe fn(Component, *const ValueReference, usize, *const T) -> Status;

impl<M: Model> CallSequence<M> {
    pub(crate) unsafe fn get_real(input: &mut Input, on: &On) -> Checked {
        get::<M, f64>(input, on, Function::GetReal, 0.0, api::get_real::<M>).0
    }

    pub(crate) unsafe fn get_integer(input: &mut Input, on: &On) -> Checked {
        get::<M, c_int>(input, on, Function::GetInteger, 0, api::get_integer::<M>).0
    }

    pub(crate) unsafe fn get_boolean(input: &mut Input, on: &On) -> Checked {
        let (checked, values) = get::<M, c_int>(input, on, Function::GetBoolean, 7, api::get_boolean::<M>);
        if let (Status::Ok, Some(v)) = (checked.status, values) {
            assert!(
                v.iter().all(|&b| b == 0 || b == 1),
                "fmi2Boolean other than 0/1: {v:?}"
            );
        }
        checked
    }

    pub(crate) unsafe fn get_string(input: &mut Input, on: &On) -> Checked {
        get::<M, *const c_char>(input, on, Function::GetString, null(), api::get_string::<M>).0
    }

    pub(crate) unsafe fn set_real(input: &mut Input, on: &On) -> Checked {
        let same = |a: &f64, b: &f64| a.to_bits() == b.to_bits();
        set::<M, f64>(
            input,
            on,
            Function::SetReal,
            real_for::<M>,
            api::set_real::<M>,
            api::get_real::<M>,
            same,
        )
    }

    pub(crate) unsafe fn set_integer(input: &mut Input, on: &On) -> Checked {
        let value = |input: &mut Input, _| input.pick(&INTEGERS);
        let same = |a: &c_int, b: &c_int| a == b;
        set::<M, c_int>(
            input,
            on,
            Function::SetInteger,
            value,
            api::set_integer::<M>,
            api::get_integer::<M>,
            same,
        )
    }

    pub(crate) unsafe fn set_boolean(input: &mut Input, on: &On) -> Checked {
        let value = |input: &mut Input, _| input.pick(&BOOLEANS);
        let same = |a: &c_int, b: &c_int| (*a != 0) == (*b != 0);
        set::<M, c_int>(
            input,
            on,
            Function::SetBoolean,
            value,
            api::set_boolean::<M>,
            api::get_boolean::<M>,
            same,
        )
    }

    pub(crate) unsafe fn set_string(input: &mut Input, on: &On) -> Checked {
        let vrs = vrs::<M>(input);
        let text = CString::new("%s%n").unwrap_or_default();
        let values: Vec<*const c_char> = vrs
            .iter()
            .map(|_| if input.bool() { text.as_ptr() } else { null() })
            .collect();
        let status = api::set_string::<M>(on.c, vrs.as_ptr(), vrs.len(), values.as_ptr());
        Checked::new(Function::SetString, status, Effect::OnSuccess)
    }
}

/// Reads value references with `get` into an array filled with `fill`, either array sometimes
/// NULL; gives back the array unless it was NULL.
unsafe fn get<M: Model, T: Clone>(
    input: &mut Input,
    on: &On,
    function: Function,
    fill: T,
    get: Getter<T>,
) -> (Checked, Option<Vec<T>>) {
    let vrs = vrs::<M>(input);
    let null_value = input.one_in(8);
    let null_vr = input.one_in(8);
    let vr_ptr = if null_vr { null() } else { vrs.as_ptr() };
    let mut v = vec![fill; vrs.len()];
    let p = if null_value { null_mut() } else { v.as_mut_ptr() };
    let status = get(on.c, vr_ptr, vrs.len(), p);
    // Reading in initialization mode computes the initial outputs; in Event and Continuous-Time
    // Mode it brings the outputs up to the time, states and inputs set since the last read.
    let effect = if matches!(
        on.state_before(),
        State::InitializationMode | State::EventMode | State::ContinuousTimeMode
    ) {
        Effect::OnSuccess
    } else {
        Effect::None
    };
    (Checked::new(function, status, effect), (!null_value).then_some(v))
}

/// Writes values (one per value reference, from `value`) with `set`; after a success, reads
/// them back with `get`, and each must be the same as the last written to its variable.
#[allow(clippy::too_many_arguments)]
unsafe fn set<M: Model, T: Copy + Default + std::fmt::Debug>(
    input: &mut Input,
    on: &On,
    function: Function,
    mut value: impl FnMut(&mut Input, ValueReference) -> T,
    set: Setter<T>,
    get: Getter<T>,
    same: impl Fn(&T, &T) -> bool,
) -> Checked {
    let vrs = vrs::<M>(input);
    let values: Vec<T> = vrs.iter().map(|&vr| value(input, vr)).collect();
    let status = set(on.c, vrs.as_ptr(), vrs.len(), values.as_ptr());
    if status == Status::Ok {
        let mut back = vec![T::default(); vrs.len()];
        read_back(
            get(on.c, vrs.as_ptr(), vrs.len(), back.as_mut_ptr()),
            &vrs,
            &values,
            &back,
            same,
        );
    }
    Checked::new(function, status, Effect::OnSuccess)
}

/// A value reference: mostly valid ones, sometimes just past the table or far off.
fn vr<M: Model>(input: &mut Input) -> ValueReference {
    let n = M::variables().len() as u32;
    match input.byte() % 8 {
        0 => n,
        1 => u32::MAX,
        2 => input.u32(),
        _ => input.byte() as u32 % n.max(1),
    }
}

pub(crate) fn vrs<M: Model>(input: &mut Input) -> Vec<ValueReference> {
    let n = input.byte() % 5;
    (0..n).map(|_| vr::<M>(input)).collect()
}

/// A value for the Real variable `vr`: parameters near their start values, the rest anything.
fn real_for<M: Model>(input: &mut Input, vr: ValueReference) -> f64 {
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
