//! What both versions' modelDescription.xml and documentation take from a model alike: the
//! root's header from its [`ModelInfo`], units, enumerations, log categories, the default
//! experiment, `initial`, `min`, the initial dependencies, and the documentation page.
//!
//! Each version writes its own XML from these (its `description.rs`), so the two FMUs of a
//! model cannot drift apart.

mod page;
mod shared;

pub use page::{doc_rows, documentation_page, DocRow, Page};
pub use shared::{
    default_experiment, display_unit, enum_types, enumeration_items, initial, initial_knowns, log_categories,
    real_min, unit_definitions,
};

use model_description::ModelAttributes;

use crate::ModelInfo;

/// The attributes of the modelDescription root, the same in both versions but for the tool
/// that wrote it and the naming convention of its variables: the model's from its
/// [`ModelInfo`], no `generationDateAndTime` (the same build gives the same bytes).
pub fn header(info: &ModelInfo, generation_tool: &str, variable_naming_convention: &str) -> ModelAttributes {
    ModelAttributes {
        model_name: info.model_name.into(),
        description: Some(info.description.into()),
        author: Some(info.author.into()),
        version: Some(info.version.into()),
        copyright: Some(info.copyright.into()),
        license: Some(info.license.into()),
        generation_tool: Some(generation_tool.into()),
        generation_date_and_time: None,
        variable_naming_convention: Some(variable_naming_convention.into()),
    }
}
