//! A small FMI 2.0 Co-Simulation host for tests and benches.
//!
//! It loads an FMU's shared library the way a master does (`dlopen`, then every one of the 34
//! `fmi2*` symbols, failing with the missing names if one is absent), reads the GUID and the value
//! references from modelDescription.xml, and passes a C logger that formats messages with
//! `vsnprintf` like fmpy does. The wrappers are safe: slices instead of pointer and length, FMU
//! states as handles owned by their instance, and every instance freed when dropped.
//!
//! ```no_run
//! # fn main() -> Result<(), fmu_host::Error> {
//! let lib = fmu_host::Library::load("DualArmPlant.fmu")?;
//! let u1 = lib.vr("u[1]").ok_or_else(|| fmu_host::Error::Usage("no u[1]".into()))?;
//! let mut inst = lib.instantiate("plant")?;
//! inst.initialize(0.0, None)?;
//! inst.set_real(&[u1], &[1.0])?;
//! inst.do_step(0.0, 1e-3)?;
//! # Ok(()) }
//! ```

use std::collections::HashMap;
use std::ffi::{c_char, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

pub use model_description::{Causality, ModelDescription, Variability};

mod archive;
pub mod ffi;
pub mod logger;

use ffi::{Boolean, CallbackFunctions, Component, Functions, RawStatus};
use logger::{Callback, Environment, Message};

/// `fmi2Status`, plus any other number an FMU might return.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning`.
    Warning,
    /// `fmi2Discard`.
    Discard,
    /// `fmi2Error`.
    Error,
    /// `fmi2Fatal`.
    Fatal,
    /// `fmi2Pending`.
    Pending,
    /// Not an `fmi2Status`.
    Invalid(i32),
}

impl Status {
    /// The status for the C value `raw`.
    pub fn from_raw(raw: RawStatus) -> Status {
        match raw {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Invalid(other),
        }
    }
}

/// Why a host operation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The FMU could not be loaded.
    Load(String),
    /// An FMI function returned something other than fmi2OK or fmi2Warning.
    Call {
        /// The C function.
        function: &'static str,
        /// What it returned.
        status: Status,
        /// The messages it logged during the call.
        messages: Vec<String>,
    },
    /// The wrapper was called wrongly (lengths differ, unknown variable, foreign FMU state).
    Usage(String),
}

impl Error {
    /// The status of a failed call, if this is one.
    pub fn status(&self) -> Option<Status> {
        match self {
            Error::Call { status, .. } => Some(*status),
            _ => None,
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Load(e) => write!(f, "cannot load the FMU: {e}"),
            Error::Call {
                function,
                status,
                messages,
            } => {
                write!(f, "{function} returned {status:?}")?;
                if !messages.is_empty() {
                    write!(f, ": {}", messages.join("; "))?;
                }
                Ok(())
            }
            Error::Usage(e) => f.write_str(e),
        }
    }
}

impl std::error::Error for Error {}

/// Result of a host operation.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    /// `Real`.
    Real,
    /// `Integer`.
    Integer,
    /// `Boolean`.
    Boolean,
    /// `String`.
    String,
    /// `Enumeration` (read and written as Integer).
    Enumeration,
}

/// A start value from modelDescription.xml.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Real.
    Real(f64),
    /// Integer or Enumeration.
    Integer(i32),
    /// Boolean.
    Boolean(bool),
    /// String.
    String(String),
}

/// One variable of the FMU's interface.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u32,
    /// Its base type.
    pub ty: Type,
    /// Its causality (`local` when the attribute is absent).
    pub causality: Causality,
    /// Its variability (`continuous` when absent).
    pub variability: Variability,
    /// Its start value, if it has one.
    pub start: Option<Value>,
}

impl Variable {
    fn from_scalar(v: &model_description::ScalarVariable) -> Variable {
        use model_description::VariableKind as K;
        let (ty, start) = match &v.kind {
            K::Real(a) => (Type::Real, a.start.map(Value::Real)),
            K::Integer(a) => (Type::Integer, a.start.map(Value::Integer)),
            K::Boolean(a) => (Type::Boolean, a.start.map(Value::Boolean)),
            K::String(a) => (Type::String, a.start.clone().map(Value::String)),
            K::Enumeration(a) => (Type::Enumeration, a.start.map(Value::Integer)),
        };
        Variable {
            name: v.name.clone(),
            vr: v.value_reference,
            ty,
            causality: v.causality.unwrap_or(Causality::Local),
            variability: v.variability.unwrap_or(Variability::Continuous),
            start,
        }
    }
}

