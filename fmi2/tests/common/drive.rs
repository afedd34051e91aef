//! Driving a fresh instance into each state it can reach.

use fmi2::state::{Function, State};
use fmi2::testing::{call_model_exchange, Inst, MeArgs, Recorded};
use fmi2::Status;

use super::Subject;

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

/// An instance in StepComplete after a few steps.
pub fn running<S: Subject>() -> Inst<S> {
    let inst = Inst::<S>::new();
    drive(&inst, State::StepComplete);
    inst
}

pub fn in_initialization_mode<S: Subject>() -> Inst<S> {
    let inst = Inst::<S>::new();
    drive(&inst, State::InitializationMode);
    inst
}

/// The states a Model Exchange instance of a real FMU reaches through the API. Error and Fatal
/// need a failing call that sets them (a step that fails with fmi2Error, a panic), and no Model
/// Exchange call of the plant or the controller fails so: a refused call leaves the state.
pub const ME_REACHABLE: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::EventMode,
    State::ContinuousTimeMode,
    State::Terminated,
];

/// Drives a fresh Model Exchange instance into `target` as a master does: a fixed parameter set
/// in initialization mode; then the event update with an input set, one integrator step of
/// `M::H` in Continuous-Time Mode (time, states, completed step), and what `target` needs.
/// Returns the FMU's time.
pub fn drive_me<M: Subject>(inst: &Inst<M>, target: State) -> f64 {
    assert_eq!(inst.state(), State::Instantiated);
    assert!(
        ME_REACHABLE.contains(&target),
        "no Model Exchange state {target:?}"
    );
    let ok = |s: Status| assert_eq!(s, Status::Ok, "driving to {target:?}: {:?}", inst.records());
    let me = |f: Function, x: &[f64], t: f64| {
        // SAFETY: a live instance of the handle.
        let r = unsafe { call_model_exchange::<M>(inst.c(), f, &MeArgs::valid::<M>(f, x, t)) };
        ok(r.status);
        r.values
    };
    let mut time = 0.0;
    if target != State::Instantiated {
        ok(inst.setup(0.0, None));
        ok(inst.enter());
        ok(inst.set(&M::fixed()[0]));
    }
    if !matches!(target, State::Instantiated | State::InitializationMode) {
        ok(inst.exit());
        ok(inst.set(&M::real_input()));
        me(Function::NewDiscreteStates, &[], 0.0);
    }
    if matches!(target, State::ContinuousTimeMode | State::Terminated) {
        me(Function::EnterContinuousTimeMode, &[], 0.0);
        let x = me(Function::GetContinuousStates, &[], 0.0);
        let dx = me(Function::GetDerivatives, &[], 0.0);
        time = M::H;
        let x: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + M::H * d).collect();
        me(Function::SetTime, &[], time);
        me(Function::SetContinuousStates, &x, time);
        me(Function::CompletedIntegratorStep, &[], time);
    }
    if target == State::Terminated {
        ok(inst.terminate());
    }
    assert_eq!(inst.state(), target, "{:?}", inst.records());
    assert_eq!(inst.time().to_bits(), time.to_bits());
    time
}
