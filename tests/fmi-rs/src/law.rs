//! The control law of a paper run, named by its item of the controller's `law` enumeration, and
//! the gains the run sets with it.

use fmi::fmi2::import::Fmi2Import;

use crate::enumeration::{enumeration_items, Item};
use crate::{Error, CONTROLLER};

/// The controller's parameter that selects the control law.
pub const LAW: &str = "law";

/// The paper's gains (`paper.py`: `PAPER_KP`, `PAPER_GAMMA_SMC`, `PAPER_GAMMA_SIGN`).
pub const PAPER_KP: f64 = 30000.0;
pub const PAPER_GAMMA_SMC: f64 = 1000.0;
pub const PAPER_GAMMA_SIGN: f64 = 70.0;

/// A control law: an item of the controller's `law` enumeration, its value as the controller's
/// modelDescription.xml declares it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Law {
    pub name: String,
    pub value: i32,
}

impl Law {
    /// The item of the controller's `law` named `law`, or whose value `law` is (as callers that
    /// pass the number write it).
    pub fn of(ctrl: &Fmi2Import, law: &str) -> Result<Law, Error> {
        let items = enumeration_items(ctrl, CONTROLLER, LAW)?;
        let found = items.iter().find(|i| i.name == law).or_else(|| {
            let value = law.parse::<i32>().ok()?;
            items.iter().find(|i| i.value == value)
        });
        match found {
            Some(Item { name, value }) => Ok(Law {
                name: name.clone(),
                value: *value,
            }),
            None => Err(Error::UnknownItem {
                model: CONTROLLER,
                name: LAW.to_owned(),
                item: law.to_owned(),
                items: items
                    .iter()
                    .map(|i| format!("{} = {}", i.name, i.value))
                    .collect(),
            }),
        }
    }

    /// The gains a paper run sets besides `law`, as `paper.Run.controller_parameters` builds
    /// them: Kp[1..4] (PID) or Gamma[1..4] (SMC, SMC_sign), the paper's value times `scale`.
    pub fn gains(&self, scale: f64) -> Vec<(String, f64)> {
        let (name, base) = match self.name.as_str() {
            "PID" => ("Kp", PAPER_KP),
            "SMC_sign" => ("Gamma", PAPER_GAMMA_SIGN),
            // The SMC, and as in paper.py any other law.
            _ => ("Gamma", PAPER_GAMMA_SMC),
        };
        (1..=4).map(|j| (format!("{name}[{j}]"), base * scale)).collect()
    }
}
