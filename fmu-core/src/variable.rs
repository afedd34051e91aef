//! One variable of a model's interface: name, causality, variability, type, start, accessors, range.

use model_description::{Causality, Variability};

use crate::units::Unit;

/// A named enumeration type (`TypeDefinitions/SimpleType/Enumeration`).
#[derive(Debug)]
pub struct EnumType {
    /// Type name, referenced by the variable's `declaredType`.
    pub name: &'static str,
    /// Description of the type.
    pub description: &'static str,
    /// Items as (name, value, description).
    pub items: &'static [(&'static str, i32, &'static str)],
}

impl EnumType {
    /// The item with this value, if any.
    pub fn item(&self, value: i32) -> Option<&'static str> {
        self.items.iter().find(|i| i.1 == value).map(|i| i.0)
    }
}

/// Reads element `index` of a variable (0 for scalars) out of the model.
pub type Getter<M, T> = fn(&M, usize) -> T;
/// Writes element `index` of a variable into the model.
pub type Setter<M, T> = fn(&mut M, usize, T);

/// Type, start value and accessors of one variable.
pub enum Kind<M> {
    /// `Real`.
    Real {
        /// Unit of the value; `None` for dimensionless quantities.
        unit: Option<&'static Unit>,
        /// Start value; required for parameters and inputs, absent for calculated outputs.
        start: Option<f64>,
        /// Reads the value.
        get: Getter<M, f64>,
        /// Writes the value; `None` for outputs.
        set: Option<Setter<M, f64>>,
    },
    /// `Integer`.
    Integer {
        /// Start value, as for `Real`.
        start: Option<i32>,
        /// Reads the value.
        get: Getter<M, i32>,
        /// Writes the value; `None` for outputs.
        set: Option<Setter<M, i32>>,
    },
    /// `Boolean`.
    Boolean {
        /// Start value, as for `Real`.
        start: Option<bool>,
        /// Reads the value.
        get: Getter<M, bool>,
        /// Writes the value; `None` for outputs.
        set: Option<Setter<M, bool>>,
    },
    /// `Enumeration`, exchanged through fmi2GetInteger/fmi2SetInteger.
    Enumeration {
        /// The declared type, which lists the legal values.
        declared: &'static EnumType,
        /// Start value, as for `Real`.
        start: Option<i32>,
        /// Reads the value.
        get: Getter<M, i32>,
        /// Writes the value; `None` for outputs.
        set: Option<Setter<M, i32>>,
    },
}

/// What an output depends on during initialization (`ModelStructure/InitialUnknowns`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum InitialDependencies {
    /// On the parameters only, not on any input.
    Parameters,
    /// On the parameters and on every input.
    ParametersAndInputs,
    /// On the parameters and on the inputs with these names.
    ParametersAnd(Vec<String>),
}

/// The legal range of a Real parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// value > 0.
    Positive,
    /// value >= 0.
    NonNegative,
}

impl Rule {
    /// Whether `value` satisfies the rule.
    pub fn holds(self, value: f64) -> bool {
        match self {
            Rule::Positive => value > 0.0,
            Rule::NonNegative => value >= 0.0,
        }
    }

    /// The rule as text, for messages.
    pub fn text(self) -> &'static str {
        match self {
            Rule::Positive => "must be > 0",
            Rule::NonNegative => "must be >= 0",
        }
    }

    /// The legal range as a formula, for the documentation.
    pub fn range(self) -> &'static str {
        match self {
            Rule::Positive => "> 0",
            Rule::NonNegative => ">= 0",
        }
    }
}

/// One entry of a model's variable table, as [`crate::Table`] builds it.
pub struct Variable<M> {
    /// Structured name, e.g. `theta[1]` or `load.m0`.
    pub name: String,
    /// What it is, for the modelDescription and the documentation.
    pub description: String,
    /// Element passed to the accessors: the array index for `x[i]`, 0 for scalars.
    pub index: usize,
    /// `parameter`, `input` or `output`.
    pub causality: Causality,
    /// `fixed` or `tunable` for parameters, `continuous` or `discrete` otherwise.
    pub variability: Variability,
    /// Type, start and accessors.
    pub kind: Kind<M>,
    /// For outputs: what they depend on in initialization mode. Every output of a
    /// co-simulation FMU of this layer changes only in fmi2DoStep, so none has direct
    /// feedthrough (`dependencies=""` in `ModelStructure/Outputs`).
    pub initial_dependencies: InitialDependencies,
    /// A range check applied at fmi2ExitInitializationMode (and when a tunable parameter is set).
    pub rule: Option<Rule>,
    /// For a state derivative `der(x)`: the table position of its state `x`.
    pub derivative_of: Option<usize>,
    /// For outputs and state derivatives under Model Exchange: the names of the continuous
    /// states and inputs it depends on between events (`ModelStructure`'s `dependencies`).
    pub dependencies: Vec<String>,
}

impl<M> Variable<M> {
    /// The name of the variable's FMI base type, for messages.
    pub fn type_name(&self) -> &'static str {
        match self.kind {
            Kind::Real { .. } => "Real",
            Kind::Integer { .. } => "Integer",
            Kind::Boolean { .. } => "Boolean",
            Kind::Enumeration { .. } => "Enumeration",
        }
    }
}
