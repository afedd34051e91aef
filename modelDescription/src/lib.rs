//! The FMI 2.0 `modelDescription.xml` as typed Rust data.
//!
//! An FMU's model description is its contract with the importing tool: the
//! variables, their value references, units and start values, and the
//! capabilities of the Co-Simulation interface. Keeping it as plain Rust data
//! lets the FMU code and the packaging step share one definition instead of a
//! hand-maintained XML file that can drift from the binary.
//!
//! [`ModelDescription::to_xml`] writes the XML deterministically (same data,
//! same bytes) with the child elements in the order the FMI 2.0 XSD demands,
//! and [`ModelDescription::from_xml`] reads it back. Serialization goes through
//! serde and quick-xml; the serde field names follow quick-xml's conventions
//! (`@name` for attributes, `$value` for the choice element of a
//! `ScalarVariable`).
//!
//! Floating-point attributes are written in Rust's shortest round-trip form
//! (`0.0833`, `1000`, `0.0001`), switching to exponent form (`1e-7`, `1e16`)
//! outside `[1e-5, 1e16)`, and `INF`/`-INF`/`NaN` as in XML Schema, so that
//! reading back yields the same bits.
//!
//! [`ModelDescription::computed_guid`] derives the `guid` from the description
//! itself, so any change of interface gives a new GUID and an unchanged
//! interface keeps its GUID across builds.
//!
//! ```
//! use model_description::*;
//!
//! let md = ModelDescription {
//!     model_name: "Gain".to_owned(),
//!     co_simulation: Some(CoSimulation {
//!         model_identifier: "gain".to_owned(),
//!         ..Default::default()
//!     }),
//!     model_variables: ModelVariables {
//!         variables: vec![ScalarVariable {
//!             name: "k".to_owned(),
//!             value_reference: 0,
//!             description: Some("Gain factor".to_owned()),
//!             causality: Some(Causality::Parameter),
//!             variability: Some(Variability::Fixed),
//!             initial: None,
//!             can_handle_multiple_set_per_time_instant: None,
//!             kind: VariableKind::Real(RealAttributes {
//!                 start: Some(2.5),
//!                 ..Default::default()
//!             }),
//!         }],
//!     },
//!     ..Default::default()
//! }
//! .with_computed_guid();
//!
//! let xml = md.to_xml()?;
//! assert!(xml.contains(r#"<Real start="2.5"/>"#));
//! assert_eq!(ModelDescription::from_xml(&xml)?, md);
//! # Ok::<(), model_description::Error>(())
//! ```

use serde::{Deserialize, Serialize};
use uuid::Uuid;

mod values;

/// Namespace of the name-based (v5) UUIDs made by
/// [`ModelDescription::computed_guid`].
///
/// The value is arbitrary but fixed: changing it changes every computed GUID.
pub const GUID_NAMESPACE: Uuid = Uuid::from_u128(0xa8c5_ccbb_d830_4c98_af90_a5db_48ca_161d);

/// Failure to write or read a model description.
///
/// The underlying quick-xml error is kept as text so that this crate's public
/// API does not depend on quick-xml's error types.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Error {
    /// The data could not be written as XML.
    Serialize(String),
    /// The text is not a model description this crate understands.
    Deserialize(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Serialize(msg) => write!(f, "cannot write modelDescription.xml: {msg}"),
            Error::Deserialize(msg) => write!(f, "cannot read modelDescription.xml: {msg}"),
        }
    }
}

impl std::error::Error for Error {}

/// The root element `<fmiModelDescription>`.
///
/// Field order is the XSD's element order; serde writes fields in declaration
/// order, which is what makes the output valid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// Always `"2.0"` for this schema.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Fingerprint checked by the FMU at instantiation; see
    /// [`ModelDescription::computed_guid`].
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    #[serde(rename = "@copyright", default, skip_serializing_if = "Option::is_none")]
    pub copyright: Option<String>,
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    #[serde(rename = "@generationTool", default, skip_serializing_if = "Option::is_none")]
    pub generation_tool: Option<String>,
    /// `"flat"` or `"structured"`.
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<String>,
    #[serde(
        rename = "@numberOfEventIndicators",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub number_of_event_indicators: Option<u32>,
    #[serde(rename = "CoSimulation", default, skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "UnitDefinitions", default, skip_serializing_if = "Option::is_none")]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", default, skip_serializing_if = "Option::is_none")]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories", default, skip_serializing_if = "Option::is_none")]
    pub log_categories: Option<LogCategories>,
    #[serde(
        rename = "DefaultExperiment",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables", default)]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure", default)]
    pub model_structure: ModelStructure,
}

