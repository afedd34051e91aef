//! The core of an instance, what an FMU state saves: its FMI state, its times and the model.
//!
//! Also how fmi2Instantiate and fmi2Reset make one, and which deserialized cores may be restored.

use serde::{Deserialize, Serialize};

use crate::call::State;
use crate::validate::{join, validate};
use crate::Model;

/// What an FMU state holds: everything of an instance but its host-side settings (logger,
/// name), so that restoring a state gives back exactly the simulation it was taken from.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Core<M> {
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) last_successful_time: f64,
    /// In initialization mode: inputs or parameters changed since the outputs were computed.
    pub(crate) outputs_stale: bool,
    /// In initialization mode: the last computation of the initial outputs succeeded, so
    /// fmi2ExitInitializationMode need not repeat it (nor its log messages).
    pub(crate) outputs_ready: bool,
    pub(crate) model: M,
}

impl<M: Model> Core<M> {
    /// A model as fmi2Instantiate and fmi2Reset leave it: every variable at its start value.
    pub fn fresh() -> Self {
        let model = M::with_start_values();
        Core {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            outputs_stale: true,
            outputs_ready: false,
            model,
        }
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The FMI state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The FMU's time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Refuses a deserialized core that no run of this FMU can produce: non-finite times, or
    /// parameters that fmi2ExitInitializationMode would have refused in a state after it. (The
    /// checksum already refuses damaged bytes; this guards against crafted ones.)
    pub(crate) fn check_restorable(&self) -> Result<(), String> {
        if matches!(self.state, State::Fatal | State::StepInProgress) {
            return Err(format!(
                "serialized state is in state {}, which cannot be restored",
                self.state.name()
            ));
        }
        for (name, t) in [
            ("time", self.time),
            ("startTime", self.start_time),
            ("last successful time", self.last_successful_time),
        ] {
            if !t.is_finite() {
                return Err(format!("serialized state has a non-finite {name} ({t})"));
            }
        }
        if !matches!(self.state, State::Instantiated | State::InitializationMode) {
            validate(&self.model).map_err(|errors| {
                format!(
                    "serialized state has parameters this FMU refuses: {}",
                    join(&errors)
                )
            })?;
        }
        Ok(())
    }
}