/// What an instance and its library share. Field order is drop order: the shared library is
/// closed before the directory it was extracted to is removed.
struct Shared {
    functions: Functions,
    _library: libloading::Library,
    description: ModelDescription,
    variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
    root: PathBuf,
    resource_uri: CString,
    guid: CString,
    _extracted: Option<archive::TempDir>,
}

/// A loaded FMU: its shared library, resolved functions and model description. Cheap to clone;
/// instances keep the library loaded.
#[derive(Clone)]
pub struct Library {
    shared: Arc<Shared>,
}

/// The platform directory of `binaries/`.
const PLATFORM: &str = "linux64";

impl Library {
    /// Loads a `.fmu` archive (extracted to a temporary directory, removed when the library and
    /// its last instance are dropped) or an extracted FMU directory.
    pub fn load(path: impl AsRef<Path>) -> Result<Library> {
        Self::open(path.as_ref(), false)
    }

    /// Like [`Library::load`], but the shared library stays mapped after it is closed
    /// (`RTLD_NODELETE`), so that a leak checker's report at exit can still name the FMU's
    /// functions.
    pub fn load_resident(path: impl AsRef<Path>) -> Result<Library> {
        Self::open(path.as_ref(), true)
    }

    fn open(path: &Path, resident: bool) -> Result<Library> {
        let load = |e: String| Error::Load(format!("{}: {e}", path.display()));
        let (root, extracted) = if path.is_dir() {
            (path.to_path_buf(), None)
        } else if path.is_file() {
            let dir = archive::TempDir::new("fmu-host").map_err(load)?;
            archive::extract(path, dir.path()).map_err(load)?;
            (dir.path().to_path_buf(), Some(dir))
        } else {
            return Err(load("no such file or directory".into()));
        };
        let xml_path = root.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| load(format!("cannot read modelDescription.xml: {e}")))?;
        let description = ModelDescription::from_xml(&xml).map_err(|e| load(e.to_string()))?;
        let identifier = description
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.clone())
            .ok_or_else(|| load("modelDescription.xml has no <CoSimulation> element".into()))?;
        let so = root
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{identifier}.so"));
        // Resolve everything now, as Python's ctypes (fmpy) does: an unresolved dependency fails
        // here and not in the middle of a simulation.
        let mut flags = libc::RTLD_NOW | libc::RTLD_LOCAL;
        if resident {
            flags |= libc::RTLD_NODELETE;
        }
        // SAFETY: loading runs the library's initializers; an FMU is meant to be loaded this way.
        let library = unsafe { libloading::os::unix::Library::open(Some(&so), flags) }
            .map(libloading::Library::from)
            .map_err(|e| load(format!("cannot load {}: {e}", so.display())))?;
        // SAFETY: an FMU exports the FMI 2.0 functions with the types of the standard's headers.
        let functions =
            unsafe { Functions::resolve(&library) }.map_err(|e| load(format!("{}: {e}", so.display())))?;
        // SAFETY: fmi2GetVersion takes no argument and returns a static string.
        let version = unsafe { cstr((functions.get_version)()) };
        if version != "2.0" {
            return Err(load(format!("fmi2GetVersion returns {version:?}, not \"2.0\"")));
        }
        let variables: Vec<Variable> = description
            .model_variables
            .variables
            .iter()
            .map(Variable::from_scalar)
            .collect();
        let by_name = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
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
                variables,
                by_name,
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
        &self.shared.variables
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.shared.by_name.get(name).map(|&i| &self.shared.variables[i])
    }

    /// The value reference of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.variable(name).map(|v| v.vr)
    }

    /// The value references of `names`; names the first unknown one.
    pub fn vrs(&self, names: &[&str]) -> Result<Vec<u32>> {
        names
            .iter()
            .map(|n| {
                self.vr(n)
                    .ok_or_else(|| Error::Usage(format!("the FMU has no variable {n:?}")))
            })
            .collect()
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
                messages: env.messages_since(0).iter().map(|m| m.text.clone()).collect(),
            });
        }
        static IDS: AtomicU64 = AtomicU64::new(1);
        Ok(Instance {
            shared: self.shared.clone(),
            c,
            env,
            id: IDS.fetch_add(1, Ordering::Relaxed),
            states: HashMap::new(),
            next_state: 0,
        })
    }
}

pub use facts::fmu_dir;

