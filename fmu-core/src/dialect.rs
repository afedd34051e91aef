//! How an FMI version numbers and types a model's variables in its get and set functions.
//!
//! FMI 2.0 gives the table's variable at position `i` value reference `i`, reads Enumerations
//! with fmi2GetInteger and has no `time` variable. FMI 3.0 gives value reference 0 to the
//! independent variable `time`, `i + 1` to position `i`, and reads Enumerations with
//! fmi3GetInt64 apart from Int32. The value functions of [`crate::Instance`] take a dialect,
//! so both layers share one implementation of every check; each layer defines its own (its
//! `dialect.rs`), and [`TABLE`] is the table's own numbering for Rust callers.

/// The base type a get or set function handles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Base {
    /// FMI 2.0 Real, FMI 3.0 Float64.
    Real,
    /// FMI 2.0 Integer (with Enumerations), FMI 3.0 Int32.
    Integer,
    /// FMI 3.0's Int64 functions, which carry Enumerations.
    Enumeration,
    /// Boolean.
    Boolean,
}

/// An FMI version's numbering and type names.
#[derive(Debug, Clone, Copy)]
pub struct Dialect {
    /// The value reference of the table's first variable.
    pub first: u32,
    /// The value reference of the independent variable `time`, where it is part of the interface.
    pub time: Option<u32>,
    /// Whether Enumerations have access functions of their own (FMI 3.0) instead of Integer's.
    pub enumerations_apart: bool,
    /// The names of [`Base::Real`], [`Base::Integer`], [`Base::Enumeration`] and [`Base::Boolean`]
    /// in the version's function names, for messages.
    pub names: [&'static str; 4],
    /// The name of the version's exit-initialization function, for messages.
    pub exit_initialization: &'static str,
}

/// The table's own numbering: value reference = position, no `time`, Enumerations with
/// Integers. For Rust callers of [`crate::Instance`] (the models' unit tests), not for a C API.
pub const TABLE: Dialect = Dialect {
    first: 0,
    time: None,
    enumerations_apart: false,
    names: ["Real", "Integer", "Integer", "Boolean"],
    exit_initialization: "exit_initialization_mode",
};

impl Dialect {
    /// The name of `base` in this version.
    pub fn name(&self, base: Base) -> &'static str {
        self.names[base as usize]
    }

    /// The table position of value reference `vr`, if it is not below the first.
    #[inline]
    pub fn index(&self, vr: u32) -> Option<usize> {
        vr.checked_sub(self.first).map(|i| i as usize)
    }

    /// The value reference of table position `index`.
    pub fn vr(&self, index: usize) -> u32 {
        self.first + index as u32
    }
}
