//! `<TypeDefinitions>` of FMI 3.0: `Float64Type` and `EnumerationType` elements.

use serde::{Deserialize, Serialize};

use crate::{values, Item};

/// `<TypeDefinitions>`: a sequence of type elements, each named by its element (FMI 3.0 has no
/// `SimpleType` wrapper). Other kinds (`Int32Type`, `ClockType`, ...) are not modelled.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TypeDefinitions {
    #[serde(rename = "$value", default)]
    pub types: Vec<TypeDefinition>,
}

/// One type definition; the variant name is the element name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum TypeDefinition {
    Float64Type(Float64Type),
    EnumerationType(EnumerationType),
}

/// `<Float64Type>`: defaults that a `Float64` variable with this `declaredType` takes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Float64Type {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", default, skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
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
}

/// `<EnumerationType>`: a named enumeration and its items (the same `<Item>` as FMI 2.0; its
/// `value` is an `xs:long` in 3.0, of which the `i32` range is used).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}
