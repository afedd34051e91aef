//! What a model provides for Model Exchange: its continuous states, their derivatives, event
//! indicators, time events, the event update and directional derivatives.
//!
//! Every [`crate::Model`] implements [`ModelExchange`]; the defaults describe a model without
//! Model Exchange (no states, no events), so a Co-Simulation-only model writes `impl
//! ModelExchange for X {}`. The continuous states are the variables of the table that a
//! `der(...)` variable names as its state ([`crate::Table::state_derivatives`]), in the order of
//! those `der(...)` variables: that is the order of the state vector, of the derivatives and of
//! the nominals, in both versions.

use crate::logging::Log;

/// What an event update reports (FMI 2.0's `fmi2EventInfo`, the out-arguments of FMI 3.0's
/// `fmi3UpdateDiscreteStates`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventInfo {
    /// Another event iteration is needed at this instant.
    pub new_discrete_states_needed: bool,
    /// The model asks to end the simulation.
    pub terminate_simulation: bool,
    /// The nominals of the continuous states changed.
    pub nominals_of_continuous_states_changed: bool,
    /// The continuous states were changed (a reset): the master reads them anew.
    pub values_of_continuous_states_changed: bool,
    /// The next time event, if any.
    pub next_event_time: Option<f64>,
}

/// The Model Exchange side of a model. All methods take the instance's time `t` as the layer
/// keeps it; the derivatives and event indicators depend only on the time, the continuous
/// states, the inputs, the parameters and the discrete states (which change only in
/// [`ModelExchange::update_discrete_states`]), so a variable-step solver may evaluate them in
/// any order and any number of times.
pub trait ModelExchange {
    /// Whether the FMU offers Model Exchange (`<ModelExchange>` in its modelDescription).
    const MODEL_EXCHANGE: bool = false;
    /// For each event indicator, the name of the variable of the table whose sign it follows
    /// (FMI 3.0's `<EventIndicator valueReference>`; its dependencies are the variable's).
    const EVENT_INDICATOR_VARIABLES: &'static [&'static str] = &[];
    /// The number of event indicators: one per [`ModelExchange::EVENT_INDICATOR_VARIABLES`].
    const EVENT_INDICATORS: usize = Self::EVENT_INDICATOR_VARIABLES.len();
    /// Whether [`ModelExchange::directional_derivative`] computes them
    /// (`providesDirectionalDerivative(s)`).
    const DIRECTIONAL_DERIVATIVES: bool = false;

    /// Writes the continuous states, in state-vector order, to `x` (its length is the number
    /// of states, checked by the layer).
    fn continuous_states(&self, x: &mut [f64]) {
        let _ = x;
    }

    /// Sets the continuous states from `x` (finite values of the right count, checked by the
    /// layer).
    fn set_continuous_states(&mut self, x: &[f64]) {
        let _ = x;
    }

    /// Writes the nominal value of each continuous state to `nominals`.
    fn nominals(&self, nominals: &mut [f64]) {
        nominals.fill(1.0);
    }

    /// Writes the state derivatives at time `t` to `dx`.
    fn derivatives(&self, t: f64, dx: &mut [f64]) -> Result<(), String> {
        let _ = (t, dx);
        Ok(())
    }

    /// Writes the event indicators at time `t` to `z` (a state event where one changes sign).
    fn event_indicators(&self, t: f64, z: &mut [f64]) -> Result<(), String> {
        let _ = (t, z);
        Ok(())
    }

    /// Brings the outputs up to date with time `t`, the continuous states and the inputs (in
    /// Event Mode and Continuous-Time Mode, before the layer reads a value).
    fn update_outputs(&mut self, t: f64) {
        let _ = t;
    }

    /// The event update at time `t` (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates): time
    /// events due, discrete inputs applied, resets of continuous states; and the next time event.
    fn update_discrete_states(&mut self, t: f64, log: &Log) -> Result<EventInfo, String> {
        let _ = (t, log);
        Ok(EventInfo::default())
    }

    /// The directional derivative at time `t`: `out = J seed`, where J is the Jacobian of the
    /// variables at table positions `unknowns` (state derivatives, outputs) with respect to
    /// those at `knowns` (states, inputs). The layer checks the positions and lengths.
    fn directional_derivative(
        &mut self,
        t: f64,
        unknowns: &[usize],
        knowns: &[usize],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let _ = (t, unknowns, knowns, seed, out);
        Err("not provided: the FMU provides no directional derivatives".into())
    }
}
