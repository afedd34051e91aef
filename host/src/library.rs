//! What a loaded FMU is alike in both FMI versions: opening it (its root, a modelDescription.xml
//! of the right version read by the version's reader, the shared library of this platform with
//! every function resolved and the version it reports checked; the Model Exchange functions too
//! when it declares that interface), what its instances share with
//! it, the instantiation options, and the accessors, written once as `library_methods!` over
//! each version's types.

use std::ffi::CString;
use std::path::{Path, PathBuf};

use crate::archive::TempDir;
use crate::interface::Interface;
use crate::logger::Callback;
use crate::{dynlib, locate, xml, Error, Result, Variable, Version};

/// Options of `instantiate_with` (both versions).
#[derive(Clone, Default)]
pub struct Options {
    /// `loggingOn`.
    pub logging_on: bool,
    /// `visible`.
    pub visible: bool,
    /// Print every message to stderr.
    pub echo: bool,
    /// Called with every message.
    pub callback: Option<Callback>,
}

/// What one FMI version's import tells the opening code common to both.
pub(crate) trait Import {
    /// The version's function table.
    type Functions;
    /// The version's Model Exchange functions.
    type MeFunctions;
    /// What the version's reader takes from modelDescription.xml.
    type Description;
    /// The version.
    const VERSION: Version;
    /// The name of the fingerprint the instantiate call is passed (`GUID`, `instantiationToken`).
    const TOKEN: &'static str;
    /// Reads modelDescription.xml.
    fn read(xml: &str) -> std::result::Result<Self::Description, String>;
    /// The CoSimulation `modelIdentifier`, if the FMU has a CoSimulation element.
    fn identifier(description: &Self::Description) -> Option<&str>;
    /// The ModelExchange `modelIdentifier`, if the FMU has a ModelExchange element.
    fn me_identifier(description: &Self::Description) -> Option<&str>;
    /// The fingerprint.
    fn token(description: &Self::Description) -> &str;
    /// Every variable, in the order of ModelVariables.
    fn variables(description: &Self::Description) -> Vec<Variable>;
    /// The library this host loads from the FMU extracted to `root`.
    fn binary_path(root: &Path, identifier: &str) -> PathBuf;
    /// Resolves the function table.
    ///
    /// # Safety
    /// The library's symbols must have the types of the version's headers.
    unsafe fn resolve(library: &libloading::Library) -> std::result::Result<Self::Functions, String>;
    /// Resolves the Model Exchange functions.
    ///
    /// # Safety
    /// The library's symbols must have the types of the version's headers.
    unsafe fn resolve_me(library: &libloading::Library) -> std::result::Result<Self::MeFunctions, String>;
    /// Checks the version the library's GetVersion reports.
    fn check_version(functions: &Self::Functions) -> std::result::Result<(), String>;
    /// The resources location passed to the instantiate call for the absolute `resources` folder.
    fn resources(resources: &Path) -> String;
}

/// What an instance and its library share. Field order is drop order: the shared library is
/// closed before the directory it was extracted to is removed.
pub(crate) struct Shared<I: Import> {
    pub(crate) functions: I::Functions,
    /// The Model Exchange functions, if the FMU declares that interface.
    pub(crate) me: Option<I::MeFunctions>,
    _library: libloading::Library,
    pub(crate) description: I::Description,
    pub(crate) interface: Interface,
    pub(crate) root: PathBuf,
    pub(crate) resources: CString,
    pub(crate) token: CString,
    _extracted: Option<TempDir>,
}

impl<I: Import> Shared<I> {
    /// Opens the FMU at `path` (a `.fmu`, extracted to a temporary directory removed with the
    /// last user, or an extracted directory); `resident` keeps the library mapped after closing.
    pub(crate) fn open(path: &Path, resident: bool) -> Result<Shared<I>> {
        let load = |e: String| Error::Load(format!("{}: {e}", path.display()));
        let (root, extracted) = locate::root(path).map_err(load)?;
        let xml = std::fs::read_to_string(root.join("modelDescription.xml"))
            .map_err(|e| load(format!("cannot read modelDescription.xml: {e}")))?;
        let version = xml::fmi_version(&xml).map_err(load)?;
        match Version::of_attribute(&version) {
            Some(v) if v == I::VERSION => {}
            Some(v) => {
                return Err(load(format!(
                    "fmiVersion is {version:?}: an {} FMU loads with {}",
                    v.name(),
                    v.library()
                )))
            }
            None => {
                return Err(load(format!(
                    "fmiVersion is {version:?}, not {}",
                    I::VERSION.name()
                )))
            }
        }
        let description = I::read(&xml).map_err(load)?;
        // One library serves both interfaces: this host loads one shared library per FMU.
        let identifier = match (I::identifier(&description), I::me_identifier(&description)) {
            (Some(cs), Some(me)) if cs != me => {
                return Err(load(format!(
                    "the modelIdentifiers of <CoSimulation> ({cs:?}) and <ModelExchange> ({me:?}) \
                     differ: this host loads one library per FMU"
                )))
            }
            (Some(id), _) | (None, Some(id)) => id,
            (None, None) => {
                return Err(load(
                    "modelDescription.xml has neither a <CoSimulation> nor a <ModelExchange> element".into(),
                ))
            }
        };
        let so = I::binary_path(&root, identifier);
        let library =
            dynlib::open(&so, resident).map_err(|e| load(format!("cannot load {}: {e}", so.display())))?;
        // SAFETY: an FMU exports the functions of its version with the types of its headers.
        let functions =
            unsafe { I::resolve(&library) }.map_err(|e| load(format!("{}: {e}", so.display())))?;
        I::check_version(&functions).map_err(load)?;
        let me = match I::me_identifier(&description) {
            // SAFETY: as above.
            Some(_) => {
                Some(unsafe { I::resolve_me(&library) }.map_err(|e| load(format!("{}: {e}", so.display())))?)
            }
            None => None,
        };
        let interface = Interface::new(I::variables(&description));
        let absolute = std::path::absolute(&root).unwrap_or_else(|_| root.clone());
        let resources = CString::new(I::resources(&absolute.join("resources")))
            .map_err(|_| load("the path contains a NUL byte".into()))?;
        let token = CString::new(I::token(&description))
            .map_err(|_| load(format!("the {} contains a NUL byte", I::TOKEN)))?;
        Ok(Shared {
            functions,
            me,
            _library: library,
            description,
            interface,
            root,
            resources,
            token,
            _extracted: extracted,
        })
    }
}

