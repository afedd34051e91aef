//! One variable of an FMU's interface as the host sees it: name, value reference, base type,
//! causality, variability and start value.

use crate::{Causality, Variability};

/// The base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    /// `Real` (FMI 3.0: `Float64`).
    Real,
    /// `Integer` (FMI 3.0: `Int32`).
    Integer,
    /// `Boolean`.
    Boolean,
    /// `String`.
    String,
    /// `Enumeration` (read and written as Integer in FMI 2.0, as Int64 in FMI 3.0).
    Enumeration,
    /// Another FMI 3.0 type (`Float32`, an integer type other than `Int32`, `Binary`, `Clock`),
    /// which the host neither reads nor writes.
    Other,
}

/// A start value from modelDescription.xml.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Real.
    Real(f64),
    /// Integer or Enumeration.
    Integer(i32),
    /// Boolean.
    Boolean(bool),
    /// String.
    String(String),
}

/// One variable of the FMU's interface.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u32,
    /// Its base type.
    pub ty: Type,
    /// Its causality (`local` when the attribute is absent).
    pub causality: Causality,
    /// Its variability (`continuous` when absent).
    pub variability: Variability,
    /// Its start value, if it has one.
    pub start: Option<Value>,
}

/// The names `prefix[1]` to `prefix[n]`: the elements of an array, as FMI's structured naming
/// convention spells them.
pub fn array_names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|j| format!("{prefix}[{j}]")).collect()
}
