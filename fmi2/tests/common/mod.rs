//! Shared by the test binaries: a toy model exported through the layer, the subjects of the
//! shared suites (the toys and the two real FMUs, the plant and the controller) and a test host
//! that calls the generic functions of `fmi2::api` (the code behind the C symbols of
//! `export_fmu!`), with a logger that records every message per instance.
#![allow(dead_code, unused_macros)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::marker::PhantomData;
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi2::api;
use fmi2::ffi::{
    Boolean, CallbackFunctions, CallbackLogger, Component, FmiString, FmuState, ValueReference,
    CO_SIMULATION, DO_STEP_STATUS, FALSE, LAST_SUCCESSFUL_TIME, PENDING_STATUS, TERMINATED, TRUE,
};
use fmi2::logging::Category;
use fmi2::state::{Function, State};
use fmi2::units::{Unit, KG, M, M_PER_S2, N};
use fmi2::{Checks, EnumType, Fmu, Instance, Log, Model, ModelInfo, ParameterError, Status, StepFailure};
use fmi2::{Field, Table, Variable, VariableTable};
use fmu_controller::Controller;
use fmu_plant::Plant;
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------------------------------------
// The toy model: a damped point mass m x'' = gain F - c x'.

/// Value references: positions in the variable table.
pub mod vr {
    pub const F: u32 = 0;
    pub const FAIL: u32 = 1;
    pub const M: u32 = 2;
    pub const C: u32 = 3;
    pub const GAIN: u32 = 4;
    pub const SUBSTEPS: u32 = 5;
    pub const METHOD: u32 = 6;
    pub const X0: u32 = 7;
    pub const X: u32 = 8;
    pub const V: u32 = 9;
    pub const A: u32 = 10;
    pub const ENERGY: u32 = 11;
    pub const MOVING: u32 = 12;
    /// One past the last.
    pub const COUNT: u32 = 13;
    /// The Real outputs.
    pub const REAL_OUTPUTS: [u32; 4] = [X, V, A, ENERGY];
}

/// A force for which the toy panics inside `do_step`: the only way to reach the panic guard.
pub const PANIC_FORCE: f64 = 13013.0;
/// A force whose kinetic energy overflows in the third of four substeps (m = 1, h = 0.1,
/// semi-implicit Euler): the step is discarded at t + 2 h / 4.
pub const HUGE_FORCE: f64 = 3e155;

pub const N_S_PER_M: Unit = Unit {
    name: "N.s/m",
    kg: 1,
    m: 0,
    s: -1,
    rad: 0,
    display: &[],
};
pub const M_PER_S: Unit = Unit {
    name: "m/s",
    kg: 0,
    m: 1,
    s: -1,
    rad: 0,
    display: &[("km/h", 3.6)],
};
pub const J: Unit = Unit {
    name: "J",
    kg: 1,
    m: 2,
    s: -2,
    rad: 0,
    display: &[],
};

pub static METHOD: EnumType = EnumType {
    name: "Toy.Method",
    description: "Integration method",
    items: &[
        ("explicitEuler", 1, "Explicit Euler"),
        ("semiImplicitEuler", 2, "Semi-implicit (symplectic) Euler"),
        ("midpoint", 3, "Explicit midpoint rule"),
    ],
};

/// Everything of a toy instance: parameters, inputs, state (= outputs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToyState {
    pub f: f64,
    pub fail: bool,
    pub m: f64,
    pub c: f64,
    pub gain: f64,
    pub substeps: i32,
    pub method: i32,
    pub x0: f64,
    pub x: f64,
    pub v: f64,
    pub a: f64,
    pub energy: f64,
    pub moving: bool,
}

impl ToyState {
    pub fn zero() -> Self {
        ToyState {
            f: 0.0,
            fail: false,
            m: 0.0,
            c: 0.0,
            gain: 0.0,
            substeps: 0,
            method: 0,
            x0: 0.0,
            x: 0.0,
            v: 0.0,
            a: 0.0,
            energy: 0.0,
            moving: false,
        }
    }

    fn accel(&self, v: f64) -> f64 {
        (self.gain * self.f - self.c * v) / self.m
    }

    fn validate(&self) -> Result<(), Vec<ParameterError>> {
        let mut checks = Checks::default();
        checks.require(self.substeps >= 1, "substeps", self.substeps, "must be >= 1");
        checks.finish()
    }

    pub fn initialize(&mut self) -> Result<(), String> {
        self.x = self.x0;
        self.v = 0.0;
        self.a = self.accel(0.0);
        self.energy = 0.0;
        self.moving = false;
        Ok(())
    }

    pub fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepFailure> {
        if self.f == PANIC_FORCE {
            panic!("toy model: deliberate panic at F = {}", self.f);
        }
        if self.fail {
            return Err(StepFailure::Error {
                message: format!("toy model: failure requested at t = {t}"),
            });
        }
        let n = self.substeps;
        let dt = h / f64::from(n);
        for k in 0..n {
            let (x, v) = match self.method {
                1 => (self.x + self.v * dt, self.v + self.accel(self.v) * dt),
                2 => {
                    let v = self.v + self.accel(self.v) * dt;
                    (self.x + v * dt, v)
                }
                _ => {
                    let vm = self.v + self.accel(self.v) * dt / 2.0;
                    (self.x + vm * dt, self.v + self.accel(vm) * dt)
                }
            };
            let energy = 0.5 * self.m * v * v;
            let a = self.accel(v);
            if !(x.is_finite() && v.is_finite() && a.is_finite() && energy.is_finite()) {
                let reached = t + f64::from(k) * dt;
                return Err(StepFailure::Discard {
                    reached,
                    message: format!("toy model: state not finite after t = {reached}"),
                });
            }
            (self.x, self.v, self.a, self.energy) = (x, v, a, energy);
        }
        let moving = self.v.abs() > 1e-3;
        if moving != self.moving {
            log.event(&format!("moving = {moving} at t = {}", t + h));
        }
        self.moving = moving;
        Ok(())
    }
}

