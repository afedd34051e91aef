//! Enumeration items by name: a master names an item ("SMC") and takes its value from the FMU's
//! TypeDefinitions, so that the numbers a model chose for its items are written down only there.

use model_description::fmi2::{EnumerationType, VariableKind};

use crate::{Error, Library, Result};

impl Library {
    /// The enumeration type `type_name` of TypeDefinitions.
    pub fn enumeration_type(&self, type_name: &str) -> Result<&EnumerationType> {
        self.model_description()
            .type_definitions
            .iter()
            .flat_map(|t| &t.simple_types)
            .find(|t| t.name == type_name)
            .map(|t| &t.enumeration)
            .ok_or_else(|| no_type(type_name))
    }

    /// The value of the item `item` of the enumeration type `type_name`.
    pub fn type_item(&self, type_name: &str, item: &str) -> Result<i32> {
        let items = &self.enumeration_type(type_name)?.items;
        item_value(type_name, items.iter().map(|i| (i.name.as_str(), i.value)), item)
    }

    /// The declared type of the Enumeration variable `variable`.
    pub fn declared_type(&self, variable: &str) -> Result<&str> {
        let v = self
            .scalar_variable(variable)
            .ok_or_else(|| Error::no_variable(variable))?;
        match &v.kind {
            VariableKind::Enumeration(e) => Ok(&e.declared_type),
            _ => Err(not_an_enumeration(variable)),
        }
    }

    /// The value that sets the Enumeration variable `variable` to the item `item` of its
    /// declared type (with [`crate::Instance::set_integer`]).
    pub fn variable_item(&self, variable: &str, item: &str) -> Result<i32> {
        self.type_item(self.declared_type(variable)?, item)
    }
}

/// The value of the item `item` among `items` (name, value) of the type `type_name`; the error
/// lists the items there are.
pub(crate) fn item_value<'a, V: Copy>(
    type_name: &str,
    items: impl Iterator<Item = (&'a str, V)> + Clone,
    item: &str,
) -> Result<V> {
    items
        .clone()
        .find(|(name, _)| *name == item)
        .map(|(_, value)| value)
        .ok_or_else(|| {
            let names: Vec<&str> = items.map(|(name, _)| name).collect();
            Error::Usage(format!(
                "the enumeration type {type_name:?} has no item {item:?} (its items: {})",
                names.join(", ")
            ))
        })
}

/// The error for an enumeration type the FMU does not have.
pub(crate) fn no_type(type_name: &str) -> Error {
    Error::Usage(format!("the FMU has no enumeration type {type_name:?}"))
}

/// The error for a variable that is not an Enumeration.
pub(crate) fn not_an_enumeration(variable: &str) -> Error {
    Error::Usage(format!("{variable:?} is not an Enumeration variable"))
}
