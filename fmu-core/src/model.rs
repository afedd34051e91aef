//! What a model provides to the layer: its identity, its variable table and its equations.
//!
//! The variable table ([`crate::Table`]) is the one declaration of a model's interface. The
//! modelDescription.xml, the value references (a variable's position in the table), the
//! documentation and the get/set dispatch are all derived from it, so they cannot drift apart.

use serde::{de::DeserializeOwned, Serialize};

use crate::checks::ParameterError;
use crate::logging::Log;
use crate::model_exchange::ModelExchange;
use crate::table::VariableTable;
use crate::variable::{Kind, Variable};

/// Identity and capabilities of a model, written into its modelDescription.xml.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the name of the shared library and of the `.fmu` archive.
    pub model_identifier: &'static str,
    /// `description`: one sentence.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `copyright`.
    pub copyright: &'static str,
    /// `license`: an SPDX expression; the texts are in the FMU's `documentation/licenses/`.
    pub license: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// `DefaultExperiment`: start time, s.
    pub start_time: f64,
    /// `DefaultExperiment`: stop time, s.
    pub stop_time: f64,
    /// `DefaultExperiment`: communication step size, s.
    pub step_size: f64,
    /// The model-specific part of `documentation/index.html` (an HTML fragment: what the model
    /// is and its equations). The variable list is appended from the table.
    pub documentation: &'static str,
}

/// How a step that could not be completed ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The model computed only up to `reached` (its state is the one at `reached`): fmi2Discard.
    Discard {
        /// Last time to which the step was computed, s.
        reached: f64,
        /// What happened, with the time.
        message: String,
    },
    /// The model cannot go on: fmi2Error.
    Error {
        /// What happened, with the time.
        message: String,
    },
}

/// A model that the layer can export as an FMI 2.0 Co-Simulation FMU (and the fmi3 crate as an
/// FMI 3.0 one, from the same implementation), and, where its [`ModelExchange`] side says so,
/// as Model Exchange too.
///
/// The whole model, parameters, inputs, outputs and internal state, is one plain value: the layer
/// saves and restores FMU states by cloning and serializing it.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + ModelExchange + 'static {
    /// Identity, capabilities and documentation.
    const INFO: ModelInfo;

    /// The model's variable table, a `static` of its crate.
    fn variable_table() -> &'static VariableTable<Self>;

    /// The variables. A variable's value reference is its position in this table, so new
    /// variables are appended, never inserted.
    fn variables() -> &'static [Variable<Self>] {
        Self::variable_table().get()
    }

    /// A model whose values the layer will then set to the start values of the table.
    fn new() -> Self;

    /// The model with every variable at its start value, as fmi2Instantiate and fmi2Reset leave
    /// it.
    fn with_start_values() -> Self {
        let mut model = Self::new();
        for v in Self::variables() {
            match v.kind {
                Kind::Real {
                    start: Some(s),
                    set: Some(set),
                    ..
                } => set(&mut model, v.index, s),
                Kind::Integer {
                    start: Some(s),
                    set: Some(set),
                    ..
                }
                | Kind::Enumeration {
                    start: Some(s),
                    set: Some(set),
                    ..
                } => set(&mut model, v.index, s),
                Kind::Boolean {
                    start: Some(s),
                    set: Some(set),
                    ..
                } => set(&mut model, v.index, s),
                _ => {}
            }
        }
        model
    }

    /// Checks the parameters at fmi2ExitInitializationMode beyond the table's range rules
    /// (which the layer applies first), naming each bad variable and value.
    fn validate(&self) -> Result<(), Vec<ParameterError>> {
        Ok(())
    }

    /// Computes the internal state and the outputs at `start_time` from the parameters and
    /// inputs. Called with valid parameters only.
    fn initialize(&mut self, start_time: f64, log: &Log) -> Result<(), String>;

    /// Advances from `t` to exactly `t + h` with the inputs as they are, and updates the outputs
    /// to their values at `t + h`.
    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepFailure>;
}
