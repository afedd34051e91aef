//! The FMI 3.0 layer, Model Exchange and Co-Simulation, over the version-neutral core (`fmu_core`).
//!
//! A model implements `fmu_core::Model` once; the fmi2 crate exports it as FMI 2.0, this crate
//! as FMI 3.0, from the same variable table, the same parameter checks, the same instance core
//! and the same FMU-state format, all the core's. What is FMI 3.0's own is here: the 75 C
//! functions of `fmi3Functions.h` ([`export_fmu!`], their arguments checked in [`api`]), the
//! state machines of Model Exchange and Co-Simulation as one table ([`state`]), the value references with `time` first
//! ([`dialect`]), the sink of the host's `fmi3LogMessageCallback` ([`logger`]), and the
//! modelDescription.xml of FMI 3.0 ([`description`]). The facts of the standard this layer
//! relies on are cited with their section of FMI 3.0.2 where they are used.
//!
//! Nothing here is global and mutable: every instance owns its data, so instances are
//! independent, also across threads.
//!
//! # What this layer takes from FMI 3.0.2
//! - 2.5: the FMU exports every function of `fmi3Functions.h`, also those of interface types
//!   and capabilities it lacks; those return fmi3Error after logging why (the standard's
//!   recommendation). Here: 56 functions do their work, 19 refuse with the capability named
//!   ([`state::Rule::Refused`]).
//! - 2.3.1: fmi3InstantiateScheduledExecution (and fmi3InstantiateModelExchange of a model
//!   without Model Exchange) return NULL after logging the reason; `instanceName` must not be empty or white space;
//!   `eventModeUsed = true` is an error without `hasEventMode`; `resourcePath` is a native path
//!   with a trailing separator, or NULL. After a call returned fmi3Error the FMU is in
//!   Terminated; after fmi3Fatal only fmi3FreeInstance is allowed.
//! - 2.3.1, 2.2.3 (logging): `loggingOn = false` switches the debug categories off. A call that
//!   does not return fmi3OK "must provide the reason by calling logMessage", so refusals, errors,
//!   discards and fatal errors are always reported, as in the FMI 2.0 layer; everything else
//!   follows loggingOn and fmi3SetDebugLogging. `#` in a message is doubled (its escape
//!   character for value references).
//! - 2.3.2: fmi3EnterInitializationMode carries tolerance, start and stop time (FMI 2.0's
//!   fmi2SetupExperiment is gone); fmi3Get* in Instantiated returns the start values; a step
//!   past `stopTime` is an error.
//! - 2.4.7.4: exactly one `independent` variable, `time`, a Float64 without start that fmi3Set*
//!   refuses; value references are unique over all types ([`dialect`]).
//! - 2.2.6.2: Enumerations are read and written with fmi3GetInt64 / fmi3SetInt64; `nValues`
//!   counts the values of all referenced variables (here one per scalar).
//! - 2.2.3 and 4.2.1: fmi3Discard means the FMU is in the same state as before the call, so
//!   fmi3DoStep returns it only for a step that changed nothing; `eventHandlingNeeded`,
//!   `terminateSimulation` and `earlyReturn` are false, `lastSuccessfulTime` the time reached.
//! - 4.2.1: in Step Mode only inputs and tunable parameters may be set. The rule that fmi3Get*
//!   may not follow fmi3Set* without an fmi3DoStep between binds the importer; these FMUs answer
//!   such a call with the values as they are.

pub mod api;
pub mod description;
pub mod dialect;
pub mod ffi;
pub mod logger;
pub mod state;
#[cfg(feature = "testing")]
pub mod testing;

/// The core, for the exporting crates' macro expansion.
#[doc(hidden)]
pub use fmu_core;