impl Default for ModelDescription {
    /// An empty FMI 2.0 description: `fmi_version` is `"2.0"`, everything
    /// else empty, so callers can write `..Default::default()`.
    fn default() -> Self {
        ModelDescription {
            fmi_version: "2.0".to_owned(),
            model_name: String::new(),
            guid: String::new(),
            description: None,
            author: None,
            version: None,
            copyright: None,
            license: None,
            generation_tool: None,
            variable_naming_convention: None,
            number_of_event_indicators: None,
            co_simulation: None,
            unit_definitions: None,
            type_definitions: None,
            log_categories: None,
            default_experiment: None,
            model_variables: ModelVariables::default(),
            model_structure: ModelStructure::default(),
        }
    }
}

impl ModelDescription {
    /// Writes the description as a complete `modelDescription.xml`: an XML
    /// declaration, then the root element indented by two spaces, ending with
    /// a newline. The output depends only on `self`.
    pub fn to_xml(&self) -> Result<String, Error> {
        let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let mut ser = quick_xml::se::Serializer::new(&mut xml);
        ser.indent(' ', 2);
        self.serialize(ser).map_err(|e| Error::Serialize(e.to_string()))?;
        xml.push('\n');
        Ok(xml)
    }

    /// Reads a `modelDescription.xml`.
    ///
    /// Elements and attributes that this crate does not model (for example
    /// `ModelExchange`, `VendorAnnotations`, `generationDateAndTime`,
    /// `dependenciesKind`) are ignored, so files from other tools can be read.
    pub fn from_xml(xml: &str) -> Result<Self, Error> {
        quick_xml::de::from_str(xml).map_err(|e| Error::Deserialize(e.to_string()))
    }

    /// The GUID this description should carry: a name-based UUID (v5, in
    /// [`GUID_NAMESPACE`]) of the XML written with an empty `guid`, in
    /// braces and lowercase, e.g. `{3f2b…-…}`.
    ///
    /// Because it hashes the whole written description, any change of
    /// interface (a variable, a start value, a unit, a capability flag)
    /// changes it, the same description always gives the same GUID, and the
    /// current `guid` value has no influence.
    pub fn computed_guid(&self) -> String {
        let mut blank = self.clone();
        blank.guid = String::new();
        // Writing cannot fail for these types; should it ever, the Debug form
        // is an equally deterministic fingerprint.
        let text = blank.to_xml().unwrap_or_else(|_| format!("{blank:?}"));
        let id = Uuid::new_v5(&GUID_NAMESPACE, text.as_bytes());
        format!("{{{}}}", id.hyphenated())
    }

    /// Returns the description with `guid` set to [`Self::computed_guid`].
    pub fn with_computed_guid(mut self) -> Self {
        self.guid = self.computed_guid();
        self
    }
}

/// `<CoSimulation>`: the Co-Simulation interface and its capability flags.
///
/// Absent flags mean the XSD default (`false`, or `0` for
/// `maxOutputDerivativeOrder`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CoSimulation {
    /// Prefix of the exported C functions and name of the shared library.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(
        rename = "@needsExecutionTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub needs_execution_tool: Option<bool>,
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_variable_communication_step_size: Option<bool>,
    #[serde(
        rename = "@canInterpolateInputs",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_interpolate_inputs: Option<bool>,
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub max_output_derivative_order: Option<u32>,
    /// Spelled `canRunAsynchronuously` in the FMI 2.0 XSD.
    #[serde(
        rename = "@canRunAsynchronuously",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_run_asynchronuously: Option<bool>,
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<bool>,
    /// `canGetAndSetFMUstate`.
    #[serde(
        rename = "@canGetAndSetFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUstate`.
    #[serde(
        rename = "@canSerializeFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_serialize_fmu_state: Option<bool>,
    #[serde(
        rename = "@providesDirectionalDerivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<bool>,
}

/// `<UnitDefinitions>`: the units referenced by `unit` attributes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// `<Unit>`: a unit, its SI decomposition and its display variants.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: exponents of the SI base units, with
/// `value_SI = factor * value + offset`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", default, skip_serializing_if = "Option::is_none")]
    pub kg: Option<i32>,
    #[serde(rename = "@m", default, skip_serializing_if = "Option::is_none")]
    pub m: Option<i32>,
    #[serde(rename = "@s", default, skip_serializing_if = "Option::is_none")]
    pub s: Option<i32>,
    /// Ampere, attribute `A`.
    #[serde(rename = "@A", default, skip_serializing_if = "Option::is_none")]
    pub a: Option<i32>,
    /// Kelvin, attribute `K`.
    #[serde(rename = "@K", default, skip_serializing_if = "Option::is_none")]
    pub k: Option<i32>,
    #[serde(rename = "@mol", default, skip_serializing_if = "Option::is_none")]
    pub mol: Option<i32>,
    #[serde(rename = "@cd", default, skip_serializing_if = "Option::is_none")]
    pub cd: Option<i32>,
    #[serde(rename = "@rad", default, skip_serializing_if = "Option::is_none")]
    pub rad: Option<i32>,
    #[serde(
        rename = "@factor",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub factor: Option<f64>,
    #[serde(
        rename = "@offset",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub offset: Option<f64>,
}

