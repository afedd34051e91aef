//! FMI 2.0 through the `fmi` crate: variables by name from its parsed modelDescription, the
//! enumeration items it leaves out read by [`enumeration`], and the instance calls.

mod enumeration;
mod import;

use std::path::Path;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

use crate::error::Check;
use crate::version::{Calls, Instance, Kind, Version};
use crate::{Error, Law};
pub use enumeration::{enumeration_items, Item};
pub use import::import;

/// FMI 2.0 Co-Simulation.
pub struct V2;

impl Version for V2 {
    const NAME: &'static str = "FMI 2.0";
    type Import = Fmi2Import;
    type Instance = Instance<InstanceCS>;

    fn import(fmu_dir: &Path, model: &'static str) -> Result<Fmi2Import, Error> {
        import(fmu_dir, model)
    }

    fn vr(imp: &Fmi2Import, model: &'static str, name: &str, kind: Kind) -> Result<u32, Error> {
        let var = imp
            .model_description()
            .model_variable_by_name(name)
            .map_err(|_| Error::UnknownVariable {
                model,
                name: name.to_owned(),
            })?;
        let found = match var.elem {
            ScalarVariableElement::Real(_) => Some(Kind::Real),
            ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => Some(Kind::Enumeration),
            ScalarVariableElement::Boolean(_) => Some(Kind::Boolean),
            ScalarVariableElement::String => None,
        };
        if found == Some(kind) {
            Ok(var.value_reference)
        } else {
            Err(Error::WrongType {
                model,
                name: name.to_owned(),
                expected: kind_name(kind),
            })
        }
    }

    fn items(imp: &Fmi2Import, model: &'static str, name: &str) -> Result<Vec<Law>, Error> {
        Ok(enumeration_items(imp, model, name)?
            .into_iter()
            .map(|i| Law {
                name: i.name,
                value: i64::from(i.value),
            })
            .collect())
    }

    fn real_outputs(imp: &Fmi2Import) -> Vec<String> {
        imp.model_description()
            .model_variables
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && matches!(v.elem, ScalarVariableElement::Real(_)))
            .map(|v| v.name.clone())
            .collect()
    }

    fn instantiate(imp: &Fmi2Import, model: &'static str, name: &str) -> Result<Instance<InstanceCS>, Error> {
        let inst = imp
            .instantiate_cs(name, false, false)
            .map_err(|source| Error::Instantiate { model, source })?;
        Ok(Instance { inst, model })
    }
}

fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "Real",
        Kind::Enumeration => "Integer or Enumeration",
        Kind::Boolean => "Boolean",
    }
}

impl Calls for Instance<InstanceCS> {
    fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), Error> {
        self.inst
            .setup_experiment(None, start, Some(stop))
            .check(self.model, "fmi2SetupExperiment")?;
        self.inst
            .enter_initialization_mode()
            .check(self.model, "fmi2EnterInitializationMode")
    }

    fn exit_initialization(&mut self) -> Result<(), Error> {
        self.inst
            .exit_initialization_mode()
            .check(self.model, "fmi2ExitInitializationMode")
    }

    fn set_enumeration(&mut self, vr: u32, value: i64) -> Result<(), Error> {
        // The items were read as fmi2Integer, so every item value fits.
        let value = i32::try_from(value).map_err(|_| Error::WrongType {
            model: self.model,
            name: format!("value reference {vr}"),
            expected: "Integer",
        })?;
        self.inst
            .set_integer(&[vr], &[value])
            .check(self.model, "fmi2SetInteger")
    }

    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        self.inst.set_real(vrs, values).check(self.model, "fmi2SetReal")
    }

    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Error> {
        self.inst.get_real(vrs, values).check(self.model, "fmi2GetReal")
    }

    fn set_booleans(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Error> {
        // fmi2Boolean is a C int: fmi2True is 1.
        let values: Vec<i32> = values.iter().map(|&b| i32::from(b)).collect();
        self.inst
            .set_boolean(vrs, &values)
            .check(self.model, "fmi2SetBoolean")
    }

    fn get_booleans(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), Error> {
        let mut raw = vec![0_i32; values.len()];
        self.inst
            .get_boolean(vrs, &mut raw)
            .check(self.model, "fmi2GetBoolean")?;
        for (b, r) in values.iter_mut().zip(raw) {
            *b = r != 0;
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        self.inst.do_step(t, h, true).check(self.model, "fmi2DoStep")
    }

    fn terminate(&mut self) -> Result<(), Error> {
        self.inst.terminate().check(self.model, "fmi2Terminate")
    }
}
