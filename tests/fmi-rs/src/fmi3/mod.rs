//! FMI 3.0 through the `fmi` crate's `fmi3` feature: variables by name from its parsed
//! modelDescription (the Enumeration variables, which it skips, from [`enumeration`]), the law's
//! items from its `EnumerationType`, and the instance calls (the law through fmi3SetInt64, as
//! FMI 3.0.2 sets an Enumeration).

mod enumeration;
mod import;

use std::path::Path;

use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::schema::{Causality, TypeDefinition, Variable};
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;

pub use enumeration::{enumeration_variables, EnumerationVariable};
pub use import::{import, without_unread_attributes, Import3, UNREAD_FLOAT64_ATTRIBUTES};

use crate::error::Check;
use crate::version::{Calls, Instance, Kind, Version};
use crate::{Error, Law};

/// FMI 3.0 Co-Simulation.
pub struct V3;

impl Version for V3 {
    const NAME: &'static str = "FMI 3.0";
    type Import = Import3;
    type Instance = Instance<InstanceCS>;

    fn import(fmu_dir: &Path, model: &'static str) -> Result<Import3, Error> {
        import(fmu_dir, model)
    }

    fn vr(imp: &Import3, model: &'static str, name: &str, kind: Kind) -> Result<u32, Error> {
        let wrong = || Error::WrongType {
            model,
            name: name.to_owned(),
            expected: kind_name(kind),
        };
        let parsed = imp.fmu.model_description().model_variables.variables.iter();
        let found = parsed
            .filter_map(|v| match v {
                Variable::Float64(v) if v.name == name => Some((Kind::Real, v.value_reference)),
                Variable::Boolean(v) if v.name == name => Some((Kind::Boolean, v.value_reference)),
                _ => None,
            })
            .next();
        let found = match found {
            Some(found) => Some(found),
            None => enumeration(imp, model, name)?.map(|v| (Kind::Enumeration, v.value_reference)),
        };
        match found {
            Some((k, vr)) if k == kind => Ok(vr),
            Some(_) => Err(wrong()),
            // Known to the crate with another type than the three the loop uses.
            None if imp
                .fmu
                .model_description()
                .model_variables
                .find_by_name(name)
                .is_some() =>
            {
                Err(wrong())
            }
            None => Err(Error::UnknownVariable {
                model,
                name: name.to_owned(),
            }),
        }
    }

    fn items(imp: &Import3, model: &'static str, name: &str) -> Result<Vec<Law>, Error> {
        let Some(var) = enumeration(imp, model, name)? else {
            return Err(Error::WrongType {
                model,
                name: name.to_owned(),
                expected: "Enumeration",
            });
        };
        imp.fmu
            .model_description()
            .type_definitions
            .iter()
            .flat_map(|t| &t.type_definitions)
            .find_map(|t| match t {
                TypeDefinition::Enumeration(e) if e.name == var.declared_type => Some(e),
                _ => None,
            })
            .map(|e| {
                e.items
                    .iter()
                    .map(|i| Law {
                        name: i.name.clone(),
                        value: i.value,
                    })
                    .collect()
            })
            .ok_or_else(|| Error::UnknownType {
                model,
                name: name.to_owned(),
                declared_type: var.declared_type.clone(),
            })
    }

    fn real_outputs(imp: &Import3) -> Vec<String> {
        imp.fmu
            .model_description()
            .model_variables
            .variables
            .iter()
            .filter_map(|v| match v {
                Variable::Float64(v) if v.causality == Some(Causality::Output) => Some(v.name.clone()),
                _ => None,
            })
            .collect()
    }

    fn instantiate(imp: &Import3, model: &'static str, name: &str) -> Result<Instance<InstanceCS>, Error> {
        // No event mode, no early return, no intermediate variables: what the FMUs declare.
        let inst = imp
            .fmu
            .instantiate_cs(name, false, false, false, false, &[])
            .map_err(|source| Error::Instantiate { model, source })?;
        Ok(Instance { inst, model })
    }
}

/// The Enumeration variable `name` of the file, if it is one.
fn enumeration(imp: &Import3, model: &'static str, name: &str) -> Result<Option<EnumerationVariable>, Error> {
    let variables = enumeration_variables(&imp.xml).map_err(|message| Error::Description {
        path: imp.fmu.archive_path().join("modelDescription.xml"),
        message: format!("{model}: {message}"),
    })?;
    Ok(variables.into_iter().find(|v| v.name == name))
}

fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "Float64",
        Kind::Enumeration => "Enumeration",
        Kind::Boolean => "Boolean",
    }
}

impl Calls for Instance<InstanceCS> {
    fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), Error> {
        self.inst
            .enter_initialization_mode(None, start, Some(stop))
            .check(self.model, "fmi3EnterInitializationMode")
    }

    fn exit_initialization(&mut self) -> Result<(), Error> {
        self.inst
            .exit_initialization_mode()
            .check(self.model, "fmi3ExitInitializationMode")
    }

    fn set_enumeration(&mut self, vr: u32, value: i64) -> Result<(), Error> {
        self.inst
            .set_int64(&[vr], &[value])
            .check(self.model, "fmi3SetInt64")
    }

    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        self.inst
            .set_float64(vrs, values)
            .check(self.model, "fmi3SetFloat64")
    }

    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Error> {
        self.inst
            .get_float64(vrs, values)
            .check(self.model, "fmi3GetFloat64")
    }

    fn set_booleans(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Error> {
        self.inst
            .set_boolean(vrs, values)
            .check(self.model, "fmi3SetBoolean")
    }

    fn get_booleans(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), Error> {
        self.inst
            .get_boolean(vrs, values)
            .check(self.model, "fmi3GetBoolean")
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut reached = t;
        self.inst
            .do_step(t, h, true, &mut event, &mut terminate, &mut early, &mut reached)
            .check(self.model, "fmi3DoStep")?;
        // Neither event mode nor early return was allowed at instantiation, and the loop
        // has no answer to a request to terminate.
        let request = [
            (event, "eventHandlingNeeded"),
            (terminate, "terminateSimulation"),
            (early, "earlyReturn"),
        ];
        match request.into_iter().find(|(set, _)| *set) {
            Some((_, flag)) => Err(Error::StepRequest {
                model: self.model,
                flag,
                time: reached,
            }),
            None => Ok(()),
        }
    }

    fn terminate(&mut self) -> Result<(), Error> {
        self.inst.terminate().check(self.model, "fmi3Terminate")
    }
}
