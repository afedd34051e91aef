//! The toy model types, each an FMU of its own, and how a toy step fails on purpose.

use std::ffi::CString;

use fmi2::state::State;
use fmi2::testing::{guid, Inst};
use fmu_core::{Log, Model, ModelInfo, ParameterError, Status, StepFailure, VariableTable};
use serde::{Deserialize, Serialize};

use super::*;

macro_rules! toy_model {
    ($name:ident, $id:literal, $m_start:expr, $foreign:ty) => {
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct $name(pub ToyState);

        /// Co-Simulation only.
        impl fmu_core::ModelExchange for $name {}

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
