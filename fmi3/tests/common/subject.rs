//! [`Subject`]: what the shared suites need to know of a model, the states ([`Column`]) of the
//! call-sequence matrix, and [`drive`], which takes a fresh instance into one of them.

use fmi3::state::State;
use fmi3::testing::{vr, Inst, Recorded};
use fmu_controller::Controller;
use fmu_core::{Model, Status};
use fmu_plant::Plant;

use super::toy::{Toy3, PANIC_FORCE};

/// The states an instance reaches, as the matrix's columns: FMI 3.0's states, with Terminated
/// told apart by how it was entered (fmi3Terminate, or a call that returned fmi3Error: 2.3.1),
/// and the end of an instance after fmi3Fatal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    TerminatedAfterError,
    Fatal,
}

impl Column {
    pub const ALL: [Column; 6] = [
        Column::Instantiated,
        Column::InitializationMode,
        Column::StepMode,
        Column::Terminated,
        Column::TerminatedAfterError,
        Column::Fatal,
    ];

    /// The layer's state in this column.
    pub fn state(self) -> State {
        match self {
            Column::Instantiated => State::Instantiated,
            Column::InitializationMode => State::InitializationMode,
            Column::StepMode => State::StepMode,
            Column::Terminated | Column::TerminatedAfterError => State::Terminated,
            Column::Fatal => State::Fatal,
        }
    }
}

/// The columns the real models reach: no model path fails a step with an error or panics.
pub const REAL_REACHABLE: [Column; 4] = [
    Column::Instantiated,
    Column::InitializationMode,
    Column::StepMode,
    Column::Terminated,
];

/// A model the shared suites run against.
pub trait Subject: Model {
    const LABEL: &'static str;
    /// The communication step of the drivers, s.
    const H: f64;
    /// Another FMU: its instances and states must be refused.
    type Foreign: Subject;
    fn reachable() -> &'static [Column];
    /// A Float64 input and a value for it.
    fn real_input() -> (&'static str, f64);
    /// A Float64 output.
    fn real_output() -> &'static str;
    /// A Boolean variable to read, and a Boolean input with a value if there is one.
    fn boolean() -> &'static str;
    fn boolean_input() -> Option<(&'static str, bool)>;
    /// A fixed Int32 parameter and a valid value.
    fn int32() -> Option<(&'static str, i32)>;
    /// A tunable Enumeration parameter and an item other than its start value.
    fn enumeration() -> Option<(&'static str, i64)>;
    /// A fixed Float64 parameter, a value its range rule refuses, and the rule's text.
    fn ranged() -> Option<(&'static str, f64, &'static str)> {
        None
    }
    /// Makes the step from `t` end in `target` (TerminatedAfterError or Fatal).
    fn break_step(_inst: &Inst<Self>, _t: f64, target: Column) {
        unreachable!("{} does not reach {target:?}", Self::LABEL)
    }
}

impl Subject for Plant {
    fn ranged() -> Option<(&'static str, f64, &'static str)> {
        Some(("I[1]", -1.0, "must be > 0"))
    }
    const LABEL: &'static str = "DualArmPlant";
    const H: f64 = 1e-3;
    type Foreign = Controller;
    fn reachable() -> &'static [Column] {
        &REAL_REACHABLE
    }
    fn real_input() -> (&'static str, f64) {
        ("u[1]", 2.0)
    }
    fn real_output() -> &'static str {
        "theta[1]"
    }
    fn boolean() -> &'static str {
        "grasp"
    }
    fn boolean_input() -> Option<(&'static str, bool)> {
        Some(("grasp", false))
    }
    fn int32() -> Option<(&'static str, i32)> {
        Some(("noise.seed", 7))
    }
    fn enumeration() -> Option<(&'static str, i64)> {
        None
    }
}

impl Subject for Controller {
    fn ranged() -> Option<(&'static str, f64, &'static str)> {
        Some(("I[1]", -1.0, "must be > 0"))
    }
    const LABEL: &'static str = "DualArmController";
    const H: f64 = 1e-3;
    type Foreign = Plant;
    fn reachable() -> &'static [Column] {
        &REAL_REACHABLE
    }
    fn real_input() -> (&'static str, f64) {
        ("theta[1]", 0.01)
    }
    fn real_output() -> &'static str {
        "u[1]"
    }
    fn boolean() -> &'static str {
        "grasp"
    }
    fn boolean_input() -> Option<(&'static str, bool)> {
        None
    }
    fn int32() -> Option<(&'static str, i32)> {
        None
    }
    fn enumeration() -> Option<(&'static str, i64)> {
        Some(("law", 3))
    }
}

impl Subject for Toy3 {
    const LABEL: &'static str = "Toy3";
    const H: f64 = 0.1;
    type Foreign = Plant;
    fn reachable() -> &'static [Column] {
        &Column::ALL
    }
    fn real_input() -> (&'static str, f64) {
        ("F[1]", 2.0)
    }
    fn real_output() -> &'static str {
        "x"
    }
    fn boolean() -> &'static str {
        "fail"
    }
    fn boolean_input() -> Option<(&'static str, bool)> {
        Some(("fail", false))
    }
    fn int32() -> Option<(&'static str, i32)> {
        None
    }
    fn enumeration() -> Option<(&'static str, i64)> {
        None
    }
    /// The `fail` input (fmi3Error), or the force at which the toy panics (fmi3Fatal).
    fn break_step(inst: &Inst<Self>, t: f64, target: Column) {
        let ok = |s: Status| assert_eq!(s, Status::Ok, "{:?}", inst.records());
        let expected = match target {
            Column::TerminatedAfterError => {
                ok(inst.set_bool(&[vr::<Self>("fail")], &[true]));
                Status::Error
            }
            Column::Fatal => {
                ok(inst.set_f64(&[vr::<Self>("F[1]")], &[PANIC_FORCE]));
                Status::Fatal
            }
            other => unreachable!("no step ends in {other:?}"),
        };
        assert_eq!(inst.step(t, Self::H), expected, "{:?}", inst.records());
    }
}

/// Drives a fresh instance into `target` through the API: Initialization Mode entered at 0,
/// an input set and two steps, then what `target` needs. Returns the FMU's time.
pub fn drive<S: Subject>(inst: &Inst<S>, target: Column) -> f64 {
    assert_eq!(inst.state(), State::Instantiated);
    assert!(
        S::reachable().contains(&target),
        "{} does not reach {target:?}",
        S::LABEL
    );
    let ok = |s: Status| assert_eq!(s, Status::Ok, "driving to {target:?}: {:?}", inst.records());
    let h = S::H;
    let mut time = 0.0;
    if target != Column::Instantiated {
        ok(inst.enter(0.0, None));
    }
    if !matches!(target, Column::Instantiated | Column::InitializationMode) {
        ok(inst.exit());
        let (name, value) = S::real_input();
        ok(inst.set_f64(&[vr::<S>(name)], &[value]));
        ok(inst.step(0.0, h));
        ok(inst.step(h, h));
        time = h + h;
    }
    match target {
        Column::Terminated => ok(inst.terminate()),
        Column::TerminatedAfterError | Column::Fatal => S::break_step(inst, time, target),
        _ => {}
    }
    assert_eq!(inst.state(), target.state(), "{:?}", inst.records());
    time
}

/// One `#[test]` per subject for each generic test `fn name<S: Subject>()`.
macro_rules! for_each_subject {
    ($($test:ident),+ $(,)?) => {$(
        mod $test {
            #[test]
            fn toy() {
                super::$test::<$crate::common::Toy3>()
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
#[allow(unused_imports)]
pub(crate) use for_each_subject;
