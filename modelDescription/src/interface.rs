//! `interface_types!`: the interface-type elements of a version (`<ModelExchange>`,
//! `<CoSimulation>`), whose shared attributes are declared once.

/// Declares each interface-type element of a version as a struct with the attributes every
/// version's interface types start with (`modelIdentifier`, `needsExecutionTool`), the
/// version's shared attributes, then its own, then the shared attributes the XSD lists after the own ones (FMI
/// 2.0 puts some of its common flags after the interface's own). Fields are given as written
/// in a struct (attributes, `pub`, name, type, trailing comma); serde writes them in this
/// order, which keeps the XML in XSD order. Each struct derives `Debug`, `Clone`, `Default`,
/// `PartialEq`, `Serialize` and `Deserialize`.
macro_rules! interface_types {
    (
        shared { $($shared:tt)* }
        shared after own { $($after:tt)* }
        $(#[$meta:meta])* $name:ident { $($own:tt)* }
        $($rest:tt)*
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
        pub struct $name {
            /// The name of the shared library in `binaries/<platform>/` (in FMI 2.0 also the
            /// prefix of the exported C functions).
            #[serde(rename = "@modelIdentifier")]
            pub model_identifier: String,
            #[serde(
                rename = "@needsExecutionTool",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub needs_execution_tool: Option<bool>,
            $($shared)*
            $($own)*
            $($after)*
        }

        interface_types! {
            shared { $($shared)* }
            shared after own { $($after)* }
            $($rest)*
        }
    };
    (shared { $($shared:tt)* } shared after own { $($after:tt)* }) => {};
}
