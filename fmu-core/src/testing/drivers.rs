//! Drivers of a model's unit tests on [`Instance`] directly, each failure a panic.
//!
//! Variables set and read by name, an instance configured or initialized at a start time with
//! values by name, a step.

use super::vr;
use crate::instance::Outcome;
use crate::{Instance, Kind, Log, Model};

/// Sets `M`'s variable `name`, of any type (Integer and Boolean values given as numbers).
pub fn try_set<M: Model>(inst: &mut Instance<M>, name: &str, value: f64) -> Outcome {
    let r = vr::<M>(name);
    match M::variables()[r as usize].kind {
        Kind::Real { .. } => inst.set_real(&[r], &[value]),
        Kind::Integer { .. } | Kind::Enumeration { .. } => inst.set_integer(&[r], &[value as i32]),
        Kind::Boolean { .. } => inst.set_boolean(&[r], &[value != 0.0]),
    }
}

/// [`try_set`], which must succeed.
pub fn set<M: Model>(inst: &mut Instance<M>, name: &str, value: f64) {
    try_set(inst, name, value).unwrap_or_else(|e| panic!("{name} = {value} refused: {}", e.message));
}

/// The elements `name[1]`..`name[N]` set to `values`, one at a time.
pub fn set_elements<M: Model, const N: usize>(inst: &mut Instance<M>, name: &str, values: [f64; N]) {
    for (j, v) in values.iter().enumerate() {
        set(inst, &format!("{name}[{}]", j + 1), *v);
    }
}

/// The Real variable `name`.
pub fn get<M: Model>(inst: &mut Instance<M>, name: &str) -> f64 {
    let mut v = [f64::NAN];
    inst.get_real(&[vr::<M>(name)], &mut v)
        .unwrap_or_else(|e| panic!("get {name}: {}", e.message));
    v[0]
}

/// The Real elements `name[1]`..`name[N]`.
pub fn get_elements<M: Model, const N: usize>(inst: &mut Instance<M>, name: &str) -> [f64; N] {
    std::array::from_fn(|j| get(inst, &format!("{name}[{}]", j + 1)))
}

/// The Boolean variable `name`.
pub fn get_boolean<M: Model>(inst: &mut Instance<M>, name: &str) -> bool {
    let mut v = [false];
    inst.get_boolean(&[vr::<M>(name)], &mut v)
        .unwrap_or_else(|e| panic!("get {name}: {}", e.message));
    v[0]
}

/// The values for [`configured`] that set nothing: every variable keeps its start value.
pub const DEFAULTS: &[(&str, f64)] = &[];

/// An instance in initialization mode, its experiment starting at `start`, with the given
/// values set (by [`set`]).
pub fn configured<M: Model>(start: f64, params: &[(impl AsRef<str>, f64)]) -> Instance<M> {
    // No host and no C API: the instance is identified by its model alone.
    let mut inst = Instance::new(M::INFO.model_identifier, Log::silent());
    inst.setup_experiment(None, start, None)
        .unwrap_or_else(|e| panic!("setup: {}", e.message));
    inst.enter_initialization_mode()
        .unwrap_or_else(|e| panic!("enter initialization: {}", e.message));
    for (name, value) in params {
        set(&mut inst, name.as_ref(), *value);
    }
    inst
}

/// [`configured`], then out of initialization mode.
pub fn initialized<M: Model>(start: f64, params: &[(impl AsRef<str>, f64)]) -> Instance<M> {
    let mut inst = configured(start, params);
    inst.exit_initialization_mode()
        .unwrap_or_else(|e| panic!("exit initialization: {}", e.message));
    inst
}

/// A step from `t` to `t + h`, which must succeed.
pub fn step<M: Model>(inst: &mut Instance<M>, t: f64, h: f64) {
    inst.do_step(t, h)
        .unwrap_or_else(|e| panic!("step {t} + {h}: {}", e.message));
}
