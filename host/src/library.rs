//! A loaded FMU: its model description read, its shared library opened with every `fmi2*`
//! function resolved, its variables by name, and `fmi2Instantiate`.

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use model_description::fmi2::{ModelDescription, ScalarVariable};

use crate::archive::{self, TempDir};
use crate::dynlib::{self, cstr};
use crate::ffi::{self, Boolean, CallbackFunctions, Functions};
use crate::interface::Interface;
use crate::logger::{self, Environment};
use crate::{locate, xml, Error, Instance, Options, Result, Status, Type, Variable, Version};

/// What an instance and its library share. Field order is drop order: the shared library is
/// closed before the directory it was extracted to is removed.
pub(crate) struct Shared {
    pub(crate) functions: Functions,
    _library: libloading::Library,
    description: ModelDescription,
    interface: Interface,
    root: PathBuf,
    resource_uri: CString,
    guid: CString,
    _extracted: Option<TempDir>,
}

/// A loaded FMU: its shared library, resolved functions and model description. Cheap to clone;
/// instances keep the library loaded.
#[derive(Clone)]
pub struct Library {
    shared: Arc<Shared>,
}

/// The platform folder of `binaries/` whose library this build of the host loads.
pub const PLATFORM: &str = facts::THIS_PLATFORM;

impl Library {
    /// Loads a `.fmu` archive (extracted to a temporary directory, removed when the library and
    /// its last instance are dropped) or an extracted FMU directory.
    pub fn load(path: impl AsRef<Path>) -> Result<Library> {
        Self::open(path.as_ref(), false)
    }

    /// Loads the packaged `<identifier>.fmu` (see [`crate::packaged`]).
    pub fn load_packaged(identifier: &str) -> Result<Library> {
        Self::load(locate::packaged(identifier)?)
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
        let xml_path = root.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| load(format!("cannot read modelDescription.xml: {e}")))?;
        if let Ok(v) = xml::fmi_version(&xml) {
            if Version::of_attribute(&v) == Some(Version::Fmi3) {
                return Err(load(format!(
                    "fmiVersion is {v:?}: an FMI 3.0 FMU loads with fmu_host::fmi3::Library"
                )));
            }
        }
        let description = ModelDescription::from_xml(&xml).map_err(|e| load(e.to_string()))?;
        let identifier = description
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.clone())
            .ok_or_else(|| load("modelDescription.xml has no <CoSimulation> element".into()))?;
        let so = binary_path(&root, &identifier);
        let library =
            dynlib::open(&so, resident).map_err(|e| load(format!("cannot load {}: {e}", so.display())))?;
        // SAFETY: an FMU exports the FMI 2.0 functions with the types of the standard's headers.
        let functions =
            unsafe { Functions::resolve(&library) }.map_err(|e| load(format!("{}: {e}", so.display())))?;
        // SAFETY: fmi2GetVersion takes no argument and returns a static string.
        let version = unsafe { cstr((functions.get_version)()) };
        if version != "2.0" {
            return Err(load(format!("fmi2GetVersion returns {version:?}, not \"2.0\"")));
        }
        let interface = Interface::new(
            description
                .model_variables
                .variables
                .iter()
                .map(Variable::from_scalar)
                .collect(),
        );
        let absolute = std::path::absolute(&root).unwrap_or_else(|_| root.clone());
        let resource_uri = CString::new(archive::file_uri(&absolute.join("resources")))
            .map_err(|_| load("the path contains a NUL byte".into()))?;
        let guid = CString::new(description.guid.clone())
            .map_err(|_| load("the GUID contains a NUL byte".into()))?;
        Ok(Library {
            shared: Arc::new(Shared {
                functions,
                _library: library,
                description,
                interface,
                root,
                resource_uri,
                guid,
                _extracted: extracted,
            }),
        })
    }

    /// The FMU's modelDescription.xml.
    pub fn model_description(&self) -> &ModelDescription {
        &self.shared.description
    }

    /// The GUID from modelDescription.xml.
    pub fn guid(&self) -> &str {
        &self.shared.description.guid
    }

    /// The directory the FMU was loaded from (the extraction directory for a `.fmu`).
    pub fn root(&self) -> &Path {
        &self.shared.root
    }

    /// Every variable, in the order of ModelVariables.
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

    /// The variable called `name` as modelDescription.xml declares it.
    pub fn scalar_variable(&self, name: &str) -> Option<&ScalarVariable> {
        let i = self.shared.interface.index(name)?;
        self.shared.description.model_variables.variables.get(i)
    }

    /// The value reference of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.variable(name).map(|v| v.vr)
    }

    /// The value references of `names`; names the first unknown one.
    pub fn vrs<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<u32>> {
        self.shared.interface.vrs(names)
    }

    /// The resolved C functions, for tests that call the API directly.
    pub fn functions(&self) -> &Functions {
        &self.shared.functions
    }

    /// `fmi2GetTypesPlatform`.
    pub fn types_platform(&self) -> String {
        // SAFETY: no argument; returns a static string.
        unsafe { cstr((self.shared.functions.get_types_platform)()) }
    }

    /// `fmi2GetVersion`.
    pub fn version(&self) -> String {
        // SAFETY: as above.
        unsafe { cstr((self.shared.functions.get_version)()) }
    }

    /// `fmi2Instantiate` as a Co-Simulation slave, debug logging off.
    pub fn instantiate(&self, name: &str) -> Result<Instance> {
        self.instantiate_with(name, Options::default())
    }

    /// `fmi2Instantiate` with `options`.
    pub fn instantiate_with(&self, name: &str, options: Options) -> Result<Instance> {
        let c_name = CString::new(name).map_err(|_| Error::Usage("the name contains a NUL byte".into()))?;
        let env = Environment::new(name, options.echo, options.callback);
        let callbacks = CallbackFunctions {
            logger: Some(logger::c_logger()),
            allocate_memory: Some(calloc),
            free_memory: Some(free),
            step_finished: None,
            component_environment: env.as_ptr(),
        };
        let f = &self.shared.functions;
        // SAFETY: valid strings and callbacks; the environment outlives the instance (both are
        // owned by the returned Instance, which frees the instance first).
        let c = unsafe {
            (f.instantiate)(
                c_name.as_ptr(),
                ffi::CO_SIMULATION,
                self.shared.guid.as_ptr(),
                self.shared.resource_uri.as_ptr(),
                &callbacks,
                Boolean::from(options.visible),
                Boolean::from(options.logging_on),
            )
        };
        if c.is_null() {
            return Err(Error::Call {
                function: "fmi2Instantiate",
                status: Status::Error,
                messages: env.texts_since(0),
            });
        }
        Ok(Instance::new(self.shared.clone(), c, env))
    }
}

/// The library of the FMU extracted to `root` that this build of the host loads:
/// `binaries/<PLATFORM>/<identifier>.<extension>`.
pub fn binary_path(root: &Path, identifier: &str) -> PathBuf {
    let extension = facts::platform(PLATFORM).map_or("so", |p| p.extension);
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
