//! `<Item>`: one named value of an enumeration type, the same element in FMI 2.0 and FMI 3.0.

use serde::{Deserialize, Serialize};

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
