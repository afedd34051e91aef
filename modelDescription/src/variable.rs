//! `<ModelVariables>` and `<ScalarVariable>`: the variables of the FMU's interface.

use serde::{Deserialize, Serialize};

use crate::{Causality, Initial, Variability, VariableKind};

/// `<ModelVariables>`: all scalar variables. Their 1-based position in
/// `variables` is the `index` used by [`Unknown`](crate::Unknown).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// `<ScalarVariable>`: one variable of the FMU's interface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "ScalarVariableXml")]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    /// Handle used by `fmi2Get*`/`fmi2Set*`; unique per base type.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Absent means `local`.
    #[serde(rename = "@causality", default, skip_serializing_if = "Option::is_none")]
    pub causality: Option<Causality>,
    /// Absent means `continuous`.
    #[serde(rename = "@variability", default, skip_serializing_if = "Option::is_none")]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// The type element (`<Real/>`, `<Integer/>`, ...); exactly one per
    /// variable, hence an enum.
    #[serde(rename = "$value")]
    pub kind: VariableKind,
}

/// What is read for a [`ScalarVariable`]: the same fields plus a sink for the
/// optional `<Annotations>` element that may follow the type element. Without
/// it quick-xml would offer `<Annotations>` to `$value` as a second type
/// element and fail.
#[derive(Deserialize)]
struct ScalarVariableXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@causality", default)]
    causality: Option<Causality>,
    #[serde(rename = "@variability", default)]
    variability: Option<Variability>,
    #[serde(rename = "@initial", default)]
    initial: Option<Initial>,
    #[serde(rename = "@canHandleMultipleSetPerTimeInstant", default)]
    can_handle_multiple_set_per_time_instant: Option<bool>,
    #[serde(rename = "Annotations", default)]
    _annotations: Option<serde::de::IgnoredAny>,
    #[serde(rename = "$value")]
    kind: VariableKind,
}

impl From<ScalarVariableXml> for ScalarVariable {
    fn from(v: ScalarVariableXml) -> Self {
        ScalarVariable {
            name: v.name,
            value_reference: v.value_reference,
            description: v.description,
            causality: v.causality,
            variability: v.variability,
            initial: v.initial,
            can_handle_multiple_set_per_time_instant: v.can_handle_multiple_set_per_time_instant,
            kind: v.kind,
        }
    }
}
