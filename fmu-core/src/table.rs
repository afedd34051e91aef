//! Declaring a model's variable table: one statement per variable or array, carrying all its options.
//!
//! ```ignore
//! t.real_parameters("m", "Mass of link {j}", Some(&KG), [1.0; 4], field!(|m, i| m.p.mass[i]))
//!     .non_negative();
//! t.real_output("load.x", "Load centre, x", Some(&M), |m, _| m.out.load[0])
//!     .depends_on(&["grasp"]);
//! ```
//!
//! A variable's value reference is its position in the table, so rows are appended, never
//! inserted. An array row `x` declares `x[1]`..`x[n]`, each with `{j}` in its description
//! replaced by its element number.

use model_description::{Causality, Variability};

use crate::per_load::PerLoad;
use crate::units::Unit;
use crate::variable::{EnumType, Getter, InitialDependencies, Kind, Rule, Setter, Variable};

/// Read and write access to one model field (element `index` of an array field).
pub struct Field<M, T> {
    /// Reads the value.
    pub get: Getter<M, T>,
    /// Writes the value.
    pub set: Setter<M, T>,
}

impl<M, T> Field<M, T> {
    /// Access through a getter and a setter (where the two reach the field by different paths).
    pub const fn new(get: Getter<M, T>, set: Setter<M, T>) -> Self {
        Field { get, set }
    }
}

/// A [`Field`] from one place expression, named once: `field!(|m| m.p.mu)` for a scalar,
/// `field!(|m, i| m.p.mass[i])` for element `i` of an array.
#[macro_export]
macro_rules! field {
    (|$m:ident| $place:expr) => {
        $crate::Field::new(|$m, _| $place, |$m, _, value| $place = value)
    };
    (|$m:ident, $i:ident| $place:expr) => {
        $crate::Field::new(|$m, $i| $place, |$m, $i, value| $place = value)
    };
}

/// Builds a variable table in value-reference order.
pub struct Table<M> {
    vars: Vec<Variable<M>>,
}

impl<M> Default for Table<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// The variables of the row just declared, to give them options: the options apply to this
/// row's variables and no others.
pub struct Row<'a, M> {
    vars: &'a mut [Variable<M>],
}

