//! What the libraries and instances of both FMI versions offer alike, as the traits [`Fmu`] and
//! [`Slave`], so that the closed loop and the host's programs run on FMI 2.0 and FMI 3.0 FMUs
//! with one code. Each method is the version's own call: `Real` is FMI 3.0's `Float64`,
//! `Integer` its `Int32`, and an enumeration is an FMI 2.0 Integer or an FMI 3.0 Int64.

use std::path::Path;

use crate::logger::Environment;
use crate::{fmi2, fmi3, Error, FmuState, ModelExchange, Options, Result, Type, Variable, Version};

/// A loaded FMU of either version.
pub trait Fmu: Clone + Send + Sync + Sized + 'static {
    /// Its instances (of either interface: an ME instance is the same type).
    type Instance: ModelExchange;
    /// Its FMI version.
    const VERSION: Version;
    /// Loads a `.fmu` or an extracted FMU directory.
    fn load(path: &Path) -> Result<Self>;
    /// Loads it with the library kept mapped after it is closed (for a leak checker).
    fn load_resident(path: &Path) -> Result<Self>;
    /// The `modelName`.
    fn model_name(&self) -> &str;
    /// Every variable, in the order of ModelVariables.
    fn variables(&self) -> &[Variable];
    /// The value references of `names`; names the first unknown one.
    fn vrs<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<u32>>;
    /// The value references of the outputs of base type `ty`, in the order of ModelVariables.
    fn outputs(&self, ty: Type) -> Vec<u32>;
    /// The value that sets the Enumeration variable `variable` to its type's item `item`.
    fn variable_item(&self, variable: &str, item: &str) -> Result<i64>;
    /// A Co-Simulation instance, debug logging off.
    fn instantiate(&self, name: &str) -> Result<Self::Instance>;
    /// A Co-Simulation instance with `options` (a callback for its messages, say).
    fn instantiate_with(&self, name: &str, options: Options) -> Result<Self::Instance>;
    /// Whether the FMU declares Model Exchange.
    fn has_model_exchange(&self) -> bool;
    /// A Model Exchange instance, debug logging off.
    fn instantiate_model_exchange(&self, name: &str) -> Result<Self::Instance>;
}

/// An instance of either version.
pub trait Slave: Send {
    /// FMI 2.0: `fmi2SetupExperiment` and `fmi2EnterInitializationMode`; FMI 3.0:
    /// `fmi3EnterInitializationMode`; no tolerance.
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Result<()>;
    /// `ExitInitializationMode`.
    fn exit_initialization_mode(&mut self) -> Result<()>;
    /// Enter and exit initialization mode.
    fn initialize(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        self.enter_initialization(start, stop)?;
        self.exit_initialization_mode()
    }
    /// `SetDebugLogging`.
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<()>;
    /// `GetReal` / `GetFloat64` into `out`.
    fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()>;
    /// `GetReal` / `GetFloat64`.
    fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; vrs.len()];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }
    /// `SetReal` / `SetFloat64`.
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()>;
    /// `SetInteger` / `SetInt32`.
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()>;
    /// `GetInteger` / `GetInt32`.
    fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>>;
    /// Enumerations: `GetInteger` / `GetInt64`.
    fn get_enumeration(&mut self, vrs: &[u32]) -> Result<Vec<i64>>;
    /// Enumerations: `SetInteger` / `SetInt64`.
    fn set_enumeration(&mut self, vrs: &[u32], values: &[i64]) -> Result<()>;
    /// `GetBoolean`.
    fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>>;
    /// `SetBoolean`.
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()>;
    /// `DoStep` from `t` by `h`, noSetFMUStatePriorToCurrentPoint true.
    fn do_step(&mut self, t: f64, h: f64) -> Result<()>;
    /// `DoStep` as [`Slave::do_step`], and whether the FMU asked to terminate the simulation
    /// (FMI 3.0's `terminateSimulation`; FMI 2.0 has no such flag: false).
    fn do_step_asking(&mut self, t: f64, h: f64) -> Result<bool>;
    /// `Terminate`.
    fn terminate(&mut self) -> Result<()>;
    /// `Reset`.
    fn reset(&mut self) -> Result<()>;
    /// `GetFMUState` into a new state.
    fn get_fmu_state(&mut self) -> Result<FmuState>;
    /// `GetFMUState` into an existing state.
    fn update_fmu_state(&mut self, state: &FmuState) -> Result<()>;
    /// `SetFMUState`.
    fn set_fmu_state(&mut self, state: &FmuState) -> Result<()>;
    /// `FreeFMUState`.
    fn free_fmu_state(&mut self, state: FmuState) -> Result<()>;
    /// `SerializedFMUStateSize` and `SerializeFMUState`.
    fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>>;
    /// `DeserializeFMUState` into a new state.
    fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState>;
    /// The instance's logger environment.
    fn environment(&self) -> &Environment;
}

