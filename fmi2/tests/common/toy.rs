//! The toy model of the layer's tests, a damped point mass m x'' = gain F - c x'.
//!
//! Its state, units and variable table; `toys.rs` makes model types of it.

use fmu_core::units::{Unit, KG, M, M_PER_S2, N};
use fmu_core::{Checks, EnumType, Field, Log, ParameterError, StepFailure, Table, Variable};
use serde::{Deserialize, Serialize};

use super::Subject;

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

    pub(super) fn validate(&self) -> Result<(), Vec<ParameterError>> {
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

pub(super) fn toy_variables<T: Toy>(m_start: f64) -> Vec<Variable<T>> {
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
