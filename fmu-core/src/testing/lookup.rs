//! Variables by name: value references from the model's table, and values to set them to.

use std::fmt;

type ValueReference = u32;
use crate::Model;

/// The value reference of `M`'s variable `name`: its position in the variable table, as in the
/// modelDescription.
pub fn vr<M: Model>(name: &str) -> ValueReference {
    let i = M::variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::INFO.model_identifier));
    i as ValueReference
}

/// One past the last value reference: the first unknown one.
pub fn unknown_vr<M: Model>() -> ValueReference {
    M::variables().len() as ValueReference
}

/// A variable, found by its name in the model's table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Var {
    pub vr: ValueReference,
    pub name: &'static str,
}

pub fn var<M: Model>(name: &'static str) -> Var {
    Var {
        vr: vr::<M>(name),
        name,
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// The function that sets a value of this type.
    pub fn setter(self) -> &'static str {
        match self {
            Value::Real(_) => "fmi2SetReal",
            Value::Integer(_) => "fmi2SetInteger",
            Value::Boolean(_) => "fmi2SetBoolean",
        }
    }
}

/// As the layer writes a value into its messages.
impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{b}"),
        }
    }
}

/// A variable and a value for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    pub var: Var,
    pub value: Value,
}

impl Setting {
    pub fn with(self, value: Value) -> Setting {
        Setting { value, ..self }
    }

    pub fn with_var(self, var: Var) -> Setting {
        Setting { var, ..self }
    }
}

/// `M`'s Real variable `name` set to `value`.
pub fn real<M: Model>(name: &'static str, value: f64) -> Setting {
    Setting {
        var: var::<M>(name),
        value: Value::Real(value),
    }
}

/// `M`'s Integer or Enumeration variable `name` set to `value`.
pub fn integer<M: Model>(name: &'static str, value: i32) -> Setting {
    Setting {
        var: var::<M>(name),
        value: Value::Integer(value),
    }
}

/// `M`'s Boolean variable `name` set to `value`.
pub fn boolean<M: Model>(name: &'static str, value: bool) -> Setting {
    Setting {
        var: var::<M>(name),
        value: Value::Boolean(value),
    }
}
