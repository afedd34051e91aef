//! Enumeration items by name: a master names an item ("SMC") and takes its value from the FMU's
//! TypeDefinitions, so that the numbers a model chose for its items are written down only there:
//! the lookups and errors both versions' libraries share.

use crate::{Error, Result};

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
