//! The FMI 2.0 Co-Simulation and Model Exchange layer over the version-neutral core (`fmu_core`).
//!
//! A model implements `fmu_core::Model` once; this crate exports it as FMI 2.0: the 44 C
//! functions ([`export_fmu!`], their arguments checked in [`api`]), the state machine of FMI
//! 2.0.4 section 4.2.4 ([`state`]), the numbering of value references ([`dialect`]), the sink
//! of the host's `fmi2CallbackLogger` ([`logger`]), and the modelDescription.xml and
//! documentation ([`description`]). The instance, its checks, the logger, the FMU-state format
//! and the guard are the core's, shared with the FMI 3.0 layer.

pub mod api;
pub mod description;
pub mod dialect;
pub mod ffi;
pub mod logger;
pub mod state;
#[cfg(feature = "testing")]
pub mod testing;

/// The core, for the exporting crates' macro expansion and for the tests of this layer.
#[doc(hidden)]
pub use fmu_core;
pub use fmu_core::{Fmu, Instance, Model, Status};

/// Exports the 44 FMI 2.0 functions for a model type: the 25 common ones, the 9 of Co-Simulation
/// and the 10 of Model Exchange (all of them whatever the model offers: a function of an
/// interface the model lacks refuses). Invoke it once, in the
/// `cdylib` crate of the FMU, and nowhere else: two sets of exports cannot share a binary.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        static FMU: $crate::fmu_core::Fmu<$model> =
            $crate::fmu_core::Fmu::identified_by($crate::description::guid::<$model>);

        /// The library's destructor, run by the dynamic loader when the library is unloaded
        /// (`dlclose`) and at process exit: frees the GUID and the variable table, which a
        /// `static` would otherwise keep for good, so a master that loads the FMU for every run
        /// loses nothing per load.
        #[cfg(target_os = "linux")]
        #[used]
        #[link_section = ".fini_array"]
        static FMI2_UNLOAD: extern "C" fn() = {
            extern "C" fn unload() {
                // SAFETY: at dlclose nothing of the library can be called any more; at exit,
                // `Fmu::unload` keeps what a live instance or a running fmi2Instantiate uses.
                unsafe { $crate::api::unload::<$model>(&FMU) }
            }
            unload
        };

        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::FMU;
            use ::std::ffi::{c_char, c_int};
            use $crate::api;
            use $crate::state::Function;
            use $crate::ffi::{
                Boolean, CallbackFunctions, Component, EventInfo, FmiString, FmuState, Status, ValueReference,
            };
            type M = $model;
            type Vr = *const ValueReference;

            // Each C function once, in the order of the standard's header: its name, parameters
            // and return type, then the function of `api` it calls. `safe` marks the two that
            // take no pointer.
            $crate::fmu_core::__c_exports! {
                safe fmi2GetTypesPlatform() -> *const c_char => api::get_types_platform();
                safe fmi2GetVersion() -> *const c_char => api::get_version();
                fmi2SetDebugLogging(c: Component, on: Boolean, n: usize, cats: *const FmiString) -> Status
                    => api::set_debug_logging::<M>(Function::SetDebugLogging, c, on, n, cats);
                fmi2Instantiate(
                    name: FmiString,
                    fmu_type: c_int,
                    guid: FmiString,
                    resources: FmiString,
                    functions: *const CallbackFunctions,
                    visible: Boolean,
                    logging_on: Boolean
                ) -> Component
                    => api::instantiate::<M>(
                        &FMU, name, fmu_type, guid, resources, functions, visible, logging_on,
                    );
                fmi2FreeInstance(c: Component) => api::free_instance::<M>(c);
                fmi2SetupExperiment(
                    c: Component,
                    tol_defined: Boolean,
                    tol: f64,
                    start: f64,
                    stop_defined: Boolean,
                    stop: f64
                ) -> Status
                    => api::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop);
                fmi2EnterInitializationMode(c: Component) -> Status => api::enter_initialization_mode::<M>(c);
                fmi2ExitInitializationMode(c: Component) -> Status => api::exit_initialization_mode::<M>(Function::ExitInitializationMode, c);
                fmi2Terminate(c: Component) -> Status => api::terminate::<M>(Function::Terminate, c);
                fmi2Reset(c: Component) -> Status => api::reset::<M>(Function::Reset, c);
                fmi2GetReal(c: Component, vr: Vr, n: usize, v: *mut f64) -> Status
                    => api::get_real::<M>(c, vr, n, v);
                fmi2GetInteger(c: Component, vr: Vr, n: usize, v: *mut c_int) -> Status
                    => api::get_integer::<M>(c, vr, n, v);
                fmi2GetBoolean(c: Component, vr: Vr, n: usize, v: *mut Boolean) -> Status
                    => api::get_boolean::<M>(c, vr, n, v);
                fmi2GetString(c: Component, vr: Vr, n: usize, v: *mut FmiString) -> Status
                    => api::get_string::<M>(c, vr, n, v);
                fmi2SetReal(c: Component, vr: Vr, n: usize, v: *const f64) -> Status
                    => api::set_real::<M>(c, vr, n, v);
                fmi2SetInteger(c: Component, vr: Vr, n: usize, v: *const c_int) -> Status
                    => api::set_integer::<M>(c, vr, n, v);
                fmi2SetBoolean(c: Component, vr: Vr, n: usize, v: *const Boolean) -> Status
                    => api::set_boolean::<M>(c, vr, n, v);
                fmi2SetString(c: Component, vr: Vr, n: usize, v: *const FmiString) -> Status
                    => api::set_string::<M>(c, vr, n, v);
                fmi2GetFMUstate(c: Component, s: *mut FmuState) -> Status => api::get_fmu_state::<M>(Function::GetFmuState, c, s);
                fmi2SetFMUstate(c: Component, s: FmuState) -> Status => api::set_fmu_state::<M>(Function::SetFmuState, c, s);
                fmi2FreeFMUstate(c: Component, s: *mut FmuState) -> Status => api::free_fmu_state::<M>(Function::FreeFmuState, c, s);
                fmi2SerializedFMUstateSize(c: Component, s: FmuState, size: *mut usize) -> Status
                    => api::serialized_fmu_state_size::<M>(Function::SerializedFmuStateSize, c, s, size);
                fmi2SerializeFMUstate(c: Component, s: FmuState, bytes: *mut c_char, size: usize) -> Status
                    => api::serialize_fmu_state::<M>(Function::SerializeFmuState, c, s, bytes, size);
                fmi2DeSerializeFMUstate(c: Component, bytes: *const c_char, size: usize, s: *mut FmuState)
                    -> Status
                    => api::deserialize_fmu_state::<M>(Function::DeSerializeFmuState, c, bytes, size, s);
                fmi2GetDirectionalDerivative(
                    c: Component,
                    unknowns: Vr,
                    n_unknowns: usize,
                    knowns: Vr,
                    n_knowns: usize,
                    dv_known: *const f64,
                    dv_unknown: *mut f64
                ) -> Status
                    => api::get_directional_derivative::<M>(c, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown);
                fmi2EnterEventMode(c: Component) -> Status => api::enter_event_mode::<M>(c);
                fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> Status
                    => api::new_discrete_states::<M>(c, info);
                fmi2EnterContinuousTimeMode(c: Component) -> Status => api::enter_continuous_time_mode::<M>(c);
                fmi2CompletedIntegratorStep(
                    c: Component,
                    no_prior: Boolean,
                    enter_event_mode: *mut Boolean,
                    terminate: *mut Boolean
                ) -> Status
                    => api::completed_integrator_step::<M>(c, no_prior, enter_event_mode, terminate);
                fmi2SetTime(c: Component, t: f64) -> Status => api::set_time::<M>(c, t);
                fmi2SetContinuousStates(c: Component, x: *const f64, nx: usize) -> Status
                    => api::set_continuous_states::<M>(c, x, nx);
                fmi2GetDerivatives(c: Component, dx: *mut f64, nx: usize) -> Status
                    => api::get_derivatives::<M>(c, dx, nx);
                fmi2GetEventIndicators(c: Component, z: *mut f64, ni: usize) -> Status
                    => api::get_event_indicators::<M>(c, z, ni);
                fmi2GetContinuousStates(c: Component, x: *mut f64, nx: usize) -> Status
                    => api::get_continuous_states::<M>(c, x, nx);
                fmi2GetNominalsOfContinuousStates(c: Component, x: *mut f64, nx: usize) -> Status
                    => api::get_nominals_of_continuous_states::<M>(c, x, nx);
                fmi2SetRealInputDerivatives(
                    c: Component,
                    _vr: Vr,
                    _n: usize,
                    _order: *const c_int,
                    _value: *const f64
                ) -> Status
                    => api::set_real_input_derivatives::<M>(c);
                fmi2GetRealOutputDerivatives(
                    c: Component,
                    _vr: Vr,
                    _n: usize,
                    _order: *const c_int,
                    _value: *mut f64
                ) -> Status
                    => api::get_real_output_derivatives::<M>(c);
                fmi2DoStep(c: Component, t: f64, h: f64, no_prior: Boolean) -> Status
                    => api::do_step::<M>(c, t, h, no_prior);
                fmi2CancelStep(c: Component) -> Status => api::cancel_step::<M>(c);
                fmi2GetStatus(c: Component, kind: c_int, v: *mut Status) -> Status
                    => api::get_status::<M>(c, kind, v);
                fmi2GetRealStatus(c: Component, kind: c_int, v: *mut f64) -> Status
                    => api::get_real_status::<M>(c, kind, v);
                fmi2GetIntegerStatus(c: Component, kind: c_int, v: *mut c_int) -> Status
                    => api::get_integer_status::<M>(c, kind, v);
                fmi2GetBooleanStatus(c: Component, kind: c_int, v: *mut Boolean) -> Status
                    => api::get_boolean_status::<M>(c, kind, v);
                fmi2GetStringStatus(c: Component, kind: c_int, v: *mut FmiString) -> Status
                    => api::get_string_status::<M>(c, kind, v);
            }
        }
    };
}
