//! `interface_types!`: the interface-type elements of a version (`<ModelExchange>`,
//! `<CoSimulation>`), whose shared attributes are declared once.

/// Declares each interface-type element of a version as a struct with the version's shared
/// attributes, then its own, then the shared attributes the XSD lists after the own ones (FMI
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
