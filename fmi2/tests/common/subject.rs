//! [`Subject`]: what the shared suites need to know of a model they run against.
//!
//! The suites are the call sequence and the bad arguments; `for_each_subject!` makes a
//! `#[test]` per subject of each generic test.

use std::ffi::CString;

use fmi2::state::State;
use fmi2::testing::{guid, Inst, Setting, Value, Var};
use fmi2::Model;

/// A fixed parameter with a range rule: a value the rule refuses at
/// fmi2ExitInitializationMode, the rule's text, and a value it accepts.
#[derive(Debug, Clone, Copy)]
pub struct Ranged {
    pub bad: Setting,
    pub rule: &'static str,
    pub good: Value,
}

impl Ranged {
    pub fn new(bad: Setting, rule: &'static str, good: Value) -> Self {
        Ranged { bad, rule, good }
    }

    /// The layer's message about the bad value.
    pub fn fragment(&self) -> String {
        format!(
            "{} = {} is invalid: {}",
            self.bad.var.name, self.bad.value, self.rule
        )
    }
}

/// An Enumeration variable and its declared items.
#[derive(Debug, Clone, Copy)]
pub struct Enumeration {
    pub var: Var,
    pub type_name: &'static str,
    pub items: &'static [i32],
    pub start: i32,
    pub tunable: bool,
}

/// A model the shared suites (call sequence, bad arguments) run against, and what they need
/// to know of it: variables of each kind with valid values, and how to reach each state.
pub trait Subject: Model {
    const LABEL: &'static str;
    /// The communication step of the drivers, s.
    const H: f64;
    /// Another FMU (another model identifier): its instances and states must be refused.
    type Foreign: Subject;
    /// The states `drive` reaches.
    fn reachable() -> &'static [State];
    /// A Real input and a value for it.
    fn real_input() -> Setting;
    fn boolean_input() -> Option<Setting>;
    /// Fixed parameters with valid values, a Real one first.
    fn fixed() -> Vec<Setting>;
    /// Fixed Real parameters with range rules (at least one).
    fn ranged() -> Vec<Ranged>;
    /// Tunable parameters with valid values other than their start values.
    fn tunable() -> Vec<Setting>;
    /// Tunable values the model refuses after initialization, with the message fragment.
    fn tunable_refused() -> Vec<(Setting, &'static str)>;
    /// An Integer variable (not an Enumeration).
    fn integer() -> Option<Var>;
    fn enumeration() -> Option<Enumeration>;
    fn real_outputs() -> [Var; 3];
    fn boolean_output() -> Option<Var>;
    /// Makes the step from `t` fail so that it ends in `target` (StepFailed, or where
    /// reachable Error or Fatal). Returns the FMU's time after it.
    fn break_step(inst: &Inst<Self>, t: f64, target: State) -> f64;
    /// GUIDs of other interfaces, each refused by fmi2Instantiate.
    fn other_guids() -> Vec<CString> {
        vec![guid::<Self::Foreign>()]
    }
}

/// One `#[test]` per subject for each generic test `fn name<S: Subject>()`: `name::toy`,
/// `name::plant`, `name::controller`.
macro_rules! for_each_subject {
    ($($test:ident),+ $(,)?) => {$(
        mod $test {
            #[test]
            fn toy() {
                super::$test::<$crate::common::PointMass>()
            }
            #[test]
            fn plant() {
                super::$test::<::fmu_plant::Plant>()
            }
            #[test]
            fn controller() {
                super::$test::<::fmu_controller::Controller>()
            }
        }
    )+};
}
// Not every test binary uses it.
#[allow(unused_imports)]
pub(crate) use for_each_subject;

/// The Integer or Enumeration variable the suites read.
pub fn integer_var<M: Subject>() -> Var {
    M::integer()
        .or(M::enumeration().map(|e| e.var))
        .unwrap_or_else(|| panic!("{} has no Integer variable", M::LABEL))
}

/// A Boolean variable to read: an output if there is one.
pub fn boolean_var<M: Subject>() -> Var {
    M::boolean_output()
        .or(M::boolean_input().map(|s| s.var))
        .unwrap_or_else(|| panic!("{} has no Boolean variable", M::LABEL))
}

/// Whether a parameter setting is allowed in `state` (inputs always are).
fn writable<M: Subject>(s: &Setting, state: State) -> bool {
    M::tunable().iter().any(|t| t.var == s.var)
        || matches!(state, State::Instantiated | State::InitializationMode)
}

/// The Integer settings the instance accepts in `state`.
pub fn settable_integers<M: Subject>(state: State) -> Vec<Setting> {
    M::tunable()
        .into_iter()
        .chain(M::fixed())
        .filter(|s| matches!(s.value, Value::Integer(_)) && writable::<M>(s, state))
        .collect()
}
