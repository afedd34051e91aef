//! The two real FMUs, the plant and the controller, as subjects of the shared suites.

use fmi2::state::State;
use fmi2::testing::{boolean, integer, real, var, Inst, Recorded, Setting, Value, Var};
use fmi2::Status;
use fmu_controller::Controller;
use fmu_plant::Plant;

use super::{Enumeration, Ranged, Subject};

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
