//! `modelDescription.xml` as typed Rust data: FMI 2.0 in [`fmi2`], FMI 3.0 in [`fmi3`], side by side
//! with the same file names for the same elements, and what both versions share at the root.
//!
//! An FMU's model description is its contract with the importing tool: the
//! variables, their value references, units and start values, and the
//! capabilities of the Co-Simulation interface. Keeping it as plain Rust data
//! lets the FMU code and the packaging step share one definition instead of a
//! hand-maintained XML file that can drift from the binary.
//!
//! [`fmi2::ModelDescription::to_xml`] writes the XML deterministically (same data,
//! same bytes) with the child elements in the order the XSD demands,
//! and [`fmi2::ModelDescription::from_xml`] reads it back. Serialization goes through
//! serde and quick-xml; the serde field names follow quick-xml's conventions
//! (`@name` for attributes, `$value` for the choice element of a
//! `ScalarVariable`).
//!
//! Floating-point attributes are written in Rust's shortest round-trip form
//! (`0.0833`, `1000`, `0.0001`), switching to exponent form (`1e-7`, `1e16`)
//! outside `[1e-5, 1e16)`, and `INF`/`-INF`/`NaN` as in XML Schema, so that
//! reading back yields the same bits.
//!
//! [`fmi2::ModelDescription::computed_guid`] derives the `guid` from the description
//! itself, so any change of interface gives a new GUID and an unchanged
//! interface keeps its GUID across builds (FMI 3.0: the `instantiationToken`).
//!
//! ```
//! use model_description::fmi2::*;
//!
//! let md = ModelDescription {
//!     model_name: "Gain".to_owned(),
//!     co_simulation: Some(CoSimulation {
//!         model_identifier: "gain".to_owned(),
//!         ..Default::default()
//!     }),
//!     model_variables: ModelVariables {
//!         variables: vec![ScalarVariable {
//!             name: "k".to_owned(),
//!             value_reference: 0,
//!             description: Some("Gain factor".to_owned()),
//!             causality: Some(Causality::Parameter),
//!             variability: Some(Variability::Fixed),
//!             initial: None,
//!             can_handle_multiple_set_per_time_instant: None,
//!             kind: VariableKind::Real(RealAttributes {
//!                 start: Some(2.5),
//!                 ..Default::default()
//!             }),
//!         }],
//!     },
//!     ..Default::default()
//! }
//! .with_computed_guid();
//!
//! let xml = md.to_xml()?;
//! assert!(xml.contains(r#"<Real start="2.5"/>"#));
//! assert_eq!(ModelDescription::from_xml(&xml)?, md);
//! # Ok::<(), model_description::Error>(())
//! ```

// One file per part of the schema. What FMI 2.0 and FMI 3.0 share (the units, the log
// categories, the default experiment, the enumeration items, the causality, variability and
// initial attributes, the writing and reading, the fingerprint) is here and re-exported by both
// version modules, so that `fmi2::Unit` and `fmi3::Unit` name the same type.
#[macro_use]
mod root;
#[macro_use]
mod interface;
#[macro_use]
mod variable;

pub mod fmi2;
pub mod fmi3;

mod default_experiment;
mod enums;
mod guid;
mod items;
mod log_categories;
mod units;
mod values;
mod xml;

pub use default_experiment::DefaultExperiment;
pub use enums::{Causality, Initial, Variability};
pub use guid::GUID_NAMESPACE;
pub use items::Item;
pub use log_categories::{Category, LogCategories};
pub use root::ModelAttributes;
pub use units::{BaseUnit, DisplayUnit, Unit, UnitDefinitions};
pub use xml::Error;