/// The methods whose calls are spelled alike in both versions, delegated to the type's own.
macro_rules! same_calls {
    ($ty:ty) => {
        fn exit_initialization_mode(&mut self) -> Result<()> {
            <$ty>::exit_initialization_mode(self)
        }
        fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<()> {
            <$ty>::set_debug_logging(self, on, categories)
        }
        fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
            <$ty>::get_boolean(self, vrs)
        }
        fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
            <$ty>::set_boolean(self, vrs, values)
        }
        fn terminate(&mut self) -> Result<()> {
            <$ty>::terminate(self)
        }
        fn reset(&mut self) -> Result<()> {
            <$ty>::reset(self)
        }
        fn get_fmu_state(&mut self) -> Result<FmuState> {
            <$ty>::get_fmu_state(self)
        }
        fn update_fmu_state(&mut self, state: &FmuState) -> Result<()> {
            <$ty>::update_fmu_state(self, state)
        }
        fn set_fmu_state(&mut self, state: &FmuState) -> Result<()> {
            <$ty>::set_fmu_state(self, state)
        }
        fn free_fmu_state(&mut self, state: FmuState) -> Result<()> {
            <$ty>::free_fmu_state(self, state)
        }
        fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
            <$ty>::serialize_fmu_state(self, state)
        }
        fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
            <$ty>::deserialize_fmu_state(self, bytes)
        }
        fn environment(&self) -> &Environment {
            <$ty>::environment(self)
        }
    };
}

/// The library methods spelled alike in both versions.
macro_rules! same_lookups {
    ($ty:ty) => {
        fn variables(&self) -> &[Variable] {
            <$ty>::variables(self)
        }
        fn vrs<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<u32>> {
            <$ty>::vrs(self, names)
        }
        fn outputs(&self, ty: Type) -> Vec<u32> {
            <$ty>::outputs(self, ty)
        }
        fn has_model_exchange(&self) -> bool {
            <$ty>::has_model_exchange(self)
        }
        fn instantiate_model_exchange(&self, name: &str) -> Result<Self::Instance> {
            <$ty>::instantiate_model_exchange(self, name)
        }
    };
}

impl Fmu for fmi2::Library {
    type Instance = fmi2::Instance;
    const VERSION: Version = Version::Fmi2;
    fn load(path: &Path) -> Result<Self> {
        fmi2::Library::load(path)
    }
    fn load_resident(path: &Path) -> Result<Self> {
        fmi2::Library::load_resident(path)
    }
    fn model_name(&self) -> &str {
        fmi2::Library::model_name(self)
    }
    same_lookups!(fmi2::Library);
    fn variable_item(&self, variable: &str, item: &str) -> Result<i64> {
        fmi2::Library::variable_item(self, variable, item).map(i64::from)
    }
    fn instantiate(&self, name: &str) -> Result<fmi2::Instance> {
        fmi2::Library::instantiate(self, name)
    }
    fn instantiate_with(&self, name: &str, options: Options) -> Result<fmi2::Instance> {
        fmi2::Library::instantiate_with(self, name, options)
    }
}

impl Fmu for fmi3::Library {
    type Instance = fmi3::Instance;
    const VERSION: Version = Version::Fmi3;
    fn load(path: &Path) -> Result<Self> {
        fmi3::Library::load(path)
    }
    fn load_resident(path: &Path) -> Result<Self> {
        fmi3::Library::load_resident(path)
    }
    fn model_name(&self) -> &str {
        fmi3::Library::model_name(self)
    }
    same_lookups!(fmi3::Library);
    fn variable_item(&self, variable: &str, item: &str) -> Result<i64> {
        fmi3::Library::variable_item(self, variable, item)
    }
    fn instantiate(&self, name: &str) -> Result<fmi3::Instance> {
        fmi3::Library::instantiate(self, name)
    }
    fn instantiate_with(&self, name: &str, options: Options) -> Result<fmi3::Instance> {
        fmi3::Library::instantiate_with(self, name, options)
    }
}

impl Slave for fmi2::Instance {
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        self.setup_experiment(None, start, stop)?;
        fmi2::Instance::enter_initialization_mode(self)
    }
    fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        fmi2::Instance::get_real_into(self, vrs, out)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        fmi2::Instance::set_real(self, vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        fmi2::Instance::set_integer(self, vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        fmi2::Instance::get_integer(self, vrs)
    }
    fn get_enumeration(&mut self, vrs: &[u32]) -> Result<Vec<i64>> {
        Ok(fmi2::Instance::get_integer(self, vrs)?
            .into_iter()
            .map(i64::from)
            .collect())
    }
    fn set_enumeration(&mut self, vrs: &[u32], values: &[i64]) -> Result<()> {
        let values = values
            .iter()
            .map(|&v| i32::try_from(v).map_err(|_| Error::Usage(format!("{v} is no FMI 2.0 Integer"))))
            .collect::<Result<Vec<i32>>>()?;
        self.set_integer(vrs, &values)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        fmi2::Instance::do_step(self, t, h)
    }
    fn do_step_asking(&mut self, t: f64, h: f64) -> Result<bool> {
        fmi2::Instance::do_step(self, t, h).map(|()| false)
    }
    same_calls!(fmi2::Instance);
}

impl Slave for fmi3::Instance {
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        fmi3::Instance::enter_initialization_mode(self, None, start, stop)
    }
    fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        self.get_float64_into(vrs, out)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.set_float64(vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        self.set_int32(vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        self.get_int32(vrs)
    }
    fn get_enumeration(&mut self, vrs: &[u32]) -> Result<Vec<i64>> {
        self.get_int64(vrs)
    }
    fn set_enumeration(&mut self, vrs: &[u32], values: &[i64]) -> Result<()> {
        self.set_int64(vrs, values)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        fmi3::Instance::do_step(self, t, h).map(drop)
    }
    fn do_step_asking(&mut self, t: f64, h: f64) -> Result<bool> {
        fmi3::Instance::do_step(self, t, h).map(|o| o.terminate_simulation)
    }
    same_calls!(fmi3::Instance);
}
