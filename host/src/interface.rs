//! The variables of an FMU by name, as both FMI versions' libraries look them up: the value
//! references of names, the outputs of one type.

use std::collections::HashMap;

use crate::{Causality, Error, Result, Type, Variable};

/// Every variable of an FMU, in the order of ModelVariables, and an index by name.
pub(crate) struct Interface {
    variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
}

impl Interface {
    pub(crate) fn new(variables: Vec<Variable>) -> Interface {
        let by_name = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        Interface { variables, by_name }
    }

    pub(crate) fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The position in ModelVariables of the variable called `name`.
    pub(crate) fn index(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    pub(crate) fn variable(&self, name: &str) -> Option<&Variable> {
        self.index(name).map(|i| &self.variables[i])
    }

    pub(crate) fn outputs(&self, ty: Type) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == ty)
            .map(|v| v.vr)
            .collect()
    }

    pub(crate) fn vrs<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<u32>> {
        names
            .iter()
            .map(|n| {
                let n = n.as_ref();
                self.variable(n)
                    .map(|v| v.vr)
                    .ok_or_else(|| Error::no_variable(n))
            })
            .collect()
    }
}