/// Access to the toy data of each toy type.
pub trait Toy: Subject {
    fn toy(&self) -> &ToyState;
    fn toy_mut(&mut self) -> &mut ToyState;
}

fn toy_variables<T: Toy>(m_start: f64) -> Vec<Variable<T>> {
    let mut t = Table::<T>::new();
    t.real_inputs(
        "F",
        "Applied force",
        Some(&N),
        [0.0],
        Field::new(|s, _| s.toy().f, |s, _, v| s.toy_mut().f = v),
    );
    t.boolean_input(
        "fail",
        "When true, the next step fails with fmi2Error",
        false,
        Field::new(|s, _| s.toy().fail, |s, _, v| s.toy_mut().fail = v),
    );
    t.real_parameter(
        "m",
        "Mass",
        Some(&KG),
        m_start,
        Field::new(|s, _| s.toy().m, |s, _, v| s.toy_mut().m = v),
    )
    .positive();
    t.real_parameter(
        "c",
        "Viscous damping",
        Some(&N_S_PER_M),
        0.5,
        Field::new(|s, _| s.toy().c, |s, _, v| s.toy_mut().c = v),
    )
    .non_negative();
    t.real_parameter(
        "gain",
        "Factor on the applied force",
        None,
        1.0,
        Field::new(|s, _| s.toy().gain, |s, _, v| s.toy_mut().gain = v),
    )
    .tunable();
    t.integer_parameter(
        "substeps",
        "Integration substeps per communication step",
        4,
        Field::new(|s, _| s.toy().substeps, |s, _, v| s.toy_mut().substeps = v),
    )
    .tunable();
    t.enumeration_parameter(
        "method",
        "Integration method",
        &METHOD,
        2,
        Field::new(|s, _| s.toy().method, |s, _, v| s.toy_mut().method = v),
    );
    t.real_parameter(
        "x0",
        "Initial position",
        Some(&M),
        0.1,
        Field::new(|s, _| s.toy().x0, |s, _, v| s.toy_mut().x0 = v),
    );
    t.real_output("x", "Position", Some(&M), |s, _| s.toy().x);
    t.real_output("v", "Velocity", Some(&M_PER_S), |s, _| s.toy().v);
    t.real_output("a", "Acceleration", Some(&M_PER_S2), |s, _| s.toy().a)
        .depends_on_inputs();
    t.real_output("energy", "Kinetic energy", Some(&J), |s, _| s.toy().energy);
    t.boolean_output("moving", "|v| > 1 mm/s", |s, _| s.toy().moving);
    t.build()
}

macro_rules! toy_model {
    ($name:ident, $id:literal, $m_start:expr, $foreign:ty) => {
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct $name(pub ToyState);

        impl Model for $name {
            const INFO: ModelInfo = ModelInfo {
                model_name: $id,
                model_identifier: $id,
                description: "Damped point mass (test model of the fmi2 layer)",
                author: "fmi2 tests",
                copyright: "none",
                license: "MIT OR Apache-2.0",
                version: "1",
                start_time: 0.0,
                stop_time: 10.0,
                step_size: 0.01,
                documentation: "<p>m x'' = gain F - c x'</p>",
            };
            fn variable_table() -> &'static VariableTable<Self> {
                static VARIABLES: VariableTable<$name> =
                    VariableTable::new(|| toy_variables::<$name>($m_start));
                &VARIABLES
            }
            fn new() -> Self {
                $name(ToyState::zero())
            }
            fn validate(&self) -> Result<(), Vec<ParameterError>> {
                self.0.validate()
            }
            fn initialize(&mut self, _start_time: f64, _log: &Log) -> Result<(), String> {
                self.0.initialize()
            }
            fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepFailure> {
                self.0.do_step(t, h, log)
            }
        }

        impl Toy for $name {
            fn toy(&self) -> &ToyState {
                &self.0
            }
            fn toy_mut(&mut self) -> &mut ToyState {
                &mut self.0
            }
        }

        impl Subject for $name {
            const LABEL: &'static str = stringify!($name);
            const H: f64 = 0.1;
            type Foreign = $foreign;
            fn fmu() -> &'static Fmu<Self> {
                static FMU: Fmu<$name> = Fmu::new();
                &FMU
            }
            fn reachable() -> &'static [State] {
                &REACHABLE
            }
            fn real_input() -> Setting {
                real::<Self>("F[1]", 2.0)
            }
            fn boolean_input() -> Option<Setting> {
                Some(boolean::<Self>("fail", false))
            }
            fn fixed() -> Vec<Setting> {
                vec![real::<Self>("x0", 0.25), integer::<Self>("method", 1)]
            }
            fn ranged() -> Vec<Ranged> {
                vec![
                    Ranged::new(real::<Self>("m", -1.0), "must be > 0", Value::Real(2.0)),
                    Ranged::new(real::<Self>("c", -0.5), "must be >= 0", Value::Real(0.0)),
                ]
            }
            fn tunable() -> Vec<Setting> {
                vec![real::<Self>("gain", 2.5), integer::<Self>("substeps", 7)]
            }
            fn tunable_refused() -> Vec<(Setting, &'static str)> {
                vec![
                    (
                        integer::<Self>("substeps", 0),
                        "substeps = 0 is invalid: must be >= 1",
                    ),
                    (integer::<Self>("substeps", -3), "substeps = -3"),
                ]
            }
            fn integer() -> Option<Var> {
                Some(var::<Self>("substeps"))
            }
            fn enumeration() -> Option<Enumeration> {
                Some(Enumeration {
                    var: var::<Self>("method"),
                    type_name: "Toy.Method",
                    items: &[1, 2, 3],
                    start: 2,
                    tunable: false,
                })
            }
            fn real_outputs() -> [Var; 3] {
                [var::<Self>("x"), var::<Self>("v"), var::<Self>("energy")]
            }
            fn boolean_output() -> Option<Var> {
                Some(var::<Self>("moving"))
            }
            fn break_step(inst: &Inst<Self>, t: f64, target: State) -> f64 {
                toy_break_step(inst, t, target)
            }
            fn other_guids() -> Vec<CString> {
                let own = guid::<Self>();
                [
                    guid::<PointMass>(),
                    guid::<PointMassHeavy>(),
                    guid::<OtherMass>(),
                ]
                .into_iter()
                .filter(|g| *g != own)
                .collect()
            }
        }
    };
}

