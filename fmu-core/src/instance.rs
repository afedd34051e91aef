//! One FMU instance (`fmi2Component`, `fmi3Instance`) and the operations that move it through its states.
//!
//! The instance holds its core, logger and GUID; its methods set up, initialize, step,
//! terminate and reset it, set its debug logging, and save and restore its core. Its methods
//! that get and set values are in `values.rs`; the C functions of each version check pointers
//! and convert, then call these.

use crate::abi::Status;
use crate::call::{Call, State};
use crate::instance_core::Core;
use crate::library::FmuUse;
use crate::logging::Log;
use crate::validate::{join, validate};
use crate::{Model, StepFailure};

pub use crate::outcome::{Failure, Outcome};

/// A text that only libraries built with the `idle` feature contain: packaging looks for it, so
/// that an idle library is never packaged as a normal FMU, nor a normal one as idle.
pub const IDLE_MARKER: &str = "fmi2-idle-build: fmi2DoStep advances the time and computes nothing";

/// A 64-bit FNV-1a hash, to give each model type its own tag in instance and state memory.
pub(crate) const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    h
}

/// The interface type an instance was made for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation: the FMU integrates itself in steps.
    CoSimulation,
    /// Model Exchange: the master integrates the continuous states.
    ModelExchange,
}

/// An instance as handed to the host (`fmi2Component`).
///
/// The first field is a tag derived from the model identifier: a pointer that is not a live
/// instance of this model (a freed one, one of another FMU) is refused in most cases instead of
/// being used.
#[repr(C)]
pub struct Instance<M: Model> {
    tag: u64,
    guid: &'static str,
    pub(crate) log: Log,
    pub(crate) core: Core<M>,
    /// For an instance made by fmi2Instantiate: its use of the library's per-load data.
    fmu_use: Option<FmuUse>,
    /// The interface type it was made for (not part of an FMU state: a state restores into an
    /// instance of the same interface only).
    pub(crate) interface: Interface,
}

impl<M: Model> Instance<M> {
    pub(crate) const TAG: u64 = fnv1a(M::INFO.model_identifier.as_bytes());

    /// A new instance in state Instantiated.
    pub fn new(guid: &'static str, log: Log) -> Self {
        Instance {
            tag: Self::TAG,
            guid,
            log,
            core: Core::fresh(),
            fmu_use: None,
            interface: Interface::CoSimulation,
        }
    }

    /// The instance made for Model Exchange instead of Co-Simulation.
    pub fn for_model_exchange(mut self) -> Self {
        self.interface = Interface::ModelExchange;
        self
    }

    /// The interface type the instance was made for.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// As `new`, holding `fmu_use` until the instance is dropped (fmi2Instantiate and
    /// fmi3InstantiateCoSimulation make their instances so).
    pub fn holding(guid: &'static str, log: Log, fmu_use: FmuUse) -> Self {
        Instance {
            fmu_use: Some(fmu_use),
            ..Self::new(guid, log)
        }
    }

    /// Whether the tag identifies a live instance of `M`.
    pub(crate) fn tag_is_valid(&self) -> bool {
        self.tag == Self::TAG
    }

    /// Clears the tag before the memory is released.
    pub(crate) fn invalidate(&mut self) {
        self.tag = 0;
    }

