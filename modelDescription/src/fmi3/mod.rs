//! The FMI 3.0 `modelDescription.xml` as typed Rust data, beside the FMI 2.0 one in [`crate::fmi2`].
//!
//! The parts FMI 3.0 changed have their own types here: the root (`instantiationToken` for
//! `guid`, no `numberOfEventIndicators`), `<CoSimulation>` (new flags, `FMUState` spelled with
//! a capital S), `<TypeDefinitions>` (`<EnumerationType>` instead of `<SimpleType>`), the
//! variables (one element per type, `<Float64>`, `<Int32>`, ..., instead of
//! `<ScalarVariable>`) and `<ModelStructure>` (`<Output>`, `<InitialUnknown>` by value
//! reference instead of lists of `<Unknown>` by index). What FMI 3.0 kept is shared with
//! FMI 2.0 and re-exported here: units, log categories, the default experiment, the
//! enumeration items and the causality, variability and initial attributes; the writing and
//! reading (same layout, same floating-point text) and the token's hash are shared too.
//!
//! Written from the FMI 3.0.2 schema (`schema/*.xsd` of the standard at tag v3.0.2).

mod interface;
mod model_structure;
mod root;
mod type_definitions;
mod variable;

pub use crate::{
    BaseUnit, Category, Causality, DefaultExperiment, DisplayUnit, Error, Initial, Item, LogCategories, Unit,
    UnitDefinitions, Variability,
};
pub use interface::{CoSimulation, ModelExchange};
pub use model_structure::{ModelStructure, Unknown};
pub use root::ModelDescription;
pub use type_definitions::{EnumerationType, Float64Type, TypeDefinition, TypeDefinitions};
pub use variable::{Boolean, Enumeration, Float64, Int32, ModelVariables, Shared, Variable};
