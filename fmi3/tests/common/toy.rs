//! A toy model for the FMI 3.0 tests: the one way the real models never take, a step that
//! fails with fmi3Error (requested, or stopped inside the step) or panics (fmi3Fatal).
//!
//! x' = gain F in two Euler half steps per communication step; a step stops where x² is no
//! longer finite.

use fmu_core::units::{M, N};
use fmu_core::{Field, Log, Model, ModelInfo, ParameterError, StepFailure, Table, VariableTable};
use serde::{Deserialize, Serialize};

/// The force at which the toy panics inside its step.
pub const PANIC_FORCE: f64 = 13013.0;
/// A force for which x² overflows in the second half step (gain 1, h = 0.1): the step stops
/// at t + h / 2, the model changed (fmi3Error in FMI 3.0).
pub const MID_STEP_FORCE: f64 = 2e155;
/// A force for which x² overflows in the first half step: discarded where it started.
pub const AT_START_FORCE: f64 = 1e160;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Toy3 {
    pub f: f64,
    pub fail: bool,
    pub gain: f64,
    pub x: f64,
}

/// Co-Simulation only.
impl fmu_core::ModelExchange for Toy3 {}

impl Model for Toy3 {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Toy3",
        model_identifier: "Toy3",
        description: "Integrator x' = gain F (test model of the fmi3 layer)",
        author: "fmi3 tests",
        copyright: "none",
        license: "MIT OR Apache-2.0",
        version: "1",
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.1,
        documentation: "<p>x' = gain F</p>",
    };
    fn variable_table() -> &'static VariableTable<Self> {
        static VARIABLES: VariableTable<Toy3> = VariableTable::new(variables);
        &VARIABLES
    }
    fn new() -> Self {
        Toy3 {
            f: 0.0,
            fail: false,
            gain: 0.0,
            x: 0.0,
        }
    }
    fn validate(&self) -> Result<(), Vec<ParameterError>> {
        Ok(())
    }
    fn initialize(&mut self, _start_time: f64, _log: &Log) -> Result<(), String> {
        self.x = 0.0;
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64, _log: &Log) -> Result<(), StepFailure> {
        if self.f == PANIC_FORCE {
            panic!("toy model: deliberate panic at F = {}", self.f);
        }
        if self.fail {
            return Err(StepFailure::Error {
                message: format!("toy model: failure requested at t = {t}"),
            });
        }
        for k in 0..2 {
            let x = self.x + self.gain * self.f * h / 2.0;
            if !(x * x).is_finite() {
                let reached = t + f64::from(k) * h / 2.0;
                return Err(StepFailure::Discard {
                    reached,
                    message: format!("toy model: x not finite after t = {reached}"),
                });
            }
            self.x = x;
        }
        Ok(())
    }
}

fn variables() -> Vec<fmu_core::Variable<Toy3>> {
    let mut t = Table::<Toy3>::new();
    t.real_inputs(
        "F",
        "Applied force",
        Some(&N),
        [0.0],
        Field::new(|s, _| s.f, |s, _, v| s.f = v),
    );
    t.boolean_input(
        "fail",
        "When true, the next step fails with fmi3Error",
        false,
        Field::new(|s, _| s.fail, |s, _, v| s.fail = v),
    );
    t.real_parameter(
        "gain",
        "Factor on the force",
        None,
        1.0,
        Field::new(|s, _| s.gain, |s, _, v| s.gain = v),
    )
    .tunable();
    t.real_output("x", "Position", Some(&M), |s, _| s.x);
    t.build()
}