// The foreign FMU of each toy has another model identifier, hence another instance tag.
toy_model!(PointMass, "PointMass", 1.0, OtherMass);
// The same interface with one start value changed: its GUID must differ.
toy_model!(PointMassHeavy, "PointMass", 2.0, OtherMass);
// Another FMU: its instances and states must be refused by PointMass's functions.
toy_model!(OtherMass, "OtherMass", 1.0, PointMass);
// For tests/unload.rs only: unloading frees their tables and refuses fmi2Instantiate for good.
toy_model!(UnloadedIdle, "UnloadedIdle", 1.0, PointMass);
toy_model!(UnloadedBusy, "UnloadedBusy", 1.0, PointMass);

/// A toy step that ends in `target`: a force whose energy overflows (fmi2Discard), the `fail`
/// input (fmi2Error), or the force at which the toy panics (fmi2Fatal).
fn toy_break_step<M: Toy>(inst: &Inst<M>, t: f64, target: State) -> f64 {
    let ok = |s: Status| assert_eq!(s, Status::Ok, "driving to {target:?}: {:?}", inst.records());
    match target {
        State::StepFailed => {
            ok(inst.set_real(&[vr::F], &[HUGE_FORCE]));
            assert_eq!(inst.step(t, M::H), Status::Discard);
            t + 2.0 * (M::H / 4.0)
        }
        State::Error => {
            ok(inst.set_boolean(&[vr::FAIL], &[true]));
            assert_eq!(inst.step(t, M::H), Status::Error);
            t
        }
        State::Fatal => {
            ok(inst.set_real(&[vr::F], &[PANIC_FORCE]));
            assert_eq!(inst.step(t, M::H), Status::Fatal);
            t
        }
        other => unreachable!("no step ends in {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// The subjects of the shared suites: each toy, the plant and the controller.

/// A variable, found by its name in the model's table (its value reference is its position
/// there, as in the modelDescription).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Var {
    pub vr: ValueReference,
    pub name: &'static str,
}

pub fn var<M: Model>(name: &'static str) -> Var {
    let vr = M::variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::INFO.model_identifier));
    Var {
        vr: vr as ValueReference,
        name,
    }
}

/// One past the last value reference: the first unknown one.
pub fn unknown_vr<M: Model>() -> ValueReference {
    M::variables().len() as ValueReference
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// The function that sets a value of this type.
    pub fn setter(self) -> &'static str {
        match self {
            Value::Real(_) => "fmi2SetReal",
            Value::Integer(_) => "fmi2SetInteger",
            Value::Boolean(_) => "fmi2SetBoolean",
        }
    }
}

/// As the layer writes a value into its messages.
impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{b}"),
        }
    }
}

/// A variable and a value for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    pub var: Var,
    pub value: Value,
}

impl Setting {
    pub fn with(self, value: Value) -> Setting {
        Setting { value, ..self }
    }

    pub fn with_var(self, var: Var) -> Setting {
        Setting { var, ..self }
    }
}

pub fn real<M: Model>(name: &'static str, value: f64) -> Setting {
    Setting {
        var: var::<M>(name),
        value: Value::Real(value),
    }
}

pub fn integer<M: Model>(name: &'static str, value: i32) -> Setting {
    Setting {
        var: var::<M>(name),
        value: Value::Integer(value),
    }
}

pub fn boolean<M: Model>(name: &'static str, value: bool) -> Setting {
    Setting {
        var: var::<M>(name),
        value: Value::Boolean(value),
    }
}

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
    fn fmu() -> &'static Fmu<Self>;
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

/// The states an instance of a real FMU reaches. Error and Fatal are not among them: no model
/// path returns `StepFailure::Error` (a step either completes or is discarded) and none
/// panics; the toy covers those states.
pub const REAL_REACHABLE: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
];

impl Subject for Plant {
    const LABEL: &'static str = "DualArmPlant";
    const H: f64 = 1e-3;
    type Foreign = Controller;
    fn fmu() -> &'static Fmu<Self> {
        static FMU: Fmu<Plant> = Fmu::new();
        &FMU
    }
    fn reachable() -> &'static [State] {
        &REAL_REACHABLE
    }
    fn real_input() -> Setting {
        real::<Self>("u[1]", 2.0)
    }
    fn boolean_input() -> Option<Setting> {
        Some(boolean::<Self>("grasp", false))
    }
    fn fixed() -> Vec<Setting> {
        vec![real::<Self>("load.m0", 1.5), integer::<Self>("noise.seed", 7)]
    }
    fn ranged() -> Vec<Ranged> {
        vec![
            Ranged::new(real::<Self>("I[1]", -1.0), "must be > 0", Value::Real(0.09)),
            Ranged::new(real::<Self>("b[2]", -0.5), "must be >= 0", Value::Real(50.0)),
        ]
    }
    fn tunable() -> Vec<Setting> {
        Vec::new()
    }
    fn tunable_refused() -> Vec<(Setting, &'static str)> {
        Vec::new()
    }
    fn integer() -> Option<Var> {
        Some(var::<Self>("noise.seed"))
    }
    fn enumeration() -> Option<Enumeration> {
        None
    }
    fn real_outputs() -> [Var; 3] {
        [var::<Self>("theta[1]"), var::<Self>("F1"), var::<Self>("w[4]")]
    }
    fn boolean_output() -> Option<Var> {
        None
    }
    /// A torque so large that the first RK4 stage overflows: discarded where it started.
    fn break_step(inst: &Inst<Self>, t: f64, target: State) -> f64 {
        assert_eq!(target, State::StepFailed, "the plant cannot reach {target:?}");
        assert_eq!(inst.set_real(&[var::<Self>("u[1]").vr], &[1e300]), Status::Ok);
        assert_eq!(inst.step(t, Self::H), Status::Discard, "{:?}", inst.records());
        t
    }
}

