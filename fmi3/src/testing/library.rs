//! A model's FMI 3.0 library in a test process: its one [`Fmu`], its instantiationToken,
//! fmi3InstantiateCoSimulation with every argument under the test's control, and value
//! references by name.

use std::any::Any;
use std::ffi::{c_void, CString};
use std::ptr::null;
use std::sync::{Mutex, PoisonError};

use fmu_core::{Fmu, Model};

use crate::api::{self, CoSimulationArguments};
use crate::ffi::{FmiString, InstanceEnvironment, LogMessageCallback, ValueReference};

/// The FMI 3.0 [`Fmu`] of `M` in this process, identified by the instantiationToken: made on
/// first use and kept for good, one per model type, as the `static` of
/// [`crate::export_fmu!`] is one per library. (`fmi2::testing::fmu` is the FMI 2.0 one,
/// identified by the GUID, of the same type: hence a list of its own.)
pub fn fmu<M: Model>() -> &'static Fmu<M> {
    static LIBRARIES: Mutex<Vec<&'static (dyn Any + Send + Sync)>> = Mutex::new(Vec::new());
    let mut libraries = LIBRARIES.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(fmu) = libraries.iter().find_map(|l| l.downcast_ref::<Fmu<M>>()) {
        return fmu;
    }
    let fmu: &'static Fmu<M> = Box::leak(Box::new(Fmu::identified_by(api::token::<M>)));
    libraries.push(fmu);
    fmu
}

/// `M`'s instantiationToken, as a host passes it.
pub fn token<M: Model>() -> CString {
    CString::new(fmu::<M>().guid().unwrap()).unwrap()
}

/// The FMI 3.0 value reference of `M`'s variable `name` (`time` included).
pub fn vr<M: Model>(name: &str) -> ValueReference {
    if name == "time" {
        return crate::dialect::TIME;
    }
    crate::dialect::of_index(fmu_core::testing::vr::<M>(name) as usize)
}

/// The arguments of fmi3InstantiateCoSimulation that tests vary.
pub struct Instantiation {
    pub name: FmiString,
    pub token: FmiString,
    pub event_mode_used: bool,
    pub intermediate: *const ValueReference,
    pub n_intermediate: usize,
    pub logging_on: bool,
    pub environment: InstanceEnvironment,
    pub log: LogMessageCallback,
}

impl Instantiation {
    /// Valid arguments for `name` and `token`, logging into `environment` through `log`.
    pub fn valid(
        name: &CString,
        token: &CString,
        environment: InstanceEnvironment,
        log: LogMessageCallback,
    ) -> Self {
        Instantiation {
            name: name.as_ptr(),
            token: token.as_ptr(),
            event_mode_used: false,
            intermediate: null(),
            n_intermediate: 0,
            logging_on: true,
            environment,
            log,
        }
    }
}

/// fmi3InstantiateCoSimulation of `M`'s FMI 3.0 library.
///
/// # Safety
/// Each pointer is NULL or valid: NUL-terminated strings, an array of `n_intermediate` value
/// references, a callback that can take `environment` for as long as the instance lives.
pub unsafe fn instantiate_raw<M: Model>(a: &Instantiation) -> *mut c_void {
    // SAFETY: the caller's contract.
    unsafe {
        api::instantiate_co_simulation::<M>(
            fmu::<M>(),
            CoSimulationArguments {
                instance_name: a.name,
                token: a.token,
                resource_path: null(),
                logging_on: u8::from(a.logging_on),
                event_mode_used: u8::from(a.event_mode_used),
                intermediate: a.intermediate,
                n_intermediate: a.n_intermediate,
                environment: a.environment,
                log_message: a.log,
            },
        )
    }
}
