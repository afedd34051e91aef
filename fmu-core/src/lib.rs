//! The version-neutral core of the FMUs: what the FMI 2.0 and FMI 3.0 layers share.
//!
//! A model implements [`Model`]: a variable table, parameter checks, initialization and one
//! `do_step`. This crate holds what the layers of both versions do alike for every model: the
//! instance and its life-cycle stages ([`Instance`], [`call`]), getting and setting values by a
//! version's numbering ([`dialect`]), the checks of parameters and values, the logger
//! ([`logging`]; each version brings the sink to its C callback), the FMU-state format
//! ([`snapshot`]), the library's per-load identity ([`Fmu`]), the C-function work both run
//! under their own function tables ([`api`]: the guard, pointer checks, identity check, FMU
//! states), the parts of the modelDescription both write alike ([`description`]), and the
//! test support both use ([`testing`], feature `testing`).
//!
//! Nothing here is global and mutable: every instance owns its data, so instances are
//! independent, also across threads. What a library computes once (its variable table and
//! identity) is immutable while any instance lives, and freed when the library is unloaded.

pub mod abi;
pub mod api;
pub mod call;
pub mod checks;
pub mod description;
pub mod dialect;
pub mod instance;
pub mod instance_core;
mod instance_me;
pub mod library;
pub mod logging;
pub mod memo;
pub mod model;
pub mod model_exchange;
pub mod outcome;
pub mod per_load;
pub mod snapshot;
pub mod table;
#[cfg(feature = "testing")]
pub mod testing;
pub mod units;
pub mod uri;
mod validate;
mod values;
pub mod variable;

pub use abi::Status;
pub use checks::{Checks, ParameterError};
pub use instance::{Instance, Interface};
pub use instance_core::Core;
pub use library::Fmu;
pub use logging::Log;
pub use memo::Memo;
pub use model::{Model, ModelInfo, StepFailure};
pub use model_exchange::{EventInfo, ModelExchange};
pub use per_load::PerLoad;
pub use table::{Field, Row, Table, VariableTable};
pub use variable::{EnumType, Getter, InitialDependencies, Kind, Rule, Setter, Variable};

/// Writes the `#[no_mangle]` functions of a version's `export_fmu!` list, one entry at a time:
/// `safe` entries as `extern "C" fn`, the others as `unsafe extern "C" fn` calling their `api`
/// function in an `unsafe` block.
#[doc(hidden)]
#[macro_export]
macro_rules! __c_exports {
    () => {};
    (safe $name:ident($($p:ident: $t:ty),*) -> $ret:ty => $call:expr; $($rest:tt)*) => {
        #[no_mangle]
        pub extern "C" fn $name($($p: $t),*) -> $ret {
            $call
        }
        $crate::__c_exports! { $($rest)* }
    };
    ($name:ident($($p:ident: $t:ty),*) $(-> $ret:ty)? => $call:expr; $($rest:tt)*) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($p: $t),*) $(-> $ret)? {
            unsafe { $call }
        }
        $crate::__c_exports! { $($rest)* }
    };
}
