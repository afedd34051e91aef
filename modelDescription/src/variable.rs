//! What a variable of both versions shares: the attributes of FMI 2.0's `<ScalarVariable>`
//! and FMI 3.0's `fmi3AbstractVariable` with `initial`, declared once by `variable_attributes!`.

/// Declares a variable's struct: `name`, `valueReference`, `description`, `causality`,
/// `variability` and `initial`, the same attributes in the same order in both versions,
/// followed by the given fields. The caller gives the derives.
macro_rules! variable_attributes {
    ($(#[$meta:meta])* $element:ident { $($(#[$field_meta:meta])* $field:ident: $ty:ty,)* }) => {
        $(#[$meta])*
        pub struct $element {
            #[serde(rename = "@name")]
            pub name: String,
            /// Handle of the variable in the get and set functions: unique per base type in
            /// FMI 2.0, across all variables of the FMU in FMI 3.0 (FMI 3.0.2, 2.4.7).
            #[serde(rename = "@valueReference")]
            pub value_reference: u32,
            #[serde(rename = "@description", default, skip_serializing_if = "Option::is_none")]
            pub description: Option<String>,
            /// Absent means `local`.
            #[serde(rename = "@causality", default, skip_serializing_if = "Option::is_none")]
            pub causality: Option<$crate::Causality>,
            /// Absent means `continuous` (in FMI 3.0 for Float64; `discrete` for the other
            /// types).
            #[serde(rename = "@variability", default, skip_serializing_if = "Option::is_none")]
            pub variability: Option<$crate::Variability>,
            #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
            pub initial: Option<$crate::Initial>,
            $($(#[$field_meta])* pub $field: $ty,)*
        }
    };
}
