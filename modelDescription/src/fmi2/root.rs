//! The root element `<fmiModelDescription>`: its attributes and its children in XSD order.

use serde::{Deserialize, Serialize};

use super::{CoSimulation, ModelStructure, ModelVariables, TypeDefinitions};
use crate::guid::fingerprint;
use crate::{xml, DefaultExperiment, Error, LogCategories, UnitDefinitions};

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
        xml::write(self)
    }

    /// Reads a `modelDescription.xml`.
    ///
    /// Elements and attributes that this crate does not model (for example
    /// `ModelExchange`, `VendorAnnotations`, `generationDateAndTime`,
    /// `dependenciesKind`) are ignored, so files from other tools can be read.
    pub fn from_xml(xml: &str) -> Result<Self, Error> {
        xml::read(xml)
    }
}

impl ModelDescription {
    /// The GUID this description should carry: a name-based UUID (v5, in
    /// [`crate::GUID_NAMESPACE`]) of the XML written with an empty `guid`, in
    /// braces and lowercase, e.g. `{3f2b…-…}`.
    ///
    /// Because it hashes the whole written description, any change of
    /// interface (a variable, a start value, a unit, a capability flag)
    /// changes it, the same description always gives the same GUID, and the
    /// current `guid` value has no influence.
    pub fn computed_guid(&self) -> String {
        fingerprint(self, |blank| blank.guid.clear())
    }

    /// Returns the description with `guid` set to [`Self::computed_guid`].
    pub fn with_computed_guid(mut self) -> Self {
        self.guid = self.computed_guid();
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_description_is_fmi_2() {
        assert_eq!(ModelDescription::default().fmi_version, "2.0");
    }
}
