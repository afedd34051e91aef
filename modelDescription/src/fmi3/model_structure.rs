//! `<ModelStructure>` of FMI 3.0: outputs, state derivatives, initial unknowns and event
//! indicators, by value reference.

use serde::{Deserialize, Serialize};

use crate::values;

/// `<ModelStructure>`: in FMI 3.0 a flat sequence of `<Output>`, `<ContinuousStateDerivative>`,
/// `<InitialUnknown>`, then `<EventIndicator>` elements (FMI 3.0.2, 2.4.8), each naming its
/// variable by value reference rather than by position. `ClockedState` (clocks) is not modelled
/// and is skipped on reading.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    /// Every output, in the order of the outputs' value references.
    #[serde(rename = "Output", default)]
    pub outputs: Vec<Unknown>,
    /// The derivative of every continuous state, in the order of the state vector.
    #[serde(rename = "ContinuousStateDerivative", default)]
    pub continuous_state_derivatives: Vec<Unknown>,
    /// Every unknown of initialization mode.
    #[serde(rename = "InitialUnknown", default)]
    pub initial_unknowns: Vec<Unknown>,
    /// Every event indicator, in the order of `fmi3GetEventIndicators`.
    #[serde(rename = "EventIndicator", default)]
    pub event_indicators: Vec<Unknown>,
}

/// `<Output>`, `<ContinuousStateDerivative>`, `<InitialUnknown>` or `<EventIndicator>`
/// (`fmi3Unknown`): one unknown and the knowns it depends on.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// Value references of the knowns this unknown depends on. `None`: attribute absent,
    /// "may depend on all knowns"; `Some(vec![])`: `dependencies=""`, "depends on none".
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_index_list"
    )]
    pub dependencies: Option<Vec<u32>>,
}
