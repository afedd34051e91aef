//! The root element `<fmiModelDescription>`: its attributes and its children in XSD order.

use serde::{Deserialize, Serialize};

use super::{CoSimulation, ModelExchange, ModelStructure, ModelVariables, TypeDefinitions};
use crate::guid::fingerprint;
use crate::{xml, DefaultExperiment, Error, LogCategories, UnitDefinitions};

root_element! {
    /// The root element `<fmiModelDescription>`.
    fmi_version: "2.0",
    /// Fingerprint checked by the FMU at instantiation; see
    /// [`ModelDescription::computed_guid`].
    #[serde(rename = "@guid")]
    guid,
    own attributes {
        #[serde(
            rename = "@numberOfEventIndicators",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        number_of_event_indicators: Option<u32>,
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
    /// `VendorAnnotations`, `dependenciesKind`) are ignored, so files from other tools can be read.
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
