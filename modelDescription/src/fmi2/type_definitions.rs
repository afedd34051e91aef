//! `<TypeDefinitions>`: the named enumeration types that `declaredType` refers to.

use serde::{Deserialize, Serialize};

use crate::Item;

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
