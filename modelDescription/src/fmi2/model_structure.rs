//! `<ModelStructure>`: outputs, derivatives and initial unknowns with their dependencies.

use serde::{Deserialize, Serialize};

use crate::values;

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
    /// 1-based index into [`ModelVariables::variables`](super::ModelVariables::variables).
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
