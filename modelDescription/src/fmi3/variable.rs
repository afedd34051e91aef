//! `<ModelVariables>` of FMI 3.0: one element per variable, named by its type.

use serde::{Deserialize, Serialize};

use crate::{values, Causality, Initial, Variability};

/// `<ModelVariables>`: the variables in the order written. In FMI 3.0 a variable is found by
/// its value reference, not by its position.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// One variable; the variant name is the element name (`<Float64 .../>`, ...). Scalars only:
/// no `<Dimension>` (arrays), `<Alias>` or `<Annotations>` are written, and types not listed
/// here (Float32, the other integer widths, String, Binary, Clock) cannot be read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Variable {
    Float64(Float64),
    Int32(Int32),
    Boolean(Boolean),
    Enumeration(Enumeration),
}

/// Declares a variable element's struct: the attributes every type here shares (see
/// `variable_attributes!`), followed by the type's own.
macro_rules! variable_element {
    ($(#[$meta:meta])* $element:ident { $($body:tt)* }) => {
        variable_attributes! {
            $(#[$meta])*
            #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
            $element { $($body)* }
        }
    };
}

variable_element! {
    /// `<Float64>`.
    Float64 {
        #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
        declared_type: Option<String>,
        #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
        quantity: Option<String>,
        /// Name of a [`Unit`](crate::Unit) in `UnitDefinitions`.
        #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
        unit: Option<String>,
        /// Name of a [`DisplayUnit`](crate::DisplayUnit) of `unit`.
        #[serde(rename = "@displayUnit", default, skip_serializing_if = "Option::is_none")]
        display_unit: Option<String>,
        #[serde(
            rename = "@min",
            default,
            skip_serializing_if = "Option::is_none",
            with = "values::opt_f64"
        )]
        min: Option<f64>,
        #[serde(
            rename = "@max",
            default,
            skip_serializing_if = "Option::is_none",
            with = "values::opt_f64"
        )]
        max: Option<f64>,
        #[serde(
            rename = "@nominal",
            default,
            skip_serializing_if = "Option::is_none",
            with = "values::opt_f64"
        )]
        nominal: Option<f64>,
        /// A list of doubles in the XSD; a scalar's is one value.
        #[serde(
            rename = "@start",
            default,
            skip_serializing_if = "Option::is_none",
            with = "values::opt_f64"
        )]
        start: Option<f64>,
        /// Value reference of the variable this one is the derivative of.
        #[serde(rename = "@derivative", default, skip_serializing_if = "Option::is_none")]
        derivative: Option<u32>,
    }
}

variable_element! {
    /// `<Int32>`.
    Int32 {
        #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
        declared_type: Option<String>,
        #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
        quantity: Option<String>,
        #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
        #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    }
}

variable_element! {
    /// `<Boolean>`.
    Boolean {
        #[serde(rename = "@declaredType", default, skip_serializing_if = "Option::is_none")]
        declared_type: Option<String>,
        #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    }
}

variable_element! {
    /// `<Enumeration>`, read and written with fmi3GetInt64 / fmi3SetInt64.
    Enumeration {
        /// Required: name of an [`EnumerationType`](super::EnumerationType).
        #[serde(rename = "@declaredType")]
        declared_type: String,
        #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
        quantity: Option<String>,
        #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
        min: Option<i64>,
        #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
        max: Option<i64>,
        #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
        start: Option<i64>,
    }
}

/// The attributes every variable element here has, to set them on one of any type.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shared {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Option<Causality>,
    pub variability: Option<Variability>,
    pub initial: Option<Initial>,
}

/// Evaluates `$body` with `$v` bound to the element's struct, whatever the variable's type.
macro_rules! each {
    ($self:ident, $v:ident => $body:expr) => {
        match $self {
            Variable::Float64($v) => $body,
            Variable::Int32($v) => $body,
            Variable::Boolean($v) => $body,
            Variable::Enumeration($v) => $body,
        }
    };
}

impl Variable {
    /// The variable with its shared attributes set to `shared`, its type's own kept.
    pub fn with_shared(mut self, shared: Shared) -> Self {
        let v = &mut self;
        each!(v, v => {
            v.name = shared.name;
            v.value_reference = shared.value_reference;
            v.description = shared.description;
            v.causality = shared.causality;
            v.variability = shared.variability;
            v.initial = shared.initial;
        });
        self
    }

    /// `name`.
    pub fn name(&self) -> &str {
        each!(self, v => &v.name)
    }

    /// `valueReference`.
    pub fn value_reference(&self) -> u32 {
        *each!(self, v => &v.value_reference)
    }

    /// `description`.
    pub fn description(&self) -> Option<&str> {
        each!(self, v => &v.description).as_deref()
    }

    /// `causality`, `None` if absent (`local`).
    pub fn causality(&self) -> Option<Causality> {
        *each!(self, v => &v.causality)
    }

    /// `variability`, `None` if absent.
    pub fn variability(&self) -> Option<Variability> {
        *each!(self, v => &v.variability)
    }

    /// `initial`, `None` if absent.
    pub fn initial(&self) -> Option<Initial> {
        *each!(self, v => &v.initial)
    }

    /// The element name: `Float64`, `Int32`, `Boolean` or `Enumeration`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Variable::Float64(_) => "Float64",
            Variable::Int32(_) => "Int32",
            Variable::Boolean(_) => "Boolean",
            Variable::Enumeration(_) => "Enumeration",
        }
    }
}
