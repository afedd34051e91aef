//! A loaded FMI 3.0 FMU: its modelDescription.xml read, the library of
//! `binaries/<platform tuple>/` opened with every fmi3 function the host calls resolved, its
//! variables and enumeration items by name, `fmi3InstantiateCoSimulation` and
//! `fmi3InstantiateModelExchange`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::dynlib::cstr;
use crate::fmi3::description::{Description, EnumerationType};
use crate::fmi3::ffi::{Boolean, Functions, MeFunctions};
use crate::fmi3::{logger, Instance};
use crate::library::{library_methods, Import};
use crate::{items, Error, Options, Result, Type, Variable, Version};

/// FMI 3.0 to the opening code both versions share.
pub(crate) struct Fmi3;

impl Import for Fmi3 {
    type Functions = Functions;
    type MeFunctions = MeFunctions;
    type Description = Description;
    const VERSION: Version = Version::Fmi3;
    const TOKEN: &'static str = "instantiationToken";

    fn read(xml: &str) -> std::result::Result<Description, String> {
        Description::from_xml(xml)
    }

    fn identifier(description: &Description) -> Option<&str> {
        description.co_simulation.as_deref()
    }

    fn me_identifier(description: &Description) -> Option<&str> {
        description.model_exchange.as_deref()
    }

    fn token(description: &Description) -> &str {
        &description.instantiation_token
    }

    fn variables(description: &Description) -> Vec<Variable> {
        description.variables.clone()
    }

    fn binary_path(root: &Path, identifier: &str) -> PathBuf {
        binary_path(root, identifier)
    }

    unsafe fn resolve(library: &libloading::Library) -> std::result::Result<Functions, String> {
        // SAFETY: the caller vouches for the symbols' types.
        unsafe { Functions::resolve(library) }
    }

    unsafe fn resolve_me(library: &libloading::Library) -> std::result::Result<MeFunctions, String> {
        // SAFETY: the caller vouches for the symbols' types.
        unsafe { MeFunctions::resolve(library) }
    }

    fn check_version(functions: &Functions) -> std::result::Result<(), String> {
        // SAFETY: fmi3GetVersion takes no argument and returns a static string.
        let version = unsafe { cstr((functions.get_version)()) };
        if version.starts_with("3.") {
            Ok(())
        } else {
            Err(format!("fmi3GetVersion returns {version:?}, not \"3.x\""))
        }
    }

    fn resources(resources: &Path) -> String {
        // 3.0.2, 2.3.1: resourcePath is a native absolute path with a trailing separator.
        let mut path = resources.as_os_str().to_owned();
        path.push(std::path::MAIN_SEPARATOR_STR);
        path.to_string_lossy().into_owned()
    }
}

/// What an instance and its library share.
pub(crate) type Shared = crate::library::Shared<Fmi3>;

/// A loaded FMI 3.0 FMU: its shared library, resolved functions and model description. Cheap
/// to clone; instances keep the library loaded.
#[derive(Clone)]
pub struct Library {
    shared: Arc<Shared>,
}

/// The FMI 3.0 platform tuple of this build, `<arch>-<sys>` (3.0.2, 2.5.1.4): the folder of
/// `binaries/` whose library this host loads.
pub const PLATFORM: &str = facts::THIS_FMI3_PLATFORM;

/// The library of the FMI 3.0 FMU extracted to `root` that this build of the host loads:
/// `binaries/<PLATFORM>/<identifier>.<extension>`.
pub fn binary_path(root: &Path, identifier: &str) -> PathBuf {
    let extension = facts::FMI3
        .platform(PLATFORM)
        .map_or(std::env::consts::DLL_EXTENSION, |p| p.extension);
    root.join("binaries")
        .join(PLATFORM)
        .join(format!("{identifier}.{extension}"))
}

library_methods!(
    Version::Fmi3,
    "fmi3GetVersion",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange"
);

impl Library {
    /// The instantiationToken from modelDescription.xml.
    pub fn instantiation_token(&self) -> &str {
        &self.shared.description.instantiation_token
    }

    /// The enumeration type `type_name` of TypeDefinitions.
    pub fn enumeration_type(&self, type_name: &str) -> Result<&EnumerationType> {
        self.shared
            .description
            .enumeration_types
            .iter()
            .find(|t| t.name == type_name)
            .ok_or_else(|| items::no_type(type_name))
    }

    /// The value of the item `item` of the enumeration type `type_name`.
    pub fn type_item(&self, type_name: &str, item: &str) -> Result<i64> {
        let items = &self.enumeration_type(type_name)?.items;
        items::item_value(type_name, items.iter().map(|(n, v)| (n.as_str(), *v)), item)
    }

    /// The declared type of the Enumeration variable `variable`.
    pub fn declared_type(&self, variable: &str) -> Result<&str> {
        let v = self
            .variable(variable)
            .ok_or_else(|| Error::no_variable(variable))?;
        match (v.ty, self.shared.description.declared_types.get(variable)) {
            (Type::Enumeration, Some(t)) => Ok(t),
            _ => Err(items::not_an_enumeration(variable)),
        }
    }

    /// The value that sets the Enumeration variable `variable` to the item `item` of its
    /// declared type (with [`Instance::set_int64`]).
    pub fn variable_item(&self, variable: &str, item: &str) -> Result<i64> {
        self.type_item(self.declared_type(variable)?, item)
    }

    /// `fmi3InstantiateCoSimulation` with `options`: no event mode, no early return, no
    /// intermediate variables (this project's FMUs offer none of them).
    pub fn instantiate_with(&self, name: &str, options: Options) -> Result<Instance> {
        let f = &self.shared.functions;
        self.instantiate_by(
            "fmi3InstantiateCoSimulation",
            name,
            options,
            |c_name, options, env| {
                // SAFETY: valid strings and callback; the environment outlives the instance (both
                // are owned by the returned Instance, which frees the instance first).
                unsafe {
                    (f.instantiate_co_simulation)(
                        c_name,
                        self.shared.token.as_ptr(),
                        self.shared.resources.as_ptr(),
                        Boolean::from(options.visible),
                        Boolean::from(options.logging_on),
                        0,
                        0,
                        std::ptr::null(),
                        0,
                        env.as_ptr(),
                        Some(logger::callback()),
                        None,
                    )
                }
            },
        )
    }

    /// `fmi3InstantiateModelExchange` with `options`; a usage error if the FMU declares no
    /// `<ModelExchange>`.
    pub fn instantiate_model_exchange_with(&self, name: &str, options: Options) -> Result<Instance> {
        const FUNCTION: &str = "fmi3InstantiateModelExchange";
        let me = self
            .shared
            .me
            .as_ref()
            .ok_or_else(|| crate::model_exchange::not_declared(FUNCTION))?;
        self.instantiate_by(FUNCTION, name, options, |c_name, options, env| {
            // SAFETY: as for Co-Simulation.
            unsafe {
                (me.instantiate_model_exchange)(
                    c_name,
                    self.shared.token.as_ptr(),
                    self.shared.resources.as_ptr(),
                    Boolean::from(options.visible),
                    Boolean::from(options.logging_on),
                    env.as_ptr(),
                    Some(logger::callback()),
                )
            }
        })
    }
}