/// The methods alike in both versions of a library type `Library { shared: Arc<Shared> }`:
/// loading, the root, the variables by name, the function table, `GetVersion` (`$get_version`
/// its C name), and instantiation up to the version's call (`$instantiate` for Co-Simulation,
/// `$instantiate_me` for Model Exchange: their C names).
macro_rules! library_methods {
    ($version:expr, $get_version:literal, $instantiate:literal, $instantiate_me:literal) => {
        impl Library {
            /// Loads a `.fmu` archive (extracted to a temporary directory, removed when the
            /// library and its last instance are dropped) or an extracted FMU directory.
            pub fn load(path: impl AsRef<std::path::Path>) -> Result<Library> {
                Ok(Library {
                    shared: std::sync::Arc::new(Shared::open(path.as_ref(), false)?),
                })
            }

            /// Loads the packaged `<identifier>.fmu` of this version (see [`crate::packaged`]).
            pub fn load_packaged(identifier: &str) -> Result<Library> {
                Self::load(crate::packaged($version, identifier)?)
            }

            /// Like [`Library::load`], but the shared library stays mapped after it is closed
            /// (`RTLD_NODELETE`), so that a leak checker's report at exit can still name the
            /// FMU's functions.
            pub fn load_resident(path: impl AsRef<std::path::Path>) -> Result<Library> {
                Ok(Library {
                    shared: std::sync::Arc::new(Shared::open(path.as_ref(), true)?),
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

            /// The directory the FMU was loaded from (the extraction directory for a `.fmu`).
            pub fn root(&self) -> &std::path::Path {
                &self.shared.root
            }

            /// Every variable, in the order of ModelVariables.
            pub fn variables(&self) -> &[Variable] {
                self.shared.interface.variables()
            }

            /// The value references of the outputs of base type `ty`, in the order of
            /// ModelVariables.
            pub fn outputs(&self, ty: crate::Type) -> Vec<u32> {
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

            /// The resolved C functions, for tests that call the API directly.
            pub fn functions(&self) -> &Functions {
                &self.shared.functions
            }

            /// The resolved Model Exchange functions, if the FMU declares that interface.
            pub fn me_functions(&self) -> Option<&MeFunctions> {
                self.shared.me.as_ref()
            }

            /// Whether the FMU declares Model Exchange (its `<ModelExchange>` element).
            pub fn has_model_exchange(&self) -> bool {
                self.shared.me.is_some()
            }

            /// Whether the FMU declares Co-Simulation (its `<CoSimulation>` element).
            pub fn has_co_simulation(&self) -> bool {
                self.shared.description.co_simulation.is_some()
            }

            #[doc = concat!("`", $get_version, "`.")]
            pub fn version(&self) -> String {
                // SAFETY: no argument; returns a static string.
                unsafe { crate::dynlib::cstr((self.shared.functions.get_version)()) }
            }

            #[doc = concat!("`", $instantiate, "`, debug logging off.")]
            pub fn instantiate(&self, name: &str) -> Result<Instance> {
                self.instantiate_with(name, Options::default())
            }

            #[doc = concat!("`", $instantiate_me, "`, debug logging off.")]
            pub fn instantiate_model_exchange(&self, name: &str) -> Result<Instance> {
                self.instantiate_model_exchange_with(name, Options::default())
            }

            /// Runs the instantiate call `function` (`call`, given the C name and the options
            /// with the environment that will own the messages) for an instance called `name`;
            /// an instance of this library, or the call's error with the messages it logged if
            /// it returned NULL.
            fn instantiate_by(
                &self,
                function: &'static str,
                name: &str,
                mut options: Options,
                call: impl FnOnce(
                    *const std::ffi::c_char,
                    &Options,
                    &crate::logger::Environment,
                ) -> *mut std::ffi::c_void,
            ) -> Result<Instance> {
                let c_name = std::ffi::CString::new(name)
                    .map_err(|_| crate::Error::Usage("the name contains a NUL byte".into()))?;
                let env = crate::logger::Environment::new(name, options.echo, options.callback.take());
                let c = call(c_name.as_ptr(), &options, &env);
                if c.is_null() {
                    return Err(crate::Error::Call {
                        function,
                        status: crate::Status::Error,
                        messages: env.texts_since(0),
                    });
                }
                Ok(Instance::new(self.shared.clone(), c, env))
            }
        }
    };
}

pub(crate) use library_methods;
