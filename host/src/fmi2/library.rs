//! A loaded FMI 2.0 FMU: its modelDescription.xml read by the host's own reader, the library
//! of `binaries/<platform>/` opened with every `fmi2*` function resolved, its variables and
//! enumeration items by name, and `fmi2Instantiate` (Co-Simulation or Model Exchange).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::dynlib::cstr;
use crate::fmi2::description::{Description, EnumerationType};
use crate::fmi2::ffi::{self, Boolean, CallbackFunctions, Functions, MeFunctions};
use crate::fmi2::{logger, Instance};
use crate::library::{library_methods, Import};
use crate::{archive, items, Error, Options, Result, Type, Variable, Version};

/// FMI 2.0 to the opening code both versions share.
pub(crate) struct Fmi2;

impl Import for Fmi2 {
    type Functions = Functions;
    type MeFunctions = MeFunctions;
    type Description = Description;
    const VERSION: Version = Version::Fmi2;
    const TOKEN: &'static str = "GUID";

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
        &description.guid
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
        // SAFETY: fmi2GetVersion takes no argument and returns a static string.
        let version = unsafe { cstr((functions.get_version)()) };
        if version == "2.0" {
            Ok(())
        } else {
            Err(format!("fmi2GetVersion returns {version:?}, not \"2.0\""))
        }
    }

    fn resources(resources: &Path) -> String {
        // FMI 2.0.4, 2.1.5: fmuResourceLocation is a URI.
        archive::file_uri(resources)
    }
}

/// What an instance and its library share.
pub(crate) type Shared = crate::library::Shared<Fmi2>;

/// A loaded FMI 2.0 FMU: its shared library, resolved functions and model description. Cheap
/// to clone; instances keep the library loaded.
#[derive(Clone)]
pub struct Library {
    shared: Arc<Shared>,
}

/// The platform folder of `binaries/` whose library this build of the host loads.
pub const PLATFORM: &str = facts::THIS_FMI2_PLATFORM;

library_methods!(
    Version::Fmi2,
    "fmi2GetVersion",
    "fmi2Instantiate (Co-Simulation)",
    "fmi2Instantiate (Model Exchange)"
);

impl Library {
    /// The GUID from modelDescription.xml.
    pub fn guid(&self) -> &str {
        &self.shared.description.guid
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
    pub fn type_item(&self, type_name: &str, item: &str) -> Result<i32> {
        let items = &self.enumeration_type(type_name)?.items;
        items::item_value(type_name, items.iter().map(|i| (i.name.as_str(), i.value)), item)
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
    /// declared type (with [`Instance::set_integer`]).
    pub fn variable_item(&self, variable: &str, item: &str) -> Result<i32> {
        self.type_item(self.declared_type(variable)?, item)
    }

    /// `fmi2GetTypesPlatform`.
    pub fn types_platform(&self) -> String {
        // SAFETY: no argument; returns a static string.
        unsafe { cstr((self.shared.functions.get_types_platform)()) }
    }

    /// `fmi2Instantiate` as a Co-Simulation slave with `options`.
    pub fn instantiate_with(&self, name: &str, options: Options) -> Result<Instance> {
        self.instantiate_as(name, options, ffi::CO_SIMULATION)
    }

    /// `fmi2Instantiate` as a Model Exchange instance with `options`; a usage error if the FMU
    /// declares no `<ModelExchange>`.
    pub fn instantiate_model_exchange_with(&self, name: &str, options: Options) -> Result<Instance> {
        if self.shared.me.is_none() {
            return Err(crate::model_exchange::not_declared(
                "fmi2Instantiate(fmi2ModelExchange)",
            ));
        }
        self.instantiate_as(name, options, ffi::MODEL_EXCHANGE)
    }

    /// `fmi2Instantiate` of the `fmi2Type` `kind`.
    fn instantiate_as(&self, name: &str, options: Options, kind: std::ffi::c_int) -> Result<Instance> {
        let f = &self.shared.functions;
        self.instantiate_by("fmi2Instantiate", name, options, |c_name, options, env| {
            let callbacks = CallbackFunctions {
                logger: Some(logger::c_logger()),
                allocate_memory: Some(calloc),
                free_memory: Some(free),
                step_finished: None,
                component_environment: env.as_ptr(),
            };
            // SAFETY: valid strings and callbacks; the environment outlives the instance (both
            // are owned by the returned Instance, which frees the instance first).
            unsafe {
                (f.instantiate)(
                    c_name,
                    kind,
                    self.shared.token.as_ptr(),
                    self.shared.resources.as_ptr(),
                    &callbacks,
                    Boolean::from(options.visible),
                    Boolean::from(options.logging_on),
                )
            }
        })
    }
}

/// The library of the FMU extracted to `root` that this build of the host loads:
/// `binaries/<PLATFORM>/<identifier>.<extension>`.
pub fn binary_path(root: &Path, identifier: &str) -> PathBuf {
    let extension = facts::FMI2.platform(PLATFORM).map_or("so", |p| p.extension);
    root.join("binaries")
        .join(PLATFORM)
        .join(format!("{identifier}.{extension}"))
}

/// Host memory functions for `fmi2CallbackFunctions` (masters pass them even when the FMU says
/// it does not use them).
unsafe extern "C" fn calloc(n: usize, size: usize) -> *mut std::ffi::c_void {
    // SAFETY: plain libc allocation.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut std::ffi::c_void) {
    // SAFETY: `p` came from `calloc` above, or is NULL.
    unsafe { libc::free(p) }
}