impl<M> Row<'_, M> {
    /// Tunable parameters: settable between steps too (FMI 2.0 has tunable parameters only).
    pub fn tunable(self) -> Self {
        for v in self.vars.iter_mut() {
            debug_assert_eq!(v.causality, Causality::Parameter, "{} is not a parameter", v.name);
            v.variability = Variability::Tunable;
        }
        self
    }

    /// Real parameters that must be > 0.
    pub fn positive(self) -> Self {
        self.rule(Rule::Positive)
    }

    /// Real parameters that must be >= 0.
    pub fn non_negative(self) -> Self {
        self.rule(Rule::NonNegative)
    }

    fn rule(self, rule: Rule) -> Self {
        for v in self.vars.iter_mut() {
            debug_assert!(
                matches!(v.kind, Kind::Real { .. }) && v.causality == Causality::Parameter,
                "{}: range rules are for Real parameters",
                v.name
            );
            v.rule = Some(rule);
        }
        self
    }

    /// Outputs that depend on every input during initialization.
    pub fn depends_on_inputs(self) -> Self {
        self.initial_dependencies(|_| InitialDependencies::ParametersAndInputs)
    }

    /// Outputs that depend on the named inputs during initialization.
    pub fn depends_on(self, inputs: &[&str]) -> Self {
        let names: Vec<String> = inputs.iter().map(|s| s.to_string()).collect();
        self.initial_dependencies(|_| InitialDependencies::ParametersAnd(names.clone()))
    }

    /// Array outputs whose element j depends on element j of the input array `input` (and on
    /// no other input) during initialization.
    pub fn depends_on_element_of(self, input: &str) -> Self {
        self.initial_dependencies(|i| InitialDependencies::ParametersAnd(vec![format!("{input}[{}]", i + 1)]))
    }

    /// Outputs and state derivatives whose element `i` depends in initialization mode on the
    /// parameters and the inputs named by `names(i)`.
    pub fn initial_dependencies_on(self, names: impl Fn(usize) -> Vec<String>) -> Self {
        self.initial_dependencies(|i| InitialDependencies::ParametersAnd(names(i)))
    }

    fn initial_dependencies(self, deps: impl Fn(usize) -> InitialDependencies) -> Self {
        for v in self.vars.iter_mut() {
            debug_assert!(
                v.causality == Causality::Output || v.derivative_of.is_some(),
                "{} is neither an output nor a state derivative",
                v.name
            );
            v.initial_dependencies = deps(v.index);
        }
        self
    }

    /// Outputs, state derivatives and continuous locals (event indicators) whose element `i`
    /// depends, between events (Model Exchange), on the continuous states and inputs named by
    /// `names(i)`; without this option they depend on none (on the time and the parameters only).
    pub fn continuous_dependencies<S: Into<String>>(self, names: impl Fn(usize) -> Vec<S>) -> Self {
        for v in self.vars.iter_mut() {
            debug_assert!(
                matches!(v.causality, Causality::Output | Causality::Local),
                "{} is neither an output nor a local variable",
                v.name
            );
            v.dependencies = names(v.index).into_iter().map(Into::into).collect();
        }
        self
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

    /// Appends `name[1]`..`name[n]` for `elements = Some(n)`, or the scalar `name` for `None`.
    fn push(
        &mut self,
        name: &str,
        description: &str,
        elements: Option<usize>,
        causality: Causality,
        kind: impl Fn(usize) -> Kind<M>,
    ) -> Row<'_, M> {
        let from = self.vars.len();
        let indices = 0..elements.unwrap_or(1);
        for i in indices {
            let kind = kind(i);
            let variability = match causality {
                Causality::Parameter => Variability::Fixed,
                _ if matches!(kind, Kind::Real { .. }) => Variability::Continuous,
                _ => Variability::Discrete,
            };
            let (name, description) = match elements {
                Some(_) => (
                    format!("{name}[{}]", i + 1),
                    description.replace("{j}", &(i + 1).to_string()),
                ),
                None => (name.to_owned(), description.to_owned()),
            };
            self.vars.push(Variable {
                name,
                description,
                index: i,
                causality,
                variability,
                kind,
                initial_dependencies: InitialDependencies::Parameters,
                rule: None,
                derivative_of: None,
                dependencies: Vec::new(),
            });
        }
        Row {
            vars: &mut self.vars[from..],
        }
    }

    /// A fixed Real parameter.
    pub fn real_parameter(
        &mut self,
        name: &str,
        description: &str,
        unit: Option<&'static Unit>,
        start: f64,
        field: Field<M, f64>,
    ) -> Row<'_, M> {
        self.push(name, description, None, Causality::Parameter, |_| {
            real(unit, Some(start), &field)
        })
    }

    /// Fixed Real parameters `name[1]`..`name[N]`.
    pub fn real_parameters<const N: usize>(
        &mut self,
        name: &str,
        description: &str,
        unit: Option<&'static Unit>,
        start: [f64; N],
        field: Field<M, f64>,
    ) -> Row<'_, M> {
        self.push(name, description, Some(N), Causality::Parameter, |i| {
            real(unit, Some(start[i]), &field)
        })
    }

    /// Continuous Real inputs `name[1]`..`name[N]`.
    pub fn real_inputs<const N: usize>(
        &mut self,
        name: &str,
        description: &str,
        unit: Option<&'static Unit>,
        start: [f64; N],
        field: Field<M, f64>,
    ) -> Row<'_, M> {
        self.push(name, description, Some(N), Causality::Input, |i| {
            real(unit, Some(start[i]), &field)
        })
    }

    /// A continuous Real output.
    pub fn real_output(
        &mut self,
        name: &str,
        description: &str,
        unit: Option<&'static Unit>,
        get: Getter<M, f64>,
    ) -> Row<'_, M> {
        self.push(name, description, None, Causality::Output, |_| output(unit, get))
    }

    /// Continuous Real outputs `name[1]`..`name[n]`.
    pub fn real_outputs(
        &mut self,
        name: &str,
        n: usize,
        description: &str,
        unit: Option<&'static Unit>,
        get: Getter<M, f64>,
    ) -> Row<'_, M> {
        self.push(name, description, Some(n), Causality::Output, |_| {
            output(unit, get)
        })
    }

    /// A fixed Integer parameter.
    pub fn integer_parameter(
        &mut self,
        name: &str,
        description: &str,
        start: i32,
        field: Field<M, i32>,
    ) -> Row<'_, M> {
        self.push(name, description, None, Causality::Parameter, |_| Kind::Integer {
            start: Some(start),
            get: field.get,
            set: Some(field.set),
        })
    }

    /// A fixed Enumeration parameter of type `declared`.
    pub fn enumeration_parameter(
        &mut self,
        name: &str,
        description: &str,
        declared: &'static EnumType,
        start: i32,
        field: Field<M, i32>,
    ) -> Row<'_, M> {
        self.push(name, description, None, Causality::Parameter, |_| {
            Kind::Enumeration {
                declared,
                start: Some(start),
                get: field.get,
                set: Some(field.set),
            }
        })
    }

    /// A discrete Boolean input.
    pub fn boolean_input(
        &mut self,
        name: &str,
        description: &str,
        start: bool,
        field: Field<M, bool>,
    ) -> Row<'_, M> {
        self.push(name, description, None, Causality::Input, |_| Kind::Boolean {
            start: Some(start),
            get: field.get,
            set: Some(field.set),
        })
    }

    /// A discrete Boolean output.
    pub fn boolean_output(&mut self, name: &str, description: &str, get: Getter<M, bool>) -> Row<'_, M> {
        self.push(name, description, None, Causality::Output, |_| Kind::Boolean {
            start: None,
            get,
            set: None,
        })
    }
}

