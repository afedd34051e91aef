//! `<ModelStructure>` of FMI 3.0: outputs and initial unknowns, by value reference.

use serde::{Deserialize, Serialize};

use crate::values;

/// `<ModelStructure>`: in FMI 3.0 a flat sequence of `<Output>`, then `<InitialUnknown>`
/// elements (FMI 3.0.2, 2.4.8), each naming its variable by value reference rather than by
/// position. `ContinuousStateDerivative`, `ClockedState` and `EventIndicator` (Model Exchange,
/// clocks) are not modelled and are skipped on reading.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    /// Every output, in the order of the outputs' value references.
    #[serde(rename = "Output", default)]
    pub outputs: Vec<Unknown>,
    /// Every unknown of initialization mode.
    #[serde(rename = "InitialUnknown", default)]
    pub initial_unknowns: Vec<Unknown>,
}

/// `<Output>` or `<InitialUnknown>` (`fmi3Unknown`): one unknown and the knowns it depends on.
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
