//! The FMI 2.0 `modelDescription.xml` as typed Rust data, beside the FMI 3.0 one in [`crate::fmi3`].
//!
//! The root (`guid`, `numberOfEventIndicators`), `<CoSimulation>`, `<TypeDefinitions>`
//! (`<SimpleType>` with an `<Enumeration>`), the variables (`<ScalarVariable>` with one type
//! element, [`VariableKind`]) and `<ModelStructure>` (lists of `<Unknown>` by index). What
//! FMI 3.0 kept is shared and re-exported here: units, log categories, the default experiment,
//! the enumeration items and the causality, variability and initial attributes.

mod interface;
mod model_structure;
mod root;
mod type_definitions;
mod variable;

pub use crate::{
    BaseUnit, Category, Causality, DefaultExperiment, DisplayUnit, Error, Initial, Item, LogCategories, Unit,
    UnitDefinitions, Variability, GUID_NAMESPACE,
};
pub use interface::{CoSimulation, ModelExchange};
pub use model_structure::{ModelStructure, Unknown, Unknowns};
pub use root::ModelDescription;
pub use type_definitions::{EnumerationType, SimpleType, TypeDefinitions};
pub use variable::{
    BooleanAttributes, EnumerationAttributes, IntegerAttributes, ModelVariables, RealAttributes,
    ScalarVariable, StringAttributes, VariableKind,
};
