//! The items of an Enumeration variable's declared type. The `fmi` crate (0.8) reads
//! `<Enumeration>` as an empty element, in TypeDefinitions and in a variable alike, so its
//! items and the variable's `declaredType` are read here from the same modelDescription.xml of
//! the extracted FMU, with hard-xml, the reader the `fmi` crate uses.

use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use hard_xml::XmlRead;

use crate::Error;

/// One item of an enumeration type.
#[derive(Debug, Clone, PartialEq, Eq, XmlRead)]
#[xml(tag = "Item")]
pub struct Item {
    #[xml(attr = "name")]
    pub name: String,
    #[xml(attr = "value")]
    pub value: i32,
}

/// `<Enumeration>`: in a `SimpleType` it lists the items, in a variable it names its type.
#[derive(XmlRead)]
#[xml(tag = "Enumeration")]
struct Enumeration {
    #[xml(attr = "declaredType")]
    declared_type: Option<String>,
    #[xml(child = "Item")]
    items: Vec<Item>,
}

#[derive(XmlRead)]
#[xml(tag = "SimpleType")]
struct SimpleType {
    #[xml(attr = "name")]
    name: String,
    #[xml(child = "Enumeration")]
    enumeration: Option<Enumeration>,
}

#[derive(XmlRead)]
#[xml(tag = "TypeDefinitions")]
struct TypeDefinitions {
    #[xml(child = "SimpleType")]
    types: Vec<SimpleType>,
}

#[derive(XmlRead)]
#[xml(tag = "ScalarVariable")]
struct ScalarVariable {
    #[xml(attr = "name")]
    name: String,
    #[xml(child = "Enumeration")]
    enumeration: Option<Enumeration>,
}

#[derive(XmlRead)]
#[xml(tag = "ModelVariables")]
struct ModelVariables {
    #[xml(child = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

/// Only what the `fmi` crate leaves out; everything else in the file is skipped unread.
#[derive(XmlRead)]
#[xml(tag = "fmiModelDescription")]
struct Description {
    #[xml(child = "TypeDefinitions")]
    type_definitions: Option<TypeDefinitions>,
    #[xml(child = "ModelVariables")]
    model_variables: Option<ModelVariables>,
}

/// The items of the declared type of `model`'s Enumeration variable `name`, in the order of
/// TypeDefinitions.
pub fn enumeration_items(imp: &Fmi2Import, model: &'static str, name: &str) -> Result<Vec<Item>, Error> {
    let path = imp.archive_path().join("modelDescription.xml");
    let description = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|xml| Description::from_str(&xml).map_err(|e| e.to_string()))
        .map_err(|message| Error::Description {
            path: path.clone(),
            message,
        })?;
    let declared_type = description
        .model_variables
        .iter()
        .flat_map(|v| &v.variables)
        .find(|v| v.name == name)
        .ok_or_else(|| Error::UnknownVariable {
            model,
            name: name.to_owned(),
        })?
        .enumeration
        .as_ref()
        .and_then(|e| e.declared_type.clone())
        .ok_or_else(|| Error::WrongType {
            model,
            name: name.to_owned(),
            expected: "Enumeration",
        })?;
    description
        .type_definitions
        .into_iter()
        .flat_map(|t| t.types)
        .find(|t| t.name == declared_type)
        .and_then(|t| t.enumeration)
        .map(|e| e.items)
        .ok_or_else(|| Error::UnknownType {
            model,
            name: name.to_owned(),
            declared_type,
        })
}
