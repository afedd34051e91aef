//! `<ModelVariables>` and `<ScalarVariable>`: the variables of the FMU's interface, each with
//! its type element (`<Real>`, `<Integer>`, ...) and that element's attributes.

use serde::{Deserialize, Serialize};

use crate::values;

/// `<ModelVariables>`: all scalar variables. Their 1-based position in
/// `variables` is the `index` used by [`Unknown`](super::Unknown).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

variable_attributes! {
    /// `<ScalarVariable>`: one variable of the FMU's interface.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    #[serde(from = "ScalarVariableXml")]
    ScalarVariable {
        #[serde(
            rename = "@canHandleMultipleSetPerTimeInstant",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        can_handle_multiple_set_per_time_instant: Option<bool>,
        /// The type element (`<Real/>`, `<Integer/>`, ...); exactly one per
        /// variable, hence an enum.
        #[serde(rename = "$value")]
        kind: VariableKind,
    }
}

variable_attributes! {
    /// What is read for a [`ScalarVariable`]: the same fields plus a sink for the
    /// optional `<Annotations>` element that may follow the type element. Without
    /// it quick-xml would offer `<Annotations>` to `$value` as a second type
    /// element and fail.
    #[derive(Deserialize)]
    ScalarVariableXml {
        #[serde(rename = "@canHandleMultipleSetPerTimeInstant", default)]
        can_handle_multiple_set_per_time_instant: Option<bool>,
        #[serde(rename = "Annotations", default)]
        _annotations: Option<serde::de::IgnoredAny>,
        #[serde(rename = "$value")]
        kind: VariableKind,
    }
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

/// The type element of a [`ScalarVariable`](ScalarVariable); the
/// variant name is the element name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum VariableKind {
    Real(RealAttributes),
    Integer(IntegerAttributes),
    Boolean(BooleanAttributes),
    String(StringAttributes),
    Enumeration(EnumerationAttributes),
}

/// Attributes of `<Real>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RealAttributes {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Name of a [`Unit`](crate::Unit) in `UnitDefinitions`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Name of a [`DisplayUnit`](crate::DisplayUnit) of `unit`.
    #[serde(rename = "@displayUnit", default, skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    #[serde(
        rename = "@relativeQuantity",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub relative_quantity: Option<bool>,
    #[serde(
        rename = "@min",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub min: Option<f64>,
    #[serde(
        rename = "@max",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub max: Option<f64>,
    #[serde(
        rename = "@nominal",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub nominal: Option<f64>,
    #[serde(rename = "@unbounded", default, skip_serializing_if = "Option::is_none")]
    pub unbounded: Option<bool>,
    #[serde(
        rename = "@start",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub start: Option<f64>,
    /// 1-based index of the variable this one is the derivative of.
    #[serde(rename = "@derivative", default, skip_serializing_if = "Option::is_none")]
    pub derivative: Option<u32>,
    #[serde(rename = "@reinit", default, skip_serializing_if = "Option::is_none")]
    pub reinit: Option<bool>,
}

/// Attributes of `<Integer>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct IntegerAttributes {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// Attributes of `<Boolean>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BooleanAttributes {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// Attributes of `<String>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StringAttributes {
    #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// Attributes of `<Enumeration>` inside a variable.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnumerationAttributes {
    /// Required: name of a [`SimpleType`](super::SimpleType) in `TypeDefinitions`.
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}
