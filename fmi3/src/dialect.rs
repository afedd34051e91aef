//! FMI 3.0's numbering and type names for the shared get and set code: `time` first, then the
//! variable table.
//!
//! FMI 3.0.2, 2.4.7.4: exactly one variable of an FMU is the `independent` one, a Float64
//! without start value that fmi3Set* may not write. It gets value reference 0, and the variable
//! at position `i` of the model's table (its FMI 2.0 value reference) gets `i + 1`: value
//! references are unique across all types in FMI 3.0 (2.4.7), as the table's positions are.

/// The value reference of `time`, the independent variable.
pub const TIME: u32 = 0;

/// The FMI 3.0 value reference of the table's variable at `index`.
pub const fn of_index(index: usize) -> u32 {
    index as u32 + 1
}

/// The table position of an FMI 3.0 value reference; `None` for `time`.
pub const fn index_of(vr: u32) -> Option<usize> {
    match vr.checked_sub(1) {
        Some(i) => Some(i as usize),
        None => None,
    }
}

/// The numbering and type names of FMI 3.0 for the shared get and set code.
pub const FMI3: fmu_core::dialect::Dialect = fmu_core::dialect::Dialect {
    first: of_index(0),
    time: Some(TIME),
    enumerations_apart: true,
    names: ["Float64", "Int32", "Int64", "Boolean"],
    exit_initialization: "fmi3ExitInitializationMode",
};
