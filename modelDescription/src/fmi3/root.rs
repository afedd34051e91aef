//! The FMI 3.0 root element `<fmiModelDescription>`, its XML and its `instantiationToken`.

use serde::{Deserialize, Serialize};

use super::{CoSimulation, ModelStructure, ModelVariables, TypeDefinitions};
use crate::guid::fingerprint;
use crate::{xml, DefaultExperiment, Error, LogCategories, UnitDefinitions};

/// The root element `<fmiModelDescription>` of FMI 3.0 (`fmi3ModelDescription.xsd`).
///
/// Field order is the XSD's element order, which serde keeps when writing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// `"3.0"` for the descriptions written here.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Fingerprint checked by fmi3Instantiate; see [`ModelDescription::computed_instantiation_token`].
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: String,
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
    /// An `xs:dateTime`, kept as text.
    #[serde(
        rename = "@generationDateAndTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_date_and_time: Option<String>,
    /// `"flat"` (the XSD default) or `"structured"`.
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<String>,
    #[serde(rename = "CoSimulation", default, skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<CoSimulation>,
    /// The same `<Unit>` elements as FMI 2.0.
    #[serde(rename = "UnitDefinitions", default, skip_serializing_if = "Option::is_none")]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", default, skip_serializing_if = "Option::is_none")]
    pub type_definitions: Option<TypeDefinitions>,
    /// The same `<Category>` elements as FMI 2.0.
    #[serde(rename = "LogCategories", default, skip_serializing_if = "Option::is_none")]
    pub log_categories: Option<LogCategories>,
    /// The same attributes as FMI 2.0.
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
    /// An empty FMI 3.0 description: `fmi_version` is `"3.0"`, everything else empty.
    fn default() -> Self {
        ModelDescription {
            fmi_version: "3.0".to_owned(),
            model_name: String::new(),
            instantiation_token: String::new(),
            description: None,
            author: None,
            version: None,
            copyright: None,
            license: None,
            generation_tool: None,
            generation_date_and_time: None,
            variable_naming_convention: None,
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
    /// Writes the description as a complete `modelDescription.xml`, laid out as FMI 2.0's.
    pub fn to_xml(&self) -> Result<String, Error> {
        xml::write(self)
    }

    /// Reads an FMI 3.0 `modelDescription.xml`; what is not modelled here is skipped.
    pub fn from_xml(xml: &str) -> Result<Self, Error> {
        xml::read(xml)
    }

    /// The `instantiationToken` this description should carry: as the FMI 2.0 GUID, a
    /// name-based UUID of the XML written with an empty token, in braces (`{...}`), so that any
    /// change of interface changes it and an unchanged one keeps it.
    pub fn computed_instantiation_token(&self) -> String {
        fingerprint(self, |blank| blank.instantiation_token.clear())
    }

    /// Returns the description with its token set to [`Self::computed_instantiation_token`].
    pub fn with_computed_instantiation_token(mut self) -> Self {
        self.instantiation_token = self.computed_instantiation_token();
        self
    }
}
