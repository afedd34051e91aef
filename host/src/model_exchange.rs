//! Model Exchange as both FMI versions offer it alike: what an event update and a completed
//! integrator step report, and the trait [`ModelExchange`] through which the host's programs
//! drive an ME instance of either version with one code (FMI 2.0's `fmi2NewDiscreteStates` is
//! FMI 3.0's `fmi3UpdateDiscreteStates`, `fmi2GetDerivatives` its
//! `fmi3GetContinuousStateDerivatives`).

use crate::{Error, Result, Slave};

/// What an event update (`fmi2NewDiscreteStates`, `fmi3UpdateDiscreteStates`) reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventUpdate {
    /// `newDiscreteStatesNeeded` / `discreteStatesNeedUpdate`: another update is due.
    pub discrete_states_need_update: bool,
    /// `terminateSimulation`.
    pub terminate_simulation: bool,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_changed: bool,
    /// `valuesOfContinuousStatesChanged`.
    pub values_changed: bool,
    /// `nextEventTime` when `nextEventTimeDefined`.
    pub next_event_time: Option<f64>,
}

/// What a completed integrator step (`CompletedIntegratorStep`) reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepEnd {
    /// `enterEventMode`: the FMU asks for an event (a step event).
    pub enter_event_mode: bool,
    /// `terminateSimulation`.
    pub terminate_simulation: bool,
}

/// An ME instance of either version. It is a [`Slave`] too, for the calls both interfaces
/// share (values, FMU states, initialization, terminate, reset); its `do_step` the FMU refuses.
pub trait ModelExchange: Slave {
    /// The number of continuous states.
    fn number_of_continuous_states(&mut self) -> Result<usize>;
    /// The number of event indicators.
    fn number_of_event_indicators(&mut self) -> Result<usize>;
    /// `EnterEventMode`.
    fn enter_event_mode(&mut self) -> Result<()>;
    /// `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates`.
    fn update_discrete_states(&mut self) -> Result<EventUpdate>;
    /// `EnterContinuousTimeMode`.
    fn enter_continuous_time_mode(&mut self) -> Result<()>;
    /// `CompletedIntegratorStep`.
    fn completed_integrator_step(&mut self, no_set_fmu_state_prior: bool) -> Result<StepEnd>;
    /// `SetTime`.
    fn set_time(&mut self, time: f64) -> Result<()>;
    /// `SetContinuousStates`.
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<()>;
    /// `GetContinuousStates` into `x`.
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<()>;
    /// `fmi2GetDerivatives` / `fmi3GetContinuousStateDerivatives` into `dx`.
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<()>;
    /// `GetEventIndicators` into `z`.
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<()>;
    /// `GetNominalsOfContinuousStates` into `nominals`.
    fn get_nominals(&mut self, nominals: &mut [f64]) -> Result<()>;

    /// Event updates until none is due (the event iteration of FMI 2.0.4 3.2.3 and FMI 3.0.2
    /// 3.2.4), at most `limit` of them; the last update's report, with `values_changed` and
    /// `nominals_changed` true if any update's was.
    fn event_iteration(&mut self, limit: usize) -> Result<EventUpdate> {
        let mut merged = EventUpdate::default();
        for _ in 0..limit {
            let u = self.update_discrete_states()?;
            merged = EventUpdate {
                values_changed: merged.values_changed || u.values_changed,
                nominals_changed: merged.nominals_changed || u.nominals_changed,
                ..u
            };
            if !u.discrete_states_need_update || u.terminate_simulation {
                return Ok(merged);
            }
        }
        Err(Error::Usage(format!(
            "the event iteration did not end within {limit} updates"
        )))
    }
}

/// The error of an ME call on an FMU without `<ModelExchange>`.
pub(crate) fn not_declared(function: &str) -> Error {
    Error::Usage(format!(
        "{function}: the FMU declares no <ModelExchange>, so its Model Exchange functions were not loaded"
    ))
}