/// Exports the 75 FMI 3.0 functions for a model type: the 56 of Model Exchange and
/// Co-Simulation with their FMU state and partial derivatives, and the 19 of capabilities these
/// FMUs do not have, each refusing with its reason.
/// Invoke it once, in the `cdylib` crate of the FMI 3.0 FMU, and nowhere else.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        static FMU: $crate::fmu_core::Fmu<$model> = $crate::fmu_core::Fmu::identified_by($crate::api::token::<$model>);

        /// The library's destructor, as in the FMI 2.0 layer: frees the token and the variable
        /// table at `dlclose` unless an instance still uses them.
        #[cfg(target_os = "linux")]
        #[used]
        #[link_section = ".fini_array"]
        static FMI3_UNLOAD: extern "C" fn() = {
            extern "C" fn unload() {
                // SAFETY: at dlclose nothing of the library can be called any more; at exit,
                // `Fmu::unload` keeps what a live instance or a running instantiate uses.
                unsafe { $crate::fmu_core::api::unload::<$model>(&FMU) }
            }
            unload
        };

        mod fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::FMU;
            use ::std::ffi::{c_char, c_void};
            use $crate::api;
            use $crate::api::refused;
            use $crate::ffi::{
                Binary, Boolean, ClockUpdateCallback, DependencyKind, FmiString, FmuState,
                InstanceEnvironment, IntermediateUpdateCallback, IntervalQualifier,
                LogMessageCallback, PreemptionCallback, Status, ValueReference,
            };
            use $crate::fmu_core::api as shared;
            use $crate::state::Function as F;
            type M = $model;
            type I = *mut c_void;
            type Vr = *const ValueReference;

            // Each C function once, in the order of fmi3Functions.h: its name, parameters and
            // return type, then the function it calls.
            $crate::fmu_core::__c_exports! {
                safe fmi3GetVersion() -> *const c_char => api::get_version();
                fmi3SetDebugLogging(c: I, on: Boolean, n: usize, cats: *const FmiString) -> Status
                    => shared::set_debug_logging::<M>(F::SetDebugLogging, c, on != 0, n, cats);
                fmi3InstantiateModelExchange(
                    name: FmiString,
                    token: FmiString,
                    resources: FmiString,
                    _visible: Boolean,
                    logging_on: Boolean,
                    env: InstanceEnvironment,
                    log: LogMessageCallback
                ) -> I
                    => api::instantiate_model_exchange::<M>(&FMU, api::ModelExchangeArguments {
                        instance_name: name,
                        token,
                        resource_path: resources,
                        logging_on,
                        environment: env,
                        log_message: log,
                    });
                fmi3InstantiateCoSimulation(
                    name: FmiString,
                    token: FmiString,
                    resources: FmiString,
                    _visible: Boolean,
                    logging_on: Boolean,
                    event_mode_used: Boolean,
                    _early_return_allowed: Boolean,
                    intermediate: Vr,
                    n_intermediate: usize,
                    env: InstanceEnvironment,
                    log: LogMessageCallback,
                    _intermediate_update: IntermediateUpdateCallback
                ) -> I
                    => api::instantiate_co_simulation::<M>(&FMU, api::CoSimulationArguments {
                        instance_name: name,
                        token,
                        resource_path: resources,
                        logging_on,
                        event_mode_used,
                        intermediate,
                        n_intermediate,
                        environment: env,
                        log_message: log,
                    });
                fmi3InstantiateScheduledExecution(
                    name: FmiString,
                    _token: FmiString,
                    _resources: FmiString,
                    _visible: Boolean,
                    logging_on: Boolean,
                    env: InstanceEnvironment,
                    log: LogMessageCallback,
                    _clock_update: ClockUpdateCallback,
                    _lock: PreemptionCallback,
                    _unlock: PreemptionCallback
                ) -> I
                    => api::instantiate_other::<M>("fmi3InstantiateScheduledExecution", name, env, log, logging_on);
                fmi3FreeInstance(c: I) => shared::free_instance::<M>(c);
                fmi3EnterInitializationMode(
                    c: I,
                    tol_defined: Boolean,
                    tol: f64,
                    start: f64,
                    stop_defined: Boolean,
                    stop: f64
                ) -> Status
                    => api::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop);
                fmi3ExitInitializationMode(c: I) -> Status
                    => shared::exit_initialization_mode::<M>(F::ExitInitializationMode, c);
                fmi3EnterEventMode(c: I) -> Status => api::enter_event_mode::<M>(c);
                fmi3Terminate(c: I) -> Status => shared::terminate::<M>(F::Terminate, c);
                fmi3Reset(c: I) -> Status => shared::reset::<M>(F::Reset, c);
                fmi3GetFloat32(c: I, vr: Vr, n_vr: usize, v: *mut f32, n: usize) -> Status
                    => api::get_none::<M, f32>(F::GetFloat32, "Float32", c, vr, n_vr, v, n);
                fmi3GetFloat64(c: I, vr: Vr, n_vr: usize, v: *mut f64, n: usize) -> Status
                    => api::get_float64::<M>(c, vr, n_vr, v, n);
                fmi3GetInt8(c: I, vr: Vr, n_vr: usize, v: *mut i8, n: usize) -> Status
                    => api::get_none::<M, i8>(F::GetInt8, "Int8", c, vr, n_vr, v, n);
                fmi3GetUInt8(c: I, vr: Vr, n_vr: usize, v: *mut u8, n: usize) -> Status
                    => api::get_none::<M, u8>(F::GetUInt8, "UInt8", c, vr, n_vr, v, n);
                fmi3GetInt16(c: I, vr: Vr, n_vr: usize, v: *mut i16, n: usize) -> Status
                    => api::get_none::<M, i16>(F::GetInt16, "Int16", c, vr, n_vr, v, n);
                fmi3GetUInt16(c: I, vr: Vr, n_vr: usize, v: *mut u16, n: usize) -> Status
                    => api::get_none::<M, u16>(F::GetUInt16, "UInt16", c, vr, n_vr, v, n);
                fmi3GetInt32(c: I, vr: Vr, n_vr: usize, v: *mut i32, n: usize) -> Status
                    => api::get_int32::<M>(c, vr, n_vr, v, n);
                fmi3GetUInt32(c: I, vr: Vr, n_vr: usize, v: *mut u32, n: usize) -> Status
                    => api::get_none::<M, u32>(F::GetUInt32, "UInt32", c, vr, n_vr, v, n);
                fmi3GetInt64(c: I, vr: Vr, n_vr: usize, v: *mut i64, n: usize) -> Status
                    => api::get_int64::<M>(c, vr, n_vr, v, n);
                fmi3GetUInt64(c: I, vr: Vr, n_vr: usize, v: *mut u64, n: usize) -> Status
                    => api::get_none::<M, u64>(F::GetUInt64, "UInt64", c, vr, n_vr, v, n);
                fmi3GetBoolean(c: I, vr: Vr, n_vr: usize, v: *mut Boolean, n: usize) -> Status
                    => api::get_boolean::<M>(c, vr, n_vr, v, n);
                fmi3GetString(c: I, vr: Vr, n_vr: usize, v: *mut FmiString, n: usize) -> Status
                    => api::get_string::<M>(c, vr, n_vr, v, n);
                fmi3GetBinary(c: I, vr: Vr, n_vr: usize, sizes: *mut usize, v: *mut Binary, n: usize) -> Status
                    => api::get_binary::<M>(c, vr, n_vr, sizes, v, n);
                fmi3GetClock(c: I, _vr: Vr, _n_vr: usize, _v: *mut Boolean) -> Status
                    => refused::<M>(c, F::GetClock);
                fmi3SetFloat32(c: I, vr: Vr, n_vr: usize, v: *const f32, n: usize) -> Status
                    => api::set_none::<M, f32>(F::SetFloat32, "Float32", c, vr, n_vr, v, n);
                fmi3SetFloat64(c: I, vr: Vr, n_vr: usize, v: *const f64, n: usize) -> Status
                    => api::set_float64::<M>(c, vr, n_vr, v, n);
                fmi3SetInt8(c: I, vr: Vr, n_vr: usize, v: *const i8, n: usize) -> Status
                    => api::set_none::<M, i8>(F::SetInt8, "Int8", c, vr, n_vr, v, n);
                fmi3SetUInt8(c: I, vr: Vr, n_vr: usize, v: *const u8, n: usize) -> Status
                    => api::set_none::<M, u8>(F::SetUInt8, "UInt8", c, vr, n_vr, v, n);
                fmi3SetInt16(c: I, vr: Vr, n_vr: usize, v: *const i16, n: usize) -> Status
                    => api::set_none::<M, i16>(F::SetInt16, "Int16", c, vr, n_vr, v, n);
                fmi3SetUInt16(c: I, vr: Vr, n_vr: usize, v: *const u16, n: usize) -> Status
                    => api::set_none::<M, u16>(F::SetUInt16, "UInt16", c, vr, n_vr, v, n);
                fmi3SetInt32(c: I, vr: Vr, n_vr: usize, v: *const i32, n: usize) -> Status
                    => api::set_int32::<M>(c, vr, n_vr, v, n);
                fmi3SetUInt32(c: I, vr: Vr, n_vr: usize, v: *const u32, n: usize) -> Status
                    => api::set_none::<M, u32>(F::SetUInt32, "UInt32", c, vr, n_vr, v, n);
                fmi3SetInt64(c: I, vr: Vr, n_vr: usize, v: *const i64, n: usize) -> Status
                    => api::set_int64::<M>(c, vr, n_vr, v, n);
                fmi3SetUInt64(c: I, vr: Vr, n_vr: usize, v: *const u64, n: usize) -> Status
                    => api::set_none::<M, u64>(F::SetUInt64, "UInt64", c, vr, n_vr, v, n);
                fmi3SetBoolean(c: I, vr: Vr, n_vr: usize, v: *const Boolean, n: usize) -> Status
                    => api::set_boolean::<M>(c, vr, n_vr, v, n);
                fmi3SetString(c: I, vr: Vr, n_vr: usize, v: *const FmiString, n: usize) -> Status
                    => api::set_string::<M>(c, vr, n_vr, v, n);
                fmi3SetBinary(c: I, vr: Vr, n_vr: usize, sizes: *const usize, v: *const Binary, n: usize) -> Status
                    => api::set_binary::<M>(c, vr, n_vr, sizes, v, n);
                fmi3SetClock(c: I, _vr: Vr, _n_vr: usize, _v: *const Boolean) -> Status
                    => refused::<M>(c, F::SetClock);
                fmi3GetNumberOfVariableDependencies(c: I, _vr: ValueReference, _n: *mut usize) -> Status
                    => refused::<M>(c, F::GetNumberOfVariableDependencies);
                fmi3GetVariableDependencies(
                    c: I,
                    _dependent: ValueReference,
                    _element_of_dependent: *mut usize,
                    _independents: *mut ValueReference,
                    _element_of_independents: *mut usize,
                    _kinds: *mut DependencyKind,
                    _n: usize
                ) -> Status
                    => refused::<M>(c, F::GetVariableDependencies);
                fmi3GetFMUState(c: I, s: *mut FmuState) -> Status
                    => api::get_fmu_state::<M>(F::GetFmuState, c, s);
                fmi3SetFMUState(c: I, s: FmuState) -> Status
                    => api::set_fmu_state::<M>(F::SetFmuState, c, s);
                fmi3FreeFMUState(c: I, s: *mut FmuState) -> Status
                    => api::free_fmu_state::<M>(F::FreeFmuState, c, s);
                fmi3SerializedFMUStateSize(c: I, s: FmuState, size: *mut usize) -> Status
                    => api::serialized_fmu_state_size::<M>(F::SerializedFmuStateSize, c, s, size);
                fmi3SerializeFMUState(c: I, s: FmuState, bytes: *mut u8, size: usize) -> Status
                    => api::serialize_fmu_state::<M>(F::SerializeFmuState, c, s, bytes.cast(), size);
                fmi3DeserializeFMUState(c: I, bytes: *const u8, size: usize, s: *mut FmuState) -> Status
                    => api::deserialize_fmu_state::<M>(F::DeserializeFmuState, c, bytes.cast(), size, s);
                fmi3GetDirectionalDerivative(
                    c: I,
                    unknowns: Vr,
                    n_unknowns: usize,
                    knowns: Vr,
                    n_knowns: usize,
                    seed: *const f64,
                    n_seed: usize,
                    sensitivity: *mut f64,
                    n_sensitivity: usize
                ) -> Status
                    => api::get_directional_derivative::<M>(c, api::Jacobian {
                        unknowns: (unknowns, n_unknowns),
                        knowns: (knowns, n_knowns),
                        seed: (seed, n_seed),
                        sensitivity: (sensitivity, n_sensitivity),
                    });
                fmi3GetAdjointDerivative(
                    c: I,
                    unknowns: Vr,
                    n_unknowns: usize,
                    knowns: Vr,
                    n_knowns: usize,
                    seed: *const f64,
                    n_seed: usize,
                    sensitivity: *mut f64,
                    n_sensitivity: usize
                ) -> Status
                    => api::get_adjoint_derivative::<M>(c, api::Jacobian {
                        unknowns: (unknowns, n_unknowns),
                        knowns: (knowns, n_knowns),
                        seed: (seed, n_seed),
                        sensitivity: (sensitivity, n_sensitivity),
                    });
                fmi3EnterConfigurationMode(c: I) -> Status => refused::<M>(c, F::EnterConfigurationMode);
                fmi3ExitConfigurationMode(c: I) -> Status => refused::<M>(c, F::ExitConfigurationMode);
                fmi3GetIntervalDecimal(c: I, _vr: Vr, _n: usize, _intervals: *mut f64, _q: *mut IntervalQualifier) -> Status
                    => refused::<M>(c, F::GetIntervalDecimal);
                fmi3GetIntervalFraction(
                    c: I,
                    _vr: Vr,
                    _n: usize,
                    _counters: *mut u64,
                    _resolutions: *mut u64,
                    _q: *mut IntervalQualifier
                ) -> Status
                    => refused::<M>(c, F::GetIntervalFraction);
                fmi3GetShiftDecimal(c: I, _vr: Vr, _n: usize, _shifts: *mut f64) -> Status
                    => refused::<M>(c, F::GetShiftDecimal);
                fmi3GetShiftFraction(c: I, _vr: Vr, _n: usize, _counters: *mut u64, _resolutions: *mut u64) -> Status
                    => refused::<M>(c, F::GetShiftFraction);
                fmi3SetIntervalDecimal(c: I, _vr: Vr, _n: usize, _intervals: *const f64) -> Status
                    => refused::<M>(c, F::SetIntervalDecimal);
                fmi3SetIntervalFraction(c: I, _vr: Vr, _n: usize, _counters: *const u64, _resolutions: *const u64) -> Status
                    => refused::<M>(c, F::SetIntervalFraction);
                fmi3SetShiftDecimal(c: I, _vr: Vr, _n: usize, _shifts: *const f64) -> Status
                    => refused::<M>(c, F::SetShiftDecimal);
                fmi3SetShiftFraction(c: I, _vr: Vr, _n: usize, _counters: *const u64, _resolutions: *const u64) -> Status
                    => refused::<M>(c, F::SetShiftFraction);
                fmi3EvaluateDiscreteStates(c: I) -> Status => refused::<M>(c, F::EvaluateDiscreteStates);
                fmi3UpdateDiscreteStates(
                    c: I,
                    discrete_states_need_update: *mut Boolean,
                    terminate_simulation: *mut Boolean,
                    nominals_changed: *mut Boolean,
                    values_changed: *mut Boolean,
                    next_event_time_defined: *mut Boolean,
                    next_event_time: *mut f64
                ) -> Status
                    => api::update_discrete_states::<M>(c, api::DiscreteStatesOut {
                        need_update: discrete_states_need_update,
                        terminate: terminate_simulation,
                        nominals_changed,
                        values_changed,
                        next_defined: next_event_time_defined,
                        next_time: next_event_time,
                    });
                fmi3EnterContinuousTimeMode(c: I) -> Status => api::enter_continuous_time_mode::<M>(c);
                fmi3CompletedIntegratorStep(
                    c: I,
                    no_set_fmu_state_prior: Boolean,
                    enter_event_mode: *mut Boolean,
                    terminate_simulation: *mut Boolean
                ) -> Status
                    => api::completed_integrator_step::<M>(c, no_set_fmu_state_prior, enter_event_mode, terminate_simulation);
                fmi3SetTime(c: I, time: f64) -> Status => api::set_time::<M>(c, time);
                fmi3SetContinuousStates(c: I, x: *const f64, n: usize) -> Status
                    => api::set_continuous_states::<M>(c, x, n);
                fmi3GetContinuousStateDerivatives(c: I, dx: *mut f64, n: usize) -> Status
                    => api::get_continuous_state_derivatives::<M>(c, dx, n);
                fmi3GetEventIndicators(c: I, z: *mut f64, n: usize) -> Status
                    => api::get_event_indicators::<M>(c, z, n);
                fmi3GetContinuousStates(c: I, x: *mut f64, n: usize) -> Status
                    => api::get_continuous_states::<M>(c, x, n);
                fmi3GetNominalsOfContinuousStates(c: I, nominals: *mut f64, n: usize) -> Status
                    => api::get_nominals_of_continuous_states::<M>(c, nominals, n);
                fmi3GetNumberOfEventIndicators(c: I, n: *mut usize) -> Status
                    => api::get_number_of_event_indicators::<M>(c, n);
                fmi3GetNumberOfContinuousStates(c: I, n: *mut usize) -> Status
                    => api::get_number_of_continuous_states::<M>(c, n);
                fmi3EnterStepMode(c: I) -> Status => refused::<M>(c, F::EnterStepMode);
                fmi3GetOutputDerivatives(
                    c: I,
                    _vr: Vr,
                    _n_vr: usize,
                    _orders: *const i32,
                    _values: *mut f64,
                    _n: usize
                ) -> Status
                    => refused::<M>(c, F::GetOutputDerivatives);
                fmi3DoStep(
                    c: I,
                    t: f64,
                    h: f64,
                    no_prior: Boolean,
                    event: *mut Boolean,
                    terminate: *mut Boolean,
                    early: *mut Boolean,
                    reached: *mut f64
                ) -> Status
                    => api::do_step::<M>(c, t, h, no_prior, event, terminate, early, reached);
                fmi3ActivateModelPartition(c: I, _clock: ValueReference, _time: f64) -> Status
                    => refused::<M>(c, F::ActivateModelPartition);
            }
        }
    };
}