/// `<DisplayUnit>`: `value_display = factor * value_unit + offset`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@factor",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub factor: Option<f64>,
    #[serde(
        rename = "@offset",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub offset: Option<f64>,
}

/// `<TypeDefinitions>`: named types referenced by `declaredType`.
///
/// On reading, simple types other than enumerations (`<SimpleType><Real
/// .../></SimpleType>` and the like, common in other tools' files) are
/// skipped rather than rejected.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "TypeDefinitionsXml")]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// What is read for [`TypeDefinitions`]: every `<SimpleType>`, whatever its
/// kind.
#[derive(Deserialize)]
struct TypeDefinitionsXml {
    #[serde(rename = "SimpleType", default)]
    simple_types: Vec<SimpleTypeXml>,
}

/// A `<SimpleType>` whose `<Enumeration>` may be missing; its `<Real>`,
/// `<Integer>`, ... children are ignored as unknown fields.
#[derive(Deserialize)]
struct SimpleTypeXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "Enumeration", default)]
    enumeration: Option<EnumerationType>,
}

impl From<TypeDefinitionsXml> for TypeDefinitions {
    fn from(t: TypeDefinitionsXml) -> Self {
        let simple_types = t
            .simple_types
            .into_iter()
            .filter_map(|s| {
                s.enumeration.map(|enumeration| SimpleType {
                    name: s.name,
                    description: s.description,
                    enumeration,
                })
            })
            .collect();
        TypeDefinitions { simple_types }
    }
}

/// `<SimpleType>`. Only enumeration types are modelled: they are the one kind
/// a variable cannot do without (an `Enumeration` variable must name one).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "Enumeration")]
    pub enumeration: EnumerationType,
}

/// `<Enumeration>` inside a `SimpleType`: the allowed items.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

/// `<Item>`: one named value of an enumeration.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i32,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// `<LogCategories>`: the categories `fmi2SetDebugLogging` accepts.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// `<Category>`: one log category.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// `<DefaultExperiment>`: suggested simulation settings for importers.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(
        rename = "@startTime",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub start_time: Option<f64>,
    #[serde(
        rename = "@stopTime",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub stop_time: Option<f64>,
    #[serde(
        rename = "@tolerance",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub tolerance: Option<f64>,
    #[serde(
        rename = "@stepSize",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_f64"
    )]
    pub step_size: Option<f64>,
}

/// `<ModelVariables>`: all scalar variables. Their 1-based position in
/// `variables` is the `index` used by [`Unknown`].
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

/// The type element of a [`ScalarVariable`]; the variant name is the element
/// name.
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
    /// Name of a [`Unit`] in `UnitDefinitions`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Name of a [`DisplayUnit`] of `unit`.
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
    /// Required: name of a [`SimpleType`] in `TypeDefinitions`.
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

/// `causality`: how a variable is visible from outside the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// `variability`: when a variable's value may change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial`: how a variable's start value is determined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// `<ModelStructure>`: which variables are outputs, derivatives and initial
/// unknowns, and what they depend on.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", default, skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives", default, skip_serializing_if = "Option::is_none")]
    pub derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", default, skip_serializing_if = "Option::is_none")]
    pub initial_unknowns: Option<Unknowns>,
}

/// A list of `<Unknown>` elements (the content of `Outputs`, `Derivatives`
/// or `InitialUnknowns`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

/// `<Unknown>`: one unknown and the knowns it depends on.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    /// 1-based index into [`ModelVariables::variables`].
    #[serde(rename = "@index")]
    pub index: u32,
    /// 1-based indices of the variables this unknown depends on.
    /// `None`: attribute absent, meaning "may depend on all knowns";
    /// `Some(vec![])`: written as `dependencies=""`, meaning "depends on
    /// nothing". The distinction matters to importers, so it is kept.
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none",
        with = "values::opt_index_list"
    )]
    pub dependencies: Option<Vec<u32>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_description_is_fmi_2() {
        assert_eq!(ModelDescription::default().fmi_version, "2.0");
    }

    #[test]
    fn error_display_names_direction() {
        let e = Error::Deserialize("bad".to_owned());
        assert_eq!(e.to_string(), "cannot read modelDescription.xml: bad");
    }
}
