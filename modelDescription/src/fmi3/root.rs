//! The FMI 3.0 root element `<fmiModelDescription>`, its XML and its `instantiationToken`.

use serde::{Deserialize, Serialize};

use super::{CoSimulation, ModelExchange, ModelStructure, ModelVariables, TypeDefinitions};
use crate::guid::fingerprint;
use crate::{xml, DefaultExperiment, Error, LogCategories, UnitDefinitions};

root_element! {
    /// The root element `<fmiModelDescription>` of FMI 3.0 (`fmi3ModelDescription.xsd`).
    fmi_version: "3.0",
    /// Fingerprint checked by fmi3Instantiate; see [`ModelDescription::computed_instantiation_token`].
    #[serde(rename = "@instantiationToken")]
    instantiation_token,
    own attributes {}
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
