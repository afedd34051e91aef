//! A loaded FMI 3.0 FMU: its modelDescription.xml read, the library of
//! `binaries/<platform tuple>/` opened with every fmi3 function the host calls resolved, its
//! variables and enumeration items by name, and `fmi3InstantiateCoSimulation`.

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::archive::TempDir;
use crate::dynlib::{self, cstr};
use crate::fmi3::description::{Description, EnumerationType};
use crate::fmi3::ffi::{Boolean, Functions};
use crate::fmi3::{logger, Instance};
use crate::interface::Interface;
use crate::logger::Environment;
use crate::{items, locate, xml, Error, Options, Result, Status, Type, Variable, Version};

/// What an instance and its library share. Field order is drop order: the shared library is
/// closed before the directory it was extracted to is removed.
pub(crate) struct Shared {
    pub(crate) functions: Functions,
    _library: libloading::Library,
    description: Description,
    interface: Interface,
    root: PathBuf,
    resource_path: CString,
    token: CString,
    _extracted: Option<TempDir>,
}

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
    let extension = facts::fmi3_platform(PLATFORM).map_or(std::env::consts::DLL_EXTENSION, |p| p.extension);
    root.join("binaries")
        .join(PLATFORM)
        .join(format!("{identifier}.{extension}"))
}

impl Library {
    /// Loads a `.fmu` archive (extracted to a temporary directory, removed when the library and
    /// its last instance are dropped) or an extracted FMU directory.
    pub fn load(path: impl AsRef<Path>) -> Result<Library> {
        Self::open(path.as_ref(), false)
    }

    /// Loads the packaged FMI 3.0 `<identifier>.fmu` (see [`crate::packaged3`]).
    pub fn load_packaged(identifier: &str) -> Result<Library> {
        Self::load(locate::packaged3(identifier)?)
    }

    /// Like [`Library::load`], but the shared library stays mapped after it is closed
    /// (`RTLD_NODELETE`), so that a leak checker's report at exit can still name the FMU's
    /// functions.
    pub fn load_resident(path: impl AsRef<Path>) -> Result<Library> {
        Self::open(path.as_ref(), true)
    }

    fn open(path: &Path, resident: bool) -> Result<Library> {
        let load = |e: String| Error::Load(format!("{}: {e}", path.display()));
        let (root, extracted) = locate::root(path).map_err(load)?;
        let xml = std::fs::read_to_string(root.join("modelDescription.xml"))
            .map_err(|e| load(format!("cannot read modelDescription.xml: {e}")))?;
        let version = xml::fmi_version(&xml).map_err(load)?;
        if Version::of_attribute(&version) != Some(Version::Fmi3) {
            return Err(load(format!(
                "fmiVersion is {version:?}, not 3.x: an FMI 2.0 FMU loads with fmu_host::Library"
            )));
        }
        let description = Description::from_xml(&xml).map_err(load)?;
        let identifier = description
            .co_simulation
            .clone()
            .ok_or_else(|| load("modelDescription.xml has no <CoSimulation> element".into()))?;
        let so = binary_path(&root, &identifier);
        let library =
            dynlib::open(&so, resident).map_err(|e| load(format!("cannot load {}: {e}", so.display())))?;
        // SAFETY: an FMI 3.0 FMU exports its functions with the types of the standard's headers.
        let functions =
            unsafe { Functions::resolve(&library) }.map_err(|e| load(format!("{}: {e}", so.display())))?;
        // SAFETY: fmi3GetVersion takes no argument and returns a static string.
        let version = unsafe { cstr((functions.get_version)()) };
        if !version.starts_with("3.") {
            return Err(load(format!("fmi3GetVersion returns {version:?}, not \"3.x\"")));
        }
        let interface = Interface::new(description.variables.clone());
        // 3.0.2, 2.3.1: resourcePath is a native absolute path with a trailing separator.
        let absolute = std::path::absolute(&root).unwrap_or_else(|_| root.clone());
        let mut resources = absolute.join("resources").into_os_string();
        resources.push(std::path::MAIN_SEPARATOR_STR);
        let resource_path = CString::new(resources.to_string_lossy().into_owned())
            .map_err(|_| load("the path contains a NUL byte".into()))?;
        let token = CString::new(description.instantiation_token.clone())
            .map_err(|_| load("the instantiationToken contains a NUL byte".into()))?;
        Ok(Library {
            shared: Arc::new(Shared {
                functions,
                _library: library,
                description,
                interface,
                root,
                resource_path,
                token,
                _extracted: extracted,
            }),
        })
    }

    /// What the host read from modelDescription.xml.
    pub fn description(&self) -> &Description {
        &self.shared.description
    }

    /// The `modelName`.
    pub fn model_name(&self) -> &str {
        &self.shared.description.model_name
    }

    /// The instantiationToken from modelDescription.xml.
    pub fn instantiation_token(&self) -> &str {
        &self.shared.description.instantiation_token
    }

    /// The directory the FMU was loaded from (the extraction directory for a `.fmu`).
    pub fn root(&self) -> &Path {
        &self.shared.root
    }

    /// Every variable, in the order of ModelVariables (`time` first in this project's FMUs).
    pub fn variables(&self) -> &[Variable] {
        self.shared.interface.variables()
    }

    /// The value references of the outputs of base type `ty`, in the order of ModelVariables.
    pub fn outputs(&self, ty: Type) -> Vec<u32> {
        self.shared.interface.outputs(ty)
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.shared.interface.variable(name)
    }

    /// The value reference of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.variable(name).map(|v| v.vr)
    }

    /// The value references of `names`; names the first unknown one.
    pub fn vrs<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<u32>> {
        self.shared.interface.vrs(names)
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

    /// The resolved C functions, for tests that call the API directly.
    pub fn functions(&self) -> &Functions {
        &self.shared.functions
    }

    /// `fmi3GetVersion`.
    pub fn version(&self) -> String {
        // SAFETY: no argument; returns a static string.
        unsafe { cstr((self.shared.functions.get_version)()) }
    }

    /// `fmi3InstantiateCoSimulation`, debug logging off.
    pub fn instantiate(&self, name: &str) -> Result<Instance> {
        self.instantiate_with(name, Options::default())
    }

    /// `fmi3InstantiateCoSimulation` with `options`: no event mode, no early return, no
    /// intermediate variables (this project's FMUs offer none of them).
    pub fn instantiate_with(&self, name: &str, options: Options) -> Result<Instance> {
        let c_name = CString::new(name).map_err(|_| Error::Usage("the name contains a NUL byte".into()))?;
        let env = Environment::new(name, options.echo, options.callback);
        let f = &self.shared.functions;
        // SAFETY: valid strings and callback; the environment outlives the instance (both are
        // owned by the returned Instance, which frees the instance first).
        let c = unsafe {
            (f.instantiate_co_simulation)(
                c_name.as_ptr(),
                self.shared.token.as_ptr(),
                self.shared.resource_path.as_ptr(),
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
        };
        if c.is_null() {
            return Err(Error::Call {
                function: "fmi3InstantiateCoSimulation",
                status: Status::Error,
                messages: env.texts_since(0),
            });
        }
        Ok(Instance::new(self.shared.clone(), c, env))
    }
}
