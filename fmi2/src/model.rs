//! What a model provides to the layer: its identity, its variable table and its equations.
//!
//! The variable table is the one declaration of a model's interface. The modelDescription.xml,
//! the value references (a variable's position in the table) and the get/set dispatch are all
//! derived from it, so they cannot drift apart.

use model_description::{Causality, Variability};
use serde::{de::DeserializeOwned, Serialize};

use crate::logging::Log;
use crate::per_load::PerLoad;
use crate::units::Unit;

/// Identity and capabilities of a model, written into its modelDescription.xml.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the name of the shared library and of the `.fmu` archive.
    pub model_identifier: &'static str,
    /// `description`: one sentence.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `copyright`.
    pub copyright: &'static str,
    /// `license`: an SPDX expression; the texts are in the FMU's `documentation/licenses/`.
    pub license: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// `DefaultExperiment`: start time, s.
    pub start_time: f64,
    /// `DefaultExperiment`: stop time, s.
    pub stop_time: f64,
    /// `DefaultExperiment`: communication step size, s.
    pub step_size: f64,
    /// The model-specific part of `documentation/index.html` (an HTML fragment: what the model
    /// is and its equations). The variable list is appended from the table.
    pub documentation: &'static str,
}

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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialDependencies {
    /// On the parameters only, not on any input.
    Parameters,
    /// On the parameters and on every input.
    ParametersAndInputs,
    /// On the parameters and on the inputs with these names.
    ParametersAnd(&'static [&'static str]),
}

/// One entry of a model's variable table.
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

    /// The rule as text.
    pub fn text(self) -> &'static str {
        match self {
            Rule::Positive => "must be > 0",
            Rule::NonNegative => "must be >= 0",
        }
    }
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

/// Builds a variable table in value-reference order. Array variables `x[1]`..`x[n]` are declared
/// with one accessor pair that takes the element index.
pub struct Table<M> {
    vars: Vec<Variable<M>>,
}

impl<M> Default for Table<M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M> Table<M> {
    /// An empty table.
    pub fn new() -> Self {
        Table { vars: Vec::new() }
    }

    /// The finished table.
    pub fn build(self) -> Vec<Variable<M>> {
        self.vars
    }

    fn push(
        &mut self,
        name: String,
        description: String,
        index: usize,
        causality: Causality,
        kind: Kind<M>,
    ) -> &mut Self {
        let discrete = !matches!(kind, Kind::Real { .. });
        let variability = match causality {
            Causality::Parameter => Variability::Fixed,
            _ if discrete => Variability::Discrete,
            _ => Variability::Continuous,
        };
        self.vars.push(Variable {
            name,
            description,
            index,
            causality,
            variability,
            kind,
            initial_dependencies: InitialDependencies::Parameters,
            rule: None,
        });
        self
    }

    fn push_array(
        &mut self,
        name: &str,
        n: usize,
        description: impl Fn(usize) -> String,
        causality: Causality,
        kind: impl Fn(usize) -> Kind<M>,
    ) -> &mut Self {
        for i in 0..n {
            self.push(
                format!("{name}[{}]", i + 1),
                description(i + 1),
                i,
                causality,
                kind(i),
            );
        }
        self
    }

    /// A fixed Real parameter.
    pub fn real_parameter(
        &mut self,
        name: &str,
        description: &str,
        unit: Option<&'static Unit>,
        start: f64,
        get: Getter<M, f64>,
        set: Setter<M, f64>,
    ) -> &mut Self {
        let kind = Kind::Real {
            unit,
            start: Some(start),
            get,
            set: Some(set),
        };
        self.push(name.into(), description.into(), 0, Causality::Parameter, kind)
    }

    /// Fixed Real parameters `name[1]`..`name[n]`; `description` gets the 1-based element number.
    pub fn real_parameters<const N: usize>(
        &mut self,
        name: &str,
        description: impl Fn(usize) -> String,
        unit: Option<&'static Unit>,
        start: [f64; N],
        get: Getter<M, f64>,
        set: Setter<M, f64>,
    ) -> &mut Self {
        self.push_array(name, N, description, Causality::Parameter, |i| Kind::Real {
            unit,
            start: Some(start[i]),
            get,
            set: Some(set),
        })
    }

