//! FMI 2.0's numbering and type names for the shared get and set code: the table's variable at
//! position `i` has value reference `i`, Enumerations are read and written with fmi2GetInteger
//! and fmi2SetInteger, and there is no `time` variable.

use fmu_core::dialect::Dialect;

/// FMI 2.0.
pub const FMI2: Dialect = Dialect {
    first: 0,
    time: None,
    enumerations_apart: false,
    names: ["Real", "Integer", "Integer", "Boolean"],
    exit_initialization: "fmi2ExitInitializationMode",
};