impl<M> Table<M> {
    /// A continuous Real local variable: calculated by the model, readable, never set (an event
    /// indicator, which FMI 3.0 must reference by a variable and not list as initial unknown).
    pub fn real_local(
        &mut self,
        name: &str,
        description: &str,
        unit: Option<&'static Unit>,
        get: Getter<M, f64>,
    ) -> Row<'_, M> {
        self.push(name, description, None, Causality::Local, |_| output(unit, get))
    }

    /// The state derivatives `der(x)` of the continuous states `states` (names of Real
    /// variables declared before, each with the unit of its derivative), appended in that
    /// order, which is the order of the state vector; element `k` reads `get(model, k)`. Each
    /// state then is a continuous state of Model Exchange, and its derivative a local variable
    /// whose `derivative` names it. `{x}` in the description is replaced by the state's name.
    pub fn state_derivatives(
        &mut self,
        states: &[(&str, Option<&'static Unit>)],
        description: &str,
        get: Getter<M, f64>,
    ) -> Row<'_, M> {
        let from = self.vars.len();
        for (k, &(state, unit)) in states.iter().enumerate() {
            let position = self.vars.iter().position(|v| v.name == state);
            debug_assert!(
                position.is_some(),
                "state {state} is not declared before its derivative"
            );
            self.vars.push(Variable {
                name: format!("der({state})"),
                description: description.replace("{x}", state),
                index: k,
                causality: Causality::Local,
                variability: Variability::Continuous,
                kind: Kind::Real {
                    unit,
                    start: None,
                    get,
                    set: None,
                },
                initial_dependencies: InitialDependencies::Parameters,
                rule: None,
                derivative_of: position,
                dependencies: Vec::new(),
            });
        }
        Row {
            vars: &mut self.vars[from..],
        }
    }
}

fn real<M>(unit: Option<&'static Unit>, start: Option<f64>, field: &Field<M, f64>) -> Kind<M> {
    Kind::Real {
        unit,
        start,
        get: field.get,
        set: Some(field.set),
    }
}

fn output<M>(unit: Option<&'static Unit>, get: Getter<M, f64>) -> Kind<M> {
    Kind::Real {
        unit,
        start: None,
        get,
        set: None,
    }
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
