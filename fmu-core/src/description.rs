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

use crate::ModelInfo;

/// The attributes of the modelDescription root that come from the model's [`ModelInfo`], the
/// same in both versions.
pub struct Header {
    /// `modelName`.
    pub model_name: String,
    /// `description`.
    pub description: Option<String>,
    /// `author`.
    pub author: Option<String>,
    /// `version`.
    pub version: Option<String>,
    /// `copyright`.
    pub copyright: Option<String>,
    /// `license`.
    pub license: Option<String>,
}

impl Header {
    /// The header of a model.
    pub fn of(info: &ModelInfo) -> Header {
        Header {
            model_name: info.model_name.into(),
            description: Some(info.description.into()),
            author: Some(info.author.into()),
            version: Some(info.version.into()),
            copyright: Some(info.copyright.into()),
            license: Some(info.license.into()),
        }
    }
}