/// The packaged `<identifier>.fmu` in [`fmu_dir`]; a missing file is an error that says how to
/// build it.
pub fn packaged(identifier: &str) -> Result<PathBuf> {
    let path = fmu_dir().join(format!("{identifier}.fmu"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(Error::Load(format!(
            "{} does not exist: build the FMUs first with `cargo run --release -p packaging` \
             (DUALARM_FMU_DIR selects another directory)",
            path.display()
        )))
    }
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

/// A C string returned by the FMU, as text.
///
/// # Safety
/// `p` is NULL or NUL-terminated.
unsafe fn cstr(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: per the contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Options of [`Library::instantiate_with`].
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

/// A handle to an FMU state of one [`Instance`]; freed by [`Instance::free_fmu_state`] or with
/// the instance.
#[derive(Debug, PartialEq, Eq, Hash)]
pub struct FmuState {
    instance: u64,
    key: u64,
}

/// One FMU instance. Dropping it frees its FMU states and the instance.
pub struct Instance {
    shared: Arc<Shared>,
    c: Component,
    env: Box<Environment>,
    id: u64,
    states: HashMap<u64, ffi::FmuState>,
    next_state: u64,
}

// SAFETY: FMI 2.0 lets a host call an instance from any thread as long as calls do not overlap,
// which `&mut self` on every call ensures; the FMUs of this project share no mutable state
// between instances.
unsafe impl Send for Instance {}

impl Instance {
    /// The instance pointer, for tests that call [`Library::functions`] directly.
    pub fn component(&self) -> Component {
        self.c
    }

    /// The resolved C functions.
    pub fn functions(&self) -> &Functions {
        &self.shared.functions
    }

    /// This instance's logger environment.
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// The recent messages (the last 64).
    pub fn messages(&self) -> Vec<Message> {
        self.env.messages_since(0)
    }

    /// Runs a call and turns its status into a result with the messages it logged.
    fn call(
        &mut self,
        function: &'static str,
        call: impl FnOnce(&Functions, Component) -> RawStatus,
    ) -> Result<()> {
        let seq = self.env.count();
        let status = Status::from_raw(call(&self.shared.functions, self.c));
        match status {
            Status::Ok | Status::Warning => Ok(()),
            status => Err(Error::Call {
                function,
                status,
                messages: self
                    .env
                    .messages_since(seq)
                    .iter()
                    .map(|m| m.text.clone())
                    .collect(),
            }),
        }
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<()> {
        let names = categories
            .iter()
            .map(|c| CString::new(*c).map_err(|_| Error::Usage("a category contains a NUL byte".into())))
            .collect::<Result<Vec<_>>>()?;
        let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
        // SAFETY: `ptrs` holds `ptrs.len()` valid strings.
        self.call("fmi2SetDebugLogging", |f, c| unsafe {
            (f.set_debug_logging)(c, Boolean::from(on), ptrs.len(), ptrs.as_ptr())
        })
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<()> {
        // SAFETY: plain values.
        self.call("fmi2SetupExperiment", |f, c| unsafe {
            (f.setup_experiment)(
                c,
                Boolean::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2EnterInitializationMode", |f, c| unsafe {
            (f.enter_initialization_mode)(c)
        })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2ExitInitializationMode", |f, c| unsafe {
            (f.exit_initialization_mode)(c)
        })
    }

    /// Setup, enter and exit initialization mode, with no tolerance.
    pub fn initialize(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        self.setup_experiment(None, start, stop)?;
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2Terminate", |f, c| unsafe { (f.terminate)(c) })
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.call("fmi2Reset", |f, c| unsafe { (f.reset)(c) })
    }

    fn same_length(vrs: usize, values: usize) -> Result<()> {
        if vrs == values {
            Ok(())
        } else {
            Err(Error::Usage(format!(
                "{vrs} value references but {values} values"
            )))
        }
    }

    /// `fmi2GetReal` into `out` (as long as `vrs`).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        Self::same_length(vrs.len(), out.len())?;
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2GetReal", |f, c| unsafe {
            (f.get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; vrs.len()];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        Self::same_length(vrs.len(), values.len())?;
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2SetReal", |f, c| unsafe {
            (f.set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetInteger` (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2GetInteger", |f, c| unsafe {
            (f.get_integer)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })?;
        Ok(out)
    }

    /// `fmi2SetInteger` (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        Self::same_length(vrs.len(), values.len())?;
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2SetInteger", |f, c| unsafe {
            (f.set_integer)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
        let mut out: Vec<Boolean> = vec![0; vrs.len()];
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2GetBoolean", |f, c| unsafe {
            (f.get_boolean)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })?;
        Ok(out.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        Self::same_length(vrs.len(), values.len())?;
        let raw: Vec<Boolean> = values.iter().map(|&b| Boolean::from(b)).collect();
        // SAFETY: both arrays have `vrs.len()` elements.
        self.call("fmi2SetBoolean", |f, c| unsafe {
            (f.set_boolean)(c, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        })
    }

    /// `fmi2DoStep` with noSetFMUStatePriorToCurrentPoint = true, as fmpy calls it. A failed
    /// step is an [`Error::Call`] whose [`Error::status`] says Discard or Error.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        // SAFETY: plain values.
        self.call("fmi2DoStep", |f, c| unsafe { (f.do_step)(c, t, h, 1) })
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let mut t = f64::NAN;
        // SAFETY: `t` is a valid out-parameter.
        self.call("fmi2GetRealStatus", |f, c| unsafe {
            (f.get_real_status)(c, ffi::LAST_SUCCESSFUL_TIME, &mut t)
        })?;
        Ok(t)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated(&mut self) -> Result<bool> {
        let mut b: Boolean = 0;
        // SAFETY: `b` is a valid out-parameter.
        self.call("fmi2GetBooleanStatus", |f, c| unsafe {
            (f.get_boolean_status)(c, ffi::TERMINATED, &mut b)
        })?;
        Ok(b != 0)
    }

    fn state_ptr(&self, state: &FmuState) -> Result<ffi::FmuState> {
        if state.instance != self.id {
            return Err(Error::Usage("the FMU state belongs to another instance".into()));
        }
        self.states
            .get(&state.key)
            .copied()
            .ok_or_else(|| Error::Usage("the FMU state was freed".into()))
    }

    fn track(&mut self, p: ffi::FmuState) -> FmuState {
        self.next_state += 1;
        self.states.insert(self.next_state, p);
        FmuState {
            instance: self.id,
            key: self.next_state,
        }
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState> {
        let mut p: ffi::FmuState = std::ptr::null_mut();
        // SAFETY: `p` is a valid out-parameter, NULL asks for a new state.
        self.call("fmi2GetFMUstate", |f, c| unsafe { (f.get_fmu_state)(c, &mut p) })?;
        Ok(self.track(p))
    }

    /// `fmi2GetFMUstate` into an existing state (the FMU may reuse its memory).
    pub fn update_fmu_state(&mut self, state: &FmuState) -> Result<()> {
        let mut p = self.state_ptr(state)?;
        // SAFETY: `p` is a live state of this instance.
        self.call("fmi2GetFMUstate", |f, c| unsafe { (f.get_fmu_state)(c, &mut p) })?;
        self.states.insert(state.key, p);
        Ok(())
    }

    /// `fmi2SetFMUstate`.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<()> {
        let p = self.state_ptr(state)?;
        // SAFETY: `p` is a live state of this instance.
        self.call("fmi2SetFMUstate", |f, c| unsafe { (f.set_fmu_state)(c, p) })
    }

    /// `fmi2FreeFMUstate`. If the FMU refuses, the state stays with the instance and is tried
    /// again when the instance is dropped.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<()> {
        let mut p = self.state_ptr(&state)?;
        // SAFETY: `p` is a live state of this instance.
        self.call("fmi2FreeFMUstate", |f, c| unsafe {
            (f.free_fmu_state)(c, &mut p)
        })?;
        self.states.remove(&state.key);
        Ok(())
    }

    /// `fmi2SerializedFMUstateSize`, then `fmi2SerializeFMUstate`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        let p = self.state_ptr(state)?;
        let mut size = 0usize;
        // SAFETY: `size` is a valid out-parameter.
        self.call("fmi2SerializedFMUstateSize", |f, c| unsafe {
            (f.serialized_fmu_state_size)(c, p, &mut size)
        })?;
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` has `size` bytes.
        self.call("fmi2SerializeFMUstate", |f, c| unsafe {
            (f.serialize_fmu_state)(c, p, bytes.as_mut_ptr() as *mut c_char, size)
        })?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let mut p: ffi::FmuState = std::ptr::null_mut();
        // SAFETY: `bytes` has `bytes.len()` bytes; `p` is a valid out-parameter.
        self.call("fmi2DeSerializeFMUstate", |f, c| unsafe {
            (f.deserialize_fmu_state)(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut p)
        })?;
        Ok(self.track(p))
    }

    /// The FMU states this instance still holds.
    pub fn live_fmu_states(&self) -> usize {
        self.states.len()
    }

    /// `fmi2FreeInstance` (also done by dropping).
    pub fn free(self) {}
}

impl Drop for Instance {
    fn drop(&mut self) {
        let f = self.shared.functions;
        for (_, mut p) in self.states.drain() {
            // SAFETY: a live state of this live instance.
            unsafe { (f.free_fmu_state)(self.c, &mut p) };
        }
        // SAFETY: the instance is live and freed once; the environment is dropped after this.
        unsafe { (f.free_instance)(self.c) };
    }
}