impl Subject for Controller {
    const LABEL: &'static str = "DualArmController";
    const H: f64 = 1e-3;
    type Foreign = Plant;
    fn fmu() -> &'static Fmu<Self> {
        static FMU: Fmu<Controller> = Fmu::new();
        &FMU
    }
    fn reachable() -> &'static [State] {
        &REAL_REACHABLE
    }
    fn real_input() -> Setting {
        real::<Self>("theta[1]", 0.01)
    }
    fn boolean_input() -> Option<Setting> {
        None
    }
    fn fixed() -> Vec<Setting> {
        vec![real::<Self>("t_grasp", 2.5)]
    }
    fn ranged() -> Vec<Ranged> {
        vec![
            Ranged::new(real::<Self>("I[1]", -1.0), "must be > 0", Value::Real(0.09)),
            Ranged::new(real::<Self>("m[2]", -0.5), "must be >= 0", Value::Real(1.2)),
        ]
    }
    fn tunable() -> Vec<Setting> {
        vec![real::<Self>("Kp[1]", 25000.0), integer::<Self>("law", 3)]
    }
    fn tunable_refused() -> Vec<(Setting, &'static str)> {
        vec![
            (real::<Self>("Kp[1]", -1.0), "Kp[1] = -1 is invalid: must be >= 0"),
            (
                real::<Self>("tau_i[2]", 0.0),
                "tau_i[2] = 0 is invalid: must be > 0",
            ),
        ]
    }
    fn integer() -> Option<Var> {
        None
    }
    fn enumeration() -> Option<Enumeration> {
        Some(Enumeration {
            var: var::<Self>("law"),
            type_name: "ControlLaw",
            items: &[1, 2, 3],
            start: 2,
            tunable: true,
        })
    }
    fn real_outputs() -> [Var; 3] {
        [
            var::<Self>("u[1]"),
            var::<Self>("theta_ref[2]"),
            var::<Self>("ise_u[4]"),
        ]
    }
    fn boolean_output() -> Option<Var> {
        Some(var::<Self>("grasp"))
    }
    /// PID with a proportional gain so large that u^2 h overflows for the tracking error the
    /// drivers leave (the measured theta[1] is off the reference): the step is refused at t.
    fn break_step(inst: &Inst<Self>, t: f64, target: State) -> f64 {
        assert_eq!(
            target,
            State::StepFailed,
            "the controller cannot reach {target:?}"
        );
        assert_eq!(inst.set_integer(&[var::<Self>("law").vr], &[1]), Status::Ok);
        assert_eq!(inst.set_real(&[var::<Self>("Kp[1]").vr], &[1e308]), Status::Ok);
        assert_eq!(inst.step(t, Self::H), Status::Discard, "{:?}", inst.records());
        t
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

// ---------------------------------------------------------------------------------------------
// The test host.

#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub instance: String,
    pub status: Status,
    pub category: String,
    pub message: String,
}

/// The messages of one instance. Its address is the componentEnvironment, so every instance
/// logs into its own list and tests can run in parallel.
pub struct HostLog {
    magic: u64,
    records: Mutex<Vec<Record>>,
}

const HOST_MAGIC: u64 = 0x686f_7374_6c6f_6721;

impl HostLog {
    pub fn new() -> Box<Self> {
        Box::new(HostLog {
            magic: HOST_MAGIC,
            records: Mutex::new(Vec::new()),
        })
    }

    pub fn records(&self) -> Vec<Record> {
        self.records.lock().unwrap().clone()
    }

    pub fn take(&self) -> Vec<Record> {
        std::mem::take(&mut *self.records.lock().unwrap())
    }

    pub fn env(&self) -> *mut c_void {
        self as *const HostLog as *mut c_void
    }

    pub fn callbacks(&self) -> CallbackFunctions {
        CallbackFunctions {
            logger: logger(),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: self.env(),
        }
    }
}