    /// The GUID this instance was created for.
    pub fn guid(&self) -> &'static str {
        self.guid
    }

    /// The instance's state and model.
    pub fn core(&self) -> &Core<M> {
        &self.core
    }

    /// The logger.
    pub fn log(&self) -> &Log {
        &self.log
    }

    /// Refuses `function` (of either layer's table) unless its state machine allows it now.
    pub fn check_call(&self, function: impl Call) -> Outcome {
        if function.allowed_in(self.core.state) {
            Ok(())
        } else {
            Err(Failure::refused(format!(
                "illegal call sequence in state {}",
                function.state_name(self.core.state)
            )))
        }
    }

    /// In initialization mode, computes the outputs from the current parameters and inputs if
    /// they changed since the last computation.
    pub(crate) fn refresh_initial_outputs(&mut self) {
        if self.core.state != State::InitializationMode || !self.core.outputs_stale {
            return;
        }
        self.core.outputs_stale = false;
        let core = &mut self.core;
        let result = match validate(&core.model) {
            Ok(()) => core.model.initialize(core.start_time, &self.log),
            Err(errors) => Err(join(&errors)),
        };
        core.outputs_ready = result.is_ok();
        if let Err(e) = result {
            self.log.warning(&format!(
                "initial outputs not computed, they keep their previous values: {e}"
            ));
        }
    }

    /// In initialization mode, the model at the current start values, parameters and inputs,
    /// for the Model Exchange reads allowed there (states, derivatives, event indicators): the
    /// initialization [`Instance::refresh_initial_outputs`] does, kept only if it succeeds, so
    /// that a refused read changes nothing. Outside initialization mode the model is current.
    pub(crate) fn initial_model(&mut self) -> Outcome {
        if self.core.state != State::InitializationMode {
            return Ok(());
        }
        let core = &mut self.core;
        if core.outputs_stale {
            let mut model = core.model.clone();
            validate(&model)
                .map_err(|errors| Failure::refused(format!("invalid parameters: {}", join(&errors))))?;
            model
                .initialize(core.start_time, &self.log)
                .map_err(|e| Failure::refused(format!("initialization failed: {e}")))?;
            core.model = model;
            core.outputs_stale = false;
            core.outputs_ready = true;
        }
        if core.outputs_ready {
            Ok(())
        } else {
            Err(Failure::refused(
                "the initial state is not computed: the parameters were invalid when last read",
            ))
        }
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return Err(Failure::refused(format!(
                "startTime = {start} is not a finite number"
            )));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(Failure::refused(format!(
                    "stopTime = {stop} must be finite and >= startTime = {start}"
                )));
            }
        }
        if let Some(tol) = tolerance {
            self.log.event(&format!(
                "tolerance {tol} ignored: the model computes with fixed steps, not to a tolerance"
            ));
        }
        self.core.start_time = start;
        self.core.time = start;
        self.core.last_successful_time = start;
        self.core.stop_time = stop;
        self.core.outputs_stale = true;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.core.state = State::InitializationMode;
        self.core.outputs_stale = true;
        Ok(())
    }

    /// fmi2ExitInitializationMode: validates the parameters and computes the initial state.
    /// Invalid parameters are refused and the instance stays in initialization mode, so the
    /// host can correct them and call again.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let core = &mut self.core;
        validate(&core.model)
            .map_err(|errors| Failure::refused(format!("invalid parameters: {}", join(&errors))))?;
        if core.outputs_stale || !core.outputs_ready {
            core.model
                .initialize(core.start_time, &self.log)
                .map_err(|e| Failure::refused(format!("initialization failed: {e}")))?;
        }
        core.outputs_stale = false;
        core.outputs_ready = false;
        core.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        core.time = core.start_time;
        core.last_successful_time = core.start_time;
        self.log.event(&format!("initialized at t = {}", core.start_time));
        Ok(())
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        let core = &mut self.core;
        if !t.is_finite() {
            return Err(Failure::refused(format!(
                "currentCommunicationPoint = {t} is not a finite number"
            )));
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(Failure::refused(format!(
                "communicationStepSize = {h} is invalid: must be a finite number > 0"
            )));
        }
        if (t - core.time).abs() > facts::same_instant_tolerance(core.time) {
            return Err(Failure::refused(format!(
                "currentCommunicationPoint = {t} does not match the FMU's time {}",
                core.time
            )));
        }
        if let Some(stop) = core.stop_time {
            if t + h > stop + facts::same_instant_tolerance(stop) {
                return Err(Failure::refused(format!(
                    "a step to t = {} goes past stopTime = {stop}",
                    t + h
                )));
            }
        }
        #[cfg(not(feature = "idle"))]
        let stepped = core.model.do_step(t, h, &self.log);
        // The benchmarks' idle build: the same checks and time keeping, no model work.
        #[cfg(feature = "idle")]
        let stepped: Result<(), StepFailure> = {
            // Referenced so that the marker is in every idle library (see IDLE_MARKER).
            std::hint::black_box(IDLE_MARKER.as_ptr());
            Ok(())
        };
        match stepped {
            Ok(()) => {
                core.time = t + h;
                core.last_successful_time = core.time;
                Ok(())
            }
            Err(StepFailure::Discard { reached, message }) => {
                core.state = State::StepFailed;
                core.time = reached;
                core.last_successful_time = reached;
                Err(Failure {
                    status: Status::Discard,
                    message,
                })
            }
            Err(StepFailure::Error { message }) => {
                core.state = State::Error;
                Err(Failure {
                    status: Status::Error,
                    message,
                })
            }
        }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Outcome {
        self.core.state = State::Terminated;
        Ok(())
    }

    /// fmi2Reset: back to Instantiated with every variable at its start value.
    pub fn reset(&mut self) -> Outcome {
        self.core = Core::fresh();
        Ok(())
    }

    /// fmi2SetDebugLogging. Unknown category names are refused and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome {
        let mut mask = 0u32;
        for name in categories {
            let i = crate::logging::CATEGORIES
                .iter()
                .position(|c| c.0 == *name)
                .ok_or_else(|| {
                    format!(
                        "unknown log category \"{name}\" (known: {})",
                        crate::logging::CATEGORIES.map(|c| c.0).join(", ")
                    )
                })?;
            mask |= 1 << i;
        }
        // FMI 2.0.4, 2.1.5: loggingOn = false switches debug logging off; loggingOn = true
        // with categories outputs "only debug messages according to the categories argument".
        self.log.logging_on = on;
        if on {
            self.log.enabled = if categories.is_empty() {
                crate::logging::ALL_CATEGORIES
            } else {
                mask
            };
        }
        Ok(())
    }

    /// The current core, to save as an FMU state.
    pub fn save(&self) -> Core<M> {
        self.core.clone()
    }

    /// Restores a saved core.
    pub fn restore(&mut self, core: &Core<M>) {
        self.core = core.clone();
    }

    /// Moves the core to `state`: for the FMI 3.0 layer, whose fmi3DoStep maps a step that
    /// changed nothing back to a completed one, and for the guard's fatal state.
    pub fn set_state(&mut self, state: State) {
        self.core.state = state;
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> f64 {
        self.core.last_successful_time
    }
}
