//! Resolving a table of C functions from a shared library, naming every missing one: the
//! `functions!` macro that both FMI versions' function tables are written with.

/// Declares `pub struct Functions` (or the struct named before the version) with one field per
/// `field: "symbol" => type` line, and its `resolve`, which finds them all or names all the
/// missing ones ("`n` of the `N` `version` functions missing: ...").
macro_rules! functions {
    ($version:literal; $($rest:tt)*) => {
        $crate::symbols::functions! { Functions, $version; $($rest)* }
    };
    ($name:ident, $version:literal; $($field:ident: $symbol:literal => $ty:ty,)*) => {
        #[doc = concat!("Every ", $version, " function the host calls, resolved from the shared")]
        /// library. The pointers are valid while the library that resolved them is alive.
        #[derive(Clone, Copy)]
        pub struct $name {
            $(
                #[doc = concat!("`", $symbol, "`.")]
                pub $field: $ty,
            )*
        }

        impl $name {
            /// The C names, in the order of the standard's header.
            pub const NAMES: &'static [&'static str] = &[$($symbol),*];

            /// Resolves every function; names all the missing ones if any is.
            ///
            /// # Safety
            #[doc = concat!("The library's symbols must have the types of the ", $version, " headers.")]
            pub(crate) unsafe fn resolve(lib: &libloading::Library) -> Result<$name, String> {
                let mut missing = Vec::new();
                $(
                    // SAFETY: the caller vouches for the symbol's type.
                    let $field: Option<$ty> = match unsafe { lib.get::<$ty>($symbol) } {
                        Ok(symbol) => Some(*symbol),
                        Err(_) => {
                            missing.push($symbol);
                            None
                        }
                    };
                )*
                let missing_list = missing.join(", ");
                let absent = || format!(
                    "{} of the {} {} functions missing: {missing_list}",
                    missing.len(),
                    Self::NAMES.len(),
                    $version,
                );
                Ok($name {
                    $($field: $field.ok_or_else(absent)?,)*
                })
            }
        }
    };
}

pub(crate) use functions;