fn text(p: *const c_char) -> String {
    assert!(!p.is_null(), "the layer passed a NULL string to the logger");
    // SAFETY: the layer passes NUL-terminated strings that live for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The logger, declared with the one variadic argument the layer passes.
///
/// `fmi2CallbackLogger` is variadic and stable Rust cannot define variadic functions. The layer
/// always calls it as `logger(env, name, status, category, "%s", message)`. On x86-64 System V
/// and on AArch64 (Linux) a call to a variadic function passes pointer and integer arguments in
/// the same registers as a call to a non-variadic one, so this function receives them intact.
/// (Not so on Apple AArch64, where variadic arguments go on the stack.) `status` is a C enum,
/// an `int`.
unsafe extern "C" fn record(
    env: *mut c_void,
    name: FmiString,
    status: c_int,
    category: FmiString,
    format: FmiString,
    message: FmiString,
) {
    // A panic here aborts the test binary: the failure is loud, which is what is wanted.
    assert_eq!(
        text(format),
        "%s",
        "the layer must pass the message as \"%s\" and one argument"
    );
    assert!(!env.is_null(), "componentEnvironment not passed back");
    // SAFETY: env is the address of a HostLog that outlives its instance (checked by magic).
    let host = unsafe { &*(env as *const HostLog) };
    assert_eq!(
        host.magic, HOST_MAGIC,
        "componentEnvironment is not the one given"
    );
    let status = match status {
        0 => Status::Ok,
        1 => Status::Warning,
        2 => Status::Discard,
        3 => Status::Error,
        4 => Status::Fatal,
        5 => Status::Pending,
        other => panic!("logger called with status {other}"),
    };
    let r = Record {
        instance: text(name),
        status,
        category: text(category),
        message: text(message),
    };
    host.records.lock().unwrap().push(r);
}

type Recorder = unsafe extern "C" fn(*mut c_void, FmiString, c_int, FmiString, FmiString, FmiString);

pub fn logger() -> CallbackLogger {
    // SAFETY: see `record`: ABI-compatible for the calls the layer makes.
    Some(unsafe {
        std::mem::transmute::<
            Recorder,
            unsafe extern "C" fn(*mut c_void, FmiString, Status, FmiString, FmiString, ...),
        >(record)
    })
}

/// fmi2Instantiate with every argument under the test's control.
#[allow(clippy::too_many_arguments)]
pub fn instantiate_raw<M: Subject>(
    name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resources: FmiString,
    functions: *const CallbackFunctions,
    logging_on: bool,
) -> Component {
    // SAFETY: the pointers are NULL or valid strings / callback structs.
    unsafe {
        api::instantiate::<M>(
            M::fmu(),
            name,
            fmu_type,
            guid,
            resources,
            functions,
            FALSE,
            Boolean::from(logging_on),
        )
    }
}

pub fn guid<M: Subject>() -> CString {
    CString::new(M::fmu().guid().unwrap()).unwrap()
}

pub const NAME: &str = "toy1";

/// One instance and its host log. Freed on drop.
pub struct Inst<M: Subject> {
    pub c: Component,
    pub host: Box<HostLog>,
    _model: PhantomData<M>,
}

impl<M: Subject> Inst<M> {
    pub fn new() -> Self {
        Self::with_logging(true)
    }

    pub fn with_logging(on: bool) -> Self {
        let host = HostLog::new();
        let name = CString::new(NAME).unwrap();
        let guid = guid::<M>();
        let cb = host.callbacks();
        let c = instantiate_raw::<M>(name.as_ptr(), CO_SIMULATION, guid.as_ptr(), null(), &cb, on);
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", host.records());
        host.take();
        Inst {
            c,
            host,
            _model: PhantomData,
        }
    }

    /// An instance that fmi2Instantiate returned with this host.
    pub fn adopt(c: Component, host: Box<HostLog>) -> Self {
        assert!(!c.is_null());
        Inst {
            c,
            host,
            _model: PhantomData,
        }
    }

    pub fn records(&self) -> Vec<Record> {
        self.host.records()
    }

    pub fn take(&self) -> Vec<Record> {
        self.host.take()
    }

    /// Messages with status fmi2Error.
    pub fn errors(&self) -> Vec<String> {
        self.records()
            .into_iter()
            .filter(|r| r.status == Status::Error)
            .map(|r| r.message)
            .collect()
    }

    // --- white box -------------------------------------------------------------------------

    fn instance(&self) -> &Instance<M> {
        // SAFETY: white box: a component of this layer is a live `Instance<M>` (the only way
        // to look at an instance in state Fatal, where the API refuses everything).
        unsafe { &*(self.c as *const Instance<M>) }
    }

    /// The FMI state, read from the instance itself.
    pub fn state(&self) -> State {
        self.instance().core().state()
    }

    pub fn time(&self) -> f64 {
        self.instance().core().time()
    }

    /// Everything the instance holds, read from the instance itself: its core in the
    /// serialized-state format, then which log categories are enabled.
    pub fn peek(&self) -> Vec<u8> {
        let inst = self.instance();
        let mut bytes = fmi2::snapshot::encode(inst.guid(), inst.core()).unwrap();
        for cat in [
            Category::Events,
            Category::Warning,
            Category::Discard,
            Category::Error,
            Category::Fatal,
            Category::Calls,
        ] {
            bytes.push(u8::from(inst.log().is_enabled(cat)));
        }
        bytes
    }

    /// The instance as the host sees it: fmi2GetFMUstate + fmi2SerializeFMUstate (where those
    /// are allowed), and the white-box view. The log is left as it was.
    pub fn fingerprint(&self) -> (Option<Vec<u8>>, Vec<u8>) {
        let before = self.records();
        let api = (!matches!(self.state(), State::Fatal)).then(|| self.snapshot());
        assert_eq!(self.records(), before, "taking a snapshot logged something");
        (api, self.peek())
    }

    // --- API wrappers ----------------------------------------------------------------------

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        unsafe {
            api::setup_experiment::<M>(
                self.c,
                FALSE,
                0.0,
                start,
                Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter(&self) -> Status {
        unsafe { api::enter_initialization_mode::<M>(self.c) }
    }

    pub fn exit(&self) -> Status {
        unsafe { api::exit_initialization_mode::<M>(self.c) }
    }

    /// Setup at `start`, enter and exit initialization mode, each asserted fmi2OK.
    pub fn init(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), Status::Ok, "{:?}", self.records());
        assert_eq!(self.enter(), Status::Ok, "{:?}", self.records());
        assert_eq!(self.exit(), Status::Ok, "{:?}", self.records());
    }

    pub fn step(&self, t: f64, h: f64) -> Status {
        unsafe { api::do_step::<M>(self.c, t, h, TRUE) }
    }

    pub fn terminate(&self) -> Status {
        unsafe { api::terminate::<M>(self.c) }
    }

    pub fn reset(&self) -> Status {
        unsafe { api::reset::<M>(self.c) }
    }

    pub fn set_real(&self, vrs: &[ValueReference], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { api::set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_integer(&self, vrs: &[ValueReference], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { api::set_integer::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_boolean(&self, vrs: &[ValueReference], values: &[bool]) -> Status {
        assert_eq!(vrs.len(), values.len());
        let v: Vec<Boolean> = values.iter().map(|&b| Boolean::from(b)).collect();
        unsafe { api::set_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[ValueReference]) -> (Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe { api::get_real::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn get_integer(&self, vrs: &[ValueReference]) -> (Status, Vec<i32>) {
        let mut v = vec![i32::MIN; vrs.len()];
        let s = unsafe { api::get_integer::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn get_boolean(&self, vrs: &[ValueReference]) -> (Status, Vec<Boolean>) {
        let mut v = vec![-7; vrs.len()];
        let s = unsafe { api::get_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    /// Sets the values of `settings`, all of one type, in one call.
    pub fn set_all(&self, settings: &[Setting]) -> Status {
        let vrs: Vec<ValueReference> = settings.iter().map(|s| s.var.vr).collect();
        let mut reals = Vec::new();
        let mut integers = Vec::new();
        let mut booleans = Vec::new();
        for s in settings {
            match s.value {
                Value::Real(x) => reals.push(x),
                Value::Integer(i) => integers.push(i),
                Value::Boolean(b) => booleans.push(b),
            }
        }
        match settings.first().map(|s| s.value) {
            Some(Value::Real(_)) if reals.len() == vrs.len() => self.set_real(&vrs, &reals),
            Some(Value::Integer(_)) if integers.len() == vrs.len() => self.set_integer(&vrs, &integers),
            Some(Value::Boolean(_)) if booleans.len() == vrs.len() => self.set_boolean(&vrs, &booleans),
            _ => panic!("settings of mixed or no types: {settings:?}"),
        }
    }

    pub fn set(&self, s: &Setting) -> Status {
        self.set_all(std::slice::from_ref(s))
    }

    /// The value of `s`'s variable, read as `s`'s type; the call must succeed.
    pub fn value(&self, s: &Setting) -> Value {
        let vr = s.var.vr;
        let (status, v) = match s.value {
            Value::Real(_) => {
                let (st, v) = self.get_real(&[vr]);
                (st, Value::Real(v[0]))
            }
            Value::Integer(_) => {
                let (st, v) = self.get_integer(&[vr]);
                (st, Value::Integer(v[0]))
            }
            Value::Boolean(_) => {
                let (st, v) = self.get_boolean(&[vr]);
                (st, Value::Boolean(v[0] != FALSE))
            }
        };
        assert_eq!(status, Status::Ok, "get {}: {:?}", s.var.name, self.records());
        v
    }

    /// fmi2GetReal that must succeed.
    pub fn real(&self, vr: ValueReference) -> f64 {
        let (s, v) = self.get_real(&[vr]);
        assert_eq!(s, Status::Ok, "fmi2GetReal({vr}): {:?}", self.records());
        v[0]
    }

    pub fn integer(&self, vr: ValueReference) -> i32 {
        let (s, v) = self.get_integer(&[vr]);
        assert_eq!(s, Status::Ok, "fmi2GetInteger({vr}): {:?}", self.records());
        v[0]
    }

    pub fn get_state(&self, s: &mut FmuState) -> Status {
        unsafe { api::get_fmu_state::<M>(self.c, s) }
    }

    pub fn set_state(&self, s: FmuState) -> Status {
        unsafe { api::set_fmu_state::<M>(self.c, s) }
    }

    pub fn free_state(&self, s: &mut FmuState) -> Status {
        unsafe { api::free_fmu_state::<M>(self.c, s) }
    }

    pub fn state_size(&self, s: FmuState) -> (Status, usize) {
        let mut size = usize::MAX;
        let st = unsafe { api::serialized_fmu_state_size::<M>(self.c, s, &mut size) };
        (st, size)
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate, both asserted fmi2OK.
    pub fn serialize(&self, s: FmuState) -> Vec<u8> {
        let (st, size) = self.state_size(s);
        assert_eq!(st, Status::Ok, "{:?}", self.records());
        let mut bytes = vec![0u8; size];
        let st = unsafe { api::serialize_fmu_state::<M>(self.c, s, bytes.as_mut_ptr().cast(), size) };
        assert_eq!(st, Status::Ok, "{:?}", self.records());
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8], s: &mut FmuState) -> Status {
        unsafe { api::deserialize_fmu_state::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), s) }
    }

    /// The instance's serialized FMU state, taken through the API (a temporary FMUstate).
    pub fn snapshot(&self) -> Vec<u8> {
        let mut s = null_mut();
        assert_eq!(self.get_state(&mut s), Status::Ok, "{:?}", self.records());
        let bytes = self.serialize(s);
        assert_eq!(self.free_state(&mut s), Status::Ok);
        assert!(s.is_null());
        bytes
    }

    pub fn real_status(&self, kind: c_int) -> (Status, f64) {
        let mut v = f64::NAN;
        let s = unsafe { api::get_real_status::<M>(self.c, kind, &mut v) };
        (s, v)
    }

    pub fn boolean_status(&self, kind: c_int) -> (Status, Boolean) {
        let mut v = -7;
        let s = unsafe { api::get_boolean_status::<M>(self.c, kind, &mut v) };
        (s, v)
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ptrs: Vec<FmiString> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe {
            api::set_debug_logging::<M>(
                self.c,
                Boolean::from(on),
                ptrs.len(),
                if ptrs.is_empty() { null() } else { ptrs.as_ptr() },
            )
        }
    }
}

impl<M: Subject> Drop for Inst<M> {
    fn drop(&mut self) {
        unsafe { api::free_instance::<M>(self.c) }
    }
}

// ---------------------------------------------------------------------------------------------
// Scenarios.

/// Communication step of the scenarios, s.
pub const H: f64 = 0.01;

/// The input force at step `k`: smooth with a kick every 17 steps.
pub fn force(k: usize) -> f64 {
    let kick = match k % 17 {
        0 => 1.0,
        _ => 0.0,
    };
    3.0 * (0.05 * k as f64).sin() + kick
}

/// The bits of every output after a step.
pub type Outputs = [u64; 5];

pub fn outputs<M: Toy>(inst: &Inst<M>) -> Outputs {
    let (s, r) = inst.get_real(&vr::REAL_OUTPUTS);
    assert_eq!(s, Status::Ok, "{:?}", inst.records());
    let (s, b) = inst.get_boolean(&[vr::MOVING]);
    assert_eq!(s, Status::Ok);
    [
        r[0].to_bits(),
        r[1].to_bits(),
        r[2].to_bits(),
        r[3].to_bits(),
        b[0] as u64,
    ]
}

/// An initialized instance with a few non-default parameters.
pub fn scenario_instance<M: Toy>() -> Inst<M> {
    let inst = Inst::<M>::with_logging(false);
    assert_eq!(inst.setup(0.0, None), Status::Ok);
    assert_eq!(inst.enter(), Status::Ok);
    assert_eq!(
        inst.set_real(&[vr::M, vr::C, vr::X0], &[1.5, 0.3, -0.2]),
        Status::Ok
    );
    assert_eq!(inst.set_integer(&[vr::METHOD], &[3]), Status::Ok);
    assert_eq!(inst.exit(), Status::Ok, "{:?}", inst.records());
    inst
}

/// Steps `ks` of the scenario: set inputs (and tunable parameters at fixed steps), step from
/// k H to (k + 1) H, read the outputs.
pub fn run<M: Toy>(inst: &Inst<M>, ks: std::ops::Range<usize>) -> Vec<Outputs> {
    ks.map(|k| {
        assert_eq!(inst.set_real(&[vr::F], &[force(k)]), Status::Ok);
        if k == 30 {
            assert_eq!(inst.set_real(&[vr::GAIN], &[1.5]), Status::Ok);
        }
        if k == 60 {
            assert_eq!(inst.set_integer(&[vr::SUBSTEPS], &[3]), Status::Ok);
        }
        let s = inst.step(k as f64 * H, H);
        assert_eq!(s, Status::Ok, "step {k}: {:?}", inst.records());
        outputs(inst)
    })
    .collect()
}

// ---------------------------------------------------------------------------------------------
// Driving an instance into each reachable state, and one valid call of each function.

/// The states an instance of this layer can reach (StepInProgress and StepCanceled need
/// asynchronous steps, which the layer does not offer).
pub const REACHABLE: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// Drives a fresh instance into `target` through the API: a fixed parameter set in
/// initialization mode, an input set and two steps, then what `target` needs. Returns the
/// FMU's time.
pub fn drive<M: Subject>(inst: &Inst<M>, target: State) -> f64 {
    assert_eq!(inst.state(), State::Instantiated);
    assert!(
        M::reachable().contains(&target),
        "{} does not reach {target:?}",
        M::LABEL
    );
    let ok = |s: Status| assert_eq!(s, Status::Ok, "driving to {target:?}: {:?}", inst.records());
    let h = M::H;
    let mut time = 0.0;
    if target != State::Instantiated {
        ok(inst.setup(0.0, None));
        ok(inst.enter());
        ok(inst.set(&M::fixed()[0]));
    }
    if !matches!(target, State::Instantiated | State::InitializationMode) {
        ok(inst.exit());
        ok(inst.set(&M::real_input()));
        ok(inst.step(0.0, h));
        ok(inst.step(h, h));
        time = h + h;
    }
    match target {
        State::StepFailed | State::Error | State::Fatal => time = M::break_step(inst, time, target),
        State::Terminated => ok(inst.terminate()),
        _ => {}
    }
    assert_eq!(inst.state(), target, "{:?}", inst.records());
    assert_eq!(inst.time().to_bits(), time.to_bits());
    time
}

/// Every function that takes an instance, except fmi2FreeInstance.
pub const INSTANCE_FUNCTIONS: [Function; 30] = [
    Function::SetDebugLogging,
    Function::SetupExperiment,
    Function::EnterInitializationMode,
    Function::ExitInitializationMode,
    Function::Terminate,
    Function::Reset,
    Function::GetReal,
    Function::GetInteger,
    Function::GetBoolean,
    Function::GetString,
    Function::SetReal,
    Function::SetInteger,
    Function::SetBoolean,
    Function::SetString,
    Function::GetFmuState,
    Function::SetFmuState,
    Function::FreeFmuState,
    Function::SerializedFmuStateSize,
    Function::SerializeFmuState,
    Function::DeSerializeFmuState,
    Function::GetDirectionalDerivative,
    Function::SetRealInputDerivatives,
    Function::GetRealOutputDerivatives,
    Function::DoStep,
    Function::CancelStep,
    Function::GetStatus,
    Function::GetRealStatus,
    Function::GetIntegerStatus,
    Function::GetBooleanStatus,
    Function::GetStringStatus,
];

/// What a valid call needs: an FMU state saved from this instance and its serialized bytes,
/// and the FMU's time for fmi2DoStep.
pub struct CallContext {
    pub saved: FmuState,
    pub bytes: Vec<u8>,
    pub time: f64,
}

/// The result of a call: its status, and for functions with an output argument whether the
/// output was written.
#[derive(Debug)]
pub struct CallResult {
    pub status: Status,
    pub wrote: Option<bool>,
}

/// Calls `f` with valid arguments. FMU states the call creates are freed again.
pub fn call_valid<M: Subject>(inst: &Inst<M>, f: Function, ctx: &mut CallContext) -> CallResult {
    let c = inst.c;
    let state = inst.state();
    let plain = |status| CallResult { status, wrote: None };
    let wrote = |status, w: bool| CallResult {
        status,
        wrote: Some(w),
    };
    // A state the call created is freed (checking the call did create one).
    let created = |status, mut slot: FmuState| {
        let w = !slot.is_null();
        if w {
            assert_eq!(inst.free_state(&mut slot), Status::Ok);
        }
        wrote(status, w)
    };
    unsafe {
        match f {
            Function::SetDebugLogging => plain(api::set_debug_logging::<M>(c, TRUE, 0, null())),
            Function::SetupExperiment => plain(api::setup_experiment::<M>(c, FALSE, 0.0, 0.0, FALSE, 0.0)),
            Function::EnterInitializationMode => plain(api::enter_initialization_mode::<M>(c)),
            Function::ExitInitializationMode => plain(api::exit_initialization_mode::<M>(c)),
            Function::Terminate => plain(api::terminate::<M>(c)),
            Function::Reset => plain(api::reset::<M>(c)),
            Function::GetReal => {
                let (s, v) = inst.get_real(&[M::real_outputs()[0].vr]);
                wrote(s, !v[0].is_nan())
            }
            Function::GetInteger => {
                let (s, v) = inst.get_integer(&[integer_var::<M>().vr]);
                wrote(s, v[0] != i32::MIN)
            }
            Function::GetBoolean => {
                let (s, v) = inst.get_boolean(&[boolean_var::<M>().vr]);
                wrote(s, v[0] != -7)
            }
            // No model has a String variable: the valid call is the empty one.
            Function::GetString => plain(api::get_string::<M>(c, null(), 0, null_mut())),
            Function::SetReal => plain(inst.set(&M::real_input())),
            // Where no variable of the type may be set in this state, the valid call is the
            // empty one (the call sequence is checked all the same).
            Function::SetInteger => plain(match settable_integers::<M>(state).first() {
                Some(s) => inst.set(s),
                None => api::set_integer::<M>(c, null(), 0, null()),
            }),
            Function::SetBoolean => plain(match M::boolean_input() {
                Some(s) => inst.set(&s),
                None => api::set_boolean::<M>(c, null(), 0, null()),
            }),
            Function::SetString => plain(api::set_string::<M>(c, null(), 0, null())),
            Function::GetFmuState => {
                let mut slot = null_mut();
                let s = api::get_fmu_state::<M>(c, &mut slot);
                created(s, slot)
            }
            Function::SetFmuState => plain(api::set_fmu_state::<M>(c, ctx.saved)),
            Function::FreeFmuState => {
                let before = ctx.saved;
                let s = api::free_fmu_state::<M>(c, &mut ctx.saved);
                assert!(ctx.saved.is_null() || ctx.saved == before);
                wrote(s, ctx.saved.is_null())
            }
            Function::SerializedFmuStateSize => {
                let (s, size) = inst.state_size(ctx.saved);
                if s == Status::Ok {
                    assert_eq!(size, ctx.bytes.len());
                }
                wrote(s, size != usize::MAX)
            }
            Function::SerializeFmuState => {
                let mut buf = vec![0xAAu8; ctx.bytes.len()];
                let s = api::serialize_fmu_state::<M>(c, ctx.saved, buf.as_mut_ptr().cast(), buf.len());
                if s == Status::Ok {
                    assert_eq!(buf, ctx.bytes);
                }
                wrote(s, buf.iter().any(|&b| b != 0xAA))
            }
            Function::DeSerializeFmuState => {
                let mut slot = null_mut();
                let s = inst.deserialize(&ctx.bytes, &mut slot);
                created(s, slot)
            }
            Function::GetDirectionalDerivative => plain(api::get_directional_derivative::<M>(c)),
            Function::SetRealInputDerivatives => plain(api::set_real_input_derivatives::<M>(c)),
            Function::GetRealOutputDerivatives => plain(api::get_real_output_derivatives::<M>(c)),
            Function::DoStep => plain(api::do_step::<M>(c, ctx.time, M::H, TRUE)),
            Function::CancelStep => plain(api::cancel_step::<M>(c)),
            Function::GetStatus => {
                let mut v = Status::Pending;
                let s = api::get_status::<M>(c, DO_STEP_STATUS, &mut v);
                wrote(s, v != Status::Pending)
            }
            Function::GetRealStatus => {
                let (s, v) = inst.real_status(LAST_SUCCESSFUL_TIME);
                wrote(s, !v.is_nan())
            }
            Function::GetIntegerStatus => {
                let mut v = i32::MIN;
                let s = api::get_integer_status::<M>(c, DO_STEP_STATUS, &mut v);
                wrote(s, v != i32::MIN)
            }
            Function::GetBooleanStatus => {
                let (s, v) = inst.boolean_status(TERMINATED);
                wrote(s, v != -7)
            }
            Function::GetStringStatus => {
                let marker = c"untouched".as_ptr();
                let mut v = marker;
                let s = api::get_string_status::<M>(c, PENDING_STATUS, &mut v);
                wrote(s, v != marker)
            }
            Function::FreeInstance => unreachable!("not called through call_valid"),
        }
    }
}

/// Whether a valid call of `f`, where allowed, succeeds. The others are optional features the
/// FMU declares it does not offer (or status kinds that only exist for asynchronous steps):
/// they return fmi2Error with a reason.
pub fn succeeds_when_allowed(f: Function) -> bool {
    !matches!(
        f,
        Function::GetDirectionalDerivative
            | Function::SetRealInputDerivatives
            | Function::GetRealOutputDerivatives
            | Function::CancelStep
            | Function::GetStatus
            | Function::GetIntegerStatus
            | Function::GetStringStatus
    )
}

/// A context for `call_valid`: an FMU state saved right after instantiation.
pub fn context<M: Subject>(inst: &Inst<M>) -> CallContext {
    assert_eq!(inst.state(), State::Instantiated);
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    let bytes = inst.serialize(saved);
    CallContext {
        saved,
        bytes,
        time: 0.0,
    }
}

/// Frees the context's state where the instance still allows it.
pub fn release<M: Subject>(inst: &Inst<M>, ctx: &mut CallContext) {
    if !ctx.saved.is_null() && inst.state() != State::Fatal {
        assert_eq!(inst.free_state(&mut ctx.saved), Status::Ok);
    }
}