    /// Continuous Real inputs `name[1]`..`name[n]`.
    pub fn real_inputs<const N: usize>(
        &mut self,
        name: &str,
        description: impl Fn(usize) -> String,
        unit: Option<&'static Unit>,
        start: [f64; N],
        get: Getter<M, f64>,
        set: Setter<M, f64>,
    ) -> &mut Self {
        self.push_array(name, N, description, Causality::Input, |i| Kind::Real {
            unit,
            start: Some(start[i]),
            get,
            set: Some(set),
        })
    }

    /// A continuous Real output.
    pub fn real_output(
        &mut self,
        name: &str,
        description: &str,
        unit: Option<&'static Unit>,
        get: Getter<M, f64>,
    ) -> &mut Self {
        self.push(
            name.into(),
            description.into(),
            0,
            Causality::Output,
            Kind::Real {
                unit,
                start: None,
                get,
                set: None,
            },
        )
    }

    /// Continuous Real outputs `name[1]`..`name[n]`.
    pub fn real_outputs(
        &mut self,
        name: &str,
        n: usize,
        description: impl Fn(usize) -> String,
        unit: Option<&'static Unit>,
        get: Getter<M, f64>,
    ) -> &mut Self {
        self.push_array(name, n, description, Causality::Output, |_| Kind::Real {
            unit,
            start: None,
            get,
            set: None,
        })
    }

    /// A fixed Integer parameter.
    pub fn integer_parameter(
        &mut self,
        name: &str,
        description: &str,
        start: i32,
        get: Getter<M, i32>,
        set: Setter<M, i32>,
    ) -> &mut Self {
        let kind = Kind::Integer {
            start: Some(start),
            get,
            set: Some(set),
        };
        self.push(name.into(), description.into(), 0, Causality::Parameter, kind)
    }

    /// A fixed Enumeration parameter.
    pub fn enumeration_parameter(
        &mut self,
        name: &str,
        description: &str,
        declared: &'static EnumType,
        start: i32,
        get: Getter<M, i32>,
        set: Setter<M, i32>,
    ) -> &mut Self {
        let kind = Kind::Enumeration {
            declared,
            start: Some(start),
            get,
            set: Some(set),
        };
        self.push(name.into(), description.into(), 0, Causality::Parameter, kind)
    }

    /// A discrete Boolean input.
    pub fn boolean_input(
        &mut self,
        name: &str,
        description: &str,
        start: bool,
        get: Getter<M, bool>,
        set: Setter<M, bool>,
    ) -> &mut Self {
        let kind = Kind::Boolean {
            start: Some(start),
            get,
            set: Some(set),
        };
        self.push(name.into(), description.into(), 0, Causality::Input, kind)
    }

    /// A discrete Boolean output.
    pub fn boolean_output(&mut self, name: &str, description: &str, get: Getter<M, bool>) -> &mut Self {
        self.push(
            name.into(),
            description.into(),
            0,
            Causality::Output,
            Kind::Boolean {
                start: None,
                get,
                set: None,
            },
        )
    }

    /// Marks the variables added last (`count` of them) tunable: settable between steps too.
    pub fn tunable(&mut self, count: usize) -> &mut Self {
        let n = self.vars.len();
        for v in &mut self.vars[n.saturating_sub(count)..] {
            // Only parameters have a tunable variability in FMI 2.0.
            if v.causality == Causality::Parameter {
                v.variability = Variability::Tunable;
            }
        }
        self
    }

    /// Requires the parameters added last (`count` of them) to be > 0.
    pub fn positive(&mut self, count: usize) -> &mut Self {
        self.rule(count, Rule::Positive)
    }

    /// Requires the parameters added last (`count` of them) to be >= 0.
    pub fn non_negative(&mut self, count: usize) -> &mut Self {
        self.rule(count, Rule::NonNegative)
    }

    fn rule(&mut self, count: usize, rule: Rule) -> &mut Self {
        let n = self.vars.len();
        for v in &mut self.vars[n.saturating_sub(count)..] {
            v.rule = Some(rule);
        }
        self
    }

    /// Marks the outputs added last (`count` of them) as depending on the inputs during
    /// initialization.
    pub fn depending_on_inputs(&mut self, count: usize) -> &mut Self {
        let n = self.vars.len();
        for v in &mut self.vars[n.saturating_sub(count)..] {
            v.initial_dependencies = InitialDependencies::ParametersAndInputs;
        }
        self
    }

