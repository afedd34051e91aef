//! [`Inst`]'s fmi2Get* and fmi2Set* calls, by value reference and by [`Setting`].

use super::{Inst, Recorded, Setting, Value};
use crate::api;
use crate::ffi::{Boolean, ValueReference, FALSE};
use crate::{Model, Status};

// SAFETY (every call below): the handle owns a live component, and every array passed has the
// length passed with it. Outputs start at a marker value (NaN, i32::MIN, -7) so that a test can
// see whether the call wrote them.
impl<M: Model> Inst<M> {
    pub fn set_real(&self, vrs: &[ValueReference], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { api::set_real::<M>(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_integer(&self, vrs: &[ValueReference], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { api::set_integer::<M>(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_boolean(&self, vrs: &[ValueReference], values: &[bool]) -> Status {
        assert_eq!(vrs.len(), values.len());
        let v: Vec<Boolean> = values.iter().map(|&b| Boolean::from(b)).collect();
        unsafe { api::set_boolean::<M>(self.c(), vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[ValueReference]) -> (Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe { api::get_real::<M>(self.c(), vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn get_integer(&self, vrs: &[ValueReference]) -> (Status, Vec<i32>) {
        let mut v = vec![i32::MIN; vrs.len()];
        let s = unsafe { api::get_integer::<M>(self.c(), vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn get_boolean(&self, vrs: &[ValueReference]) -> (Status, Vec<Boolean>) {
        let mut v = vec![-7; vrs.len()];
        let s = unsafe { api::get_boolean::<M>(self.c(), vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    /// Sets the values of `settings`, all of one type, in one call.
    pub fn set_all(&self, settings: &[Setting]) -> Status {
        let vrs: Vec<ValueReference> = settings.iter().map(|s| s.var.vr).collect();
        let mut reals = Vec::new();
        let mut integers = Vec::new();
        let mut booleans = Vec::new();
        for s in settings {
            match s.value {
                Value::Real(x) => reals.push(x),
                Value::Integer(i) => integers.push(i),
                Value::Boolean(b) => booleans.push(b),
            }
        }
        match settings.first().map(|s| s.value) {
            Some(Value::Real(_)) if reals.len() == vrs.len() => self.set_real(&vrs, &reals),
            Some(Value::Integer(_)) if integers.len() == vrs.len() => self.set_integer(&vrs, &integers),
            Some(Value::Boolean(_)) if booleans.len() == vrs.len() => self.set_boolean(&vrs, &booleans),
            _ => panic!("settings of mixed or no types: {settings:?}"),
        }
    }

    pub fn set(&self, s: &Setting) -> Status {
        self.set_all(std::slice::from_ref(s))
    }

    /// The value of `s`'s variable, read as `s`'s type; the call must succeed.
    pub fn value(&self, s: &Setting) -> Value {
        let vr = s.var.vr;
        let (status, v) = match s.value {
            Value::Real(_) => {
                let (st, v) = self.get_real(&[vr]);
                (st, Value::Real(v[0]))
            }
            Value::Integer(_) => {
                let (st, v) = self.get_integer(&[vr]);
                (st, Value::Integer(v[0]))
            }
            Value::Boolean(_) => {
                let (st, v) = self.get_boolean(&[vr]);
                (st, Value::Boolean(v[0] != FALSE))
            }
        };
        assert_eq!(status, Status::Ok, "get {}: {:?}", s.var.name, self.records());
        v
    }

    /// fmi2GetReal that must succeed.
    pub fn real(&self, vr: ValueReference) -> f64 {
        let (s, v) = self.get_real(&[vr]);
        assert_eq!(s, Status::Ok, "fmi2GetReal({vr}): {:?}", self.records());
        v[0]
    }

    /// fmi2GetInteger that must succeed.
    pub fn integer(&self, vr: ValueReference) -> i32 {
        let (s, v) = self.get_integer(&[vr]);
        assert_eq!(s, Status::Ok, "fmi2GetInteger({vr}): {:?}", self.records());
        v[0]
    }

    /// fmi2GetReal of `M`'s variable `name`, which must succeed.
    pub fn real_named(&self, name: &str) -> f64 {
        self.real(super::vr::<M>(name))
    }
}
