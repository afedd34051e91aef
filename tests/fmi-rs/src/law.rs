//! The control law of a paper run, named by its item of the controller's `law` enumeration, and
//! the gains the run sets with it.

use crate::{Error, CONTROLLER};

/// The controller's parameter that selects the control law.
pub const LAW: &str = "law";

/// A control law: an item of the controller's `law` enumeration, its value as the controller's
/// modelDescription.xml declares it (FMI 3.0 item values are Int64, FMI 2.0 ones fit in it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Law {
    pub name: String,
    pub value: i64,
}

impl Law {
    /// The item named `law` among `items`, the items of the controller's `law` type.
    pub fn among(items: &[Law], law: &str) -> Result<Law, Error> {
        items
            .iter()
            .find(|i| i.name == law)
            .cloned()
            .ok_or_else(|| Error::UnknownItem {
                model: CONTROLLER,
                name: LAW.to_owned(),
                item: law.to_owned(),
                items: items
                    .iter()
                    .map(|i| format!("{} = {}", i.name, i.value))
                    .collect(),
            })
    }

    /// The gains a paper run sets besides `law`, as `paper.Run.controller_parameters` builds
    /// them: the law's gain of `[paper.gains]` in facts.toml (Kp for PID, Gamma for the SMCs),
    /// times `scale`, on all four joints; none for a law the paper does not run.
    pub fn gains(&self, scale: f64) -> Vec<(String, f64)> {
        facts::PAPER_GAINS
            .iter()
            .filter(|(law, _, _)| *law == self.name)
            .flat_map(|(_, name, value)| (1..=4).map(move |j| (format!("{name}[{j}]"), value * scale)))
            .collect()
    }
}
