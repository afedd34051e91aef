//! Driving a fresh instance into each state it can reach.

use fmi2::state::State;
use fmi2::testing::{Inst, Recorded};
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