    /// Marks the outputs added last (`count` of them) as depending on the named inputs during
    /// initialization.
    pub fn depending_on(&mut self, count: usize, inputs: &'static [&'static str]) -> &mut Self {
        let n = self.vars.len();
        for v in &mut self.vars[n.saturating_sub(count)..] {
            v.initial_dependencies = InitialDependencies::ParametersAnd(inputs);
        }
        self
    }
}

/// A parameter value that the model refuses, with the variable it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    /// The variable's name as in the modelDescription.
    pub name: String,
    /// Its value, as text.
    pub value: String,
    /// What a legal value is, e.g. "must be > 0".
    pub rule: &'static str,
}

impl std::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {} is invalid: {}", self.name, self.value, self.rule)
    }
}

/// Collects the parameter checks of a model's `validate`.
#[derive(Debug, Default)]
pub struct Checks {
    errors: Vec<ParameterError>,
}

impl Checks {
    /// Records an error unless `ok`.
    pub fn require(&mut self, ok: bool, name: &str, value: impl std::fmt::Display, rule: &'static str) {
        if !ok {
            self.errors.push(ParameterError {
                name: name.to_string(),
                value: value.to_string(),
                rule,
            });
        }
    }

    /// Applies the [`Rule`]s of the variable table to `model`.
    pub fn rules<M>(&mut self, vars: &[Variable<M>], model: &M) {
        for v in vars {
            if let (Some(rule), Kind::Real { get, .. }) = (v.rule, &v.kind) {
                let value = get(model, v.index);
                self.require(rule.holds(value), &v.name, value, rule.text());
            }
        }
    }

    /// The errors found, or `Ok` if none.
    pub fn finish(self) -> Result<(), Vec<ParameterError>> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(self.errors)
        }
    }
}

/// How a step that could not be completed ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The model computed only up to `reached` (its state is the one at `reached`): fmi2Discard.
    Discard {
        /// Last time to which the step was computed, s.
        reached: f64,
        /// What happened, with the time.
        message: String,
    },
    /// The model cannot go on: fmi2Error.
    Error {
        /// What happened, with the time.
        message: String,
    },
}

/// A model's variable table: built by its function on first use, freed when the FMU's library is
/// unloaded ([`crate::Fmu::unload`]).
pub struct VariableTable<M> {
    build: fn() -> Vec<Variable<M>>,
    table: PerLoad<Vec<Variable<M>>>,
}

impl<M> VariableTable<M> {
    /// For a `static`: the table that `build` returns.
    pub const fn new(build: fn() -> Vec<Variable<M>>) -> Self {
        VariableTable {
            build,
            table: PerLoad::new(),
        }
    }

    /// The variables, built on first use.
    pub fn get(&self) -> &[Variable<M>] {
        self.table.get_or_init(self.build)
    }

    /// Whether the table has been built (and not released since).
    pub fn is_built(&self) -> bool {
        self.table.is_built()
    }

    /// Frees the table.
    ///
    /// # Safety
    /// As [`PerLoad::release`]: nothing may use the table during or after the call.
    pub unsafe fn release(&self) {
        // SAFETY: the caller's contract.
        unsafe { self.table.release() }
    }
}

/// A model that the layer can export as an FMI 2.0 Co-Simulation FMU.
///
/// The whole model, parameters, inputs, outputs and internal state, is one plain value: the layer
/// saves and restores FMU states by cloning and serializing it.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// Identity, capabilities and documentation.
    const INFO: ModelInfo;

    /// The model's variable table, a `static` of its crate.
    fn variable_table() -> &'static VariableTable<Self>;

    /// The variables. A variable's value reference is its position in this table, so new
    /// variables are appended, never inserted.
    fn variables() -> &'static [Variable<Self>] {
        Self::variable_table().get()
    }

    /// A model whose values the layer will then set to the start values of the table.
    fn new() -> Self;

    /// Checks the parameters at fmi2ExitInitializationMode beyond the table's range rules
    /// (which the layer applies first), naming each bad variable and value.
    fn validate(&self) -> Result<(), Vec<ParameterError>> {
        Ok(())
    }

    /// Computes the internal state and the outputs at `start_time` from the parameters and
    /// inputs. Called with valid parameters only.
    fn initialize(&mut self, start_time: f64, log: &Log) -> Result<(), String>;

    /// Advances from `t` to exactly `t + h` with the inputs as they are, and updates the outputs
    /// to their values at `t + h`.
    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepFailure>;
}
