//! The Enumeration variables of an FMI 3.0 modelDescription, which the `fmi` crate (0.8) skips:
//! its `<ModelVariables>` has no `<Enumeration>` child. Read from the same file with hard-xml,
//! the reader the crate uses; their types' items the crate does read (`EnumerationType`).

use hard_xml::XmlRead;

/// An `<Enumeration>` variable: what the loop needs to set it.
#[derive(Debug, Clone, PartialEq, Eq, XmlRead)]
#[xml(tag = "Enumeration")]
pub struct EnumerationVariable {
    #[xml(attr = "name")]
    pub name: String,
    #[xml(attr = "valueReference")]
    pub value_reference: u32,
    #[xml(attr = "declaredType")]
    pub declared_type: String,
}

#[derive(XmlRead)]
#[xml(tag = "ModelVariables")]
struct ModelVariables {
    #[xml(child = "Enumeration")]
    variables: Vec<EnumerationVariable>,
}

/// Only the Enumeration variables; everything else in the file is skipped unread.
#[derive(XmlRead)]
#[xml(tag = "fmiModelDescription")]
struct Description {
    #[xml(child = "ModelVariables")]
    model_variables: Option<ModelVariables>,
}

/// The Enumeration variables of the modelDescription `xml`, in document order.
pub fn enumeration_variables(xml: &str) -> Result<Vec<EnumerationVariable>, String> {
    let description = Description::from_str(xml).map_err(|e| e.to_string())?;
    Ok(description
        .model_variables
        .map(|m| m.variables)
        .unwrap_or_default())
}
