//! The Model Exchange states of the call-sequence matrix ([`MeColumn`]) and [`drive_me`], which
//! takes a fresh Model Exchange instance into one of them.

use fmi3::api;
use fmi3::ffi::Boolean;
use fmi3::state::State;
use fmi3::testing::{Inst, Recorded};
use fmu_core::{Model, Status};

/// The states a Model Exchange instance of the real models reaches, and the end after
/// fmi3Fatal (which they do not reach).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeColumn {
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Fatal,
}

impl MeColumn {
    pub const ALL: [MeColumn; 6] = [
        MeColumn::Instantiated,
        MeColumn::InitializationMode,
        MeColumn::EventMode,
        MeColumn::ContinuousTimeMode,
        MeColumn::Terminated,
        MeColumn::Fatal,
    ];

    /// The columns the real models reach.
    pub const REACHABLE: [MeColumn; 5] = [
        MeColumn::Instantiated,
        MeColumn::InitializationMode,
        MeColumn::EventMode,
        MeColumn::ContinuousTimeMode,
        MeColumn::Terminated,
    ];

    /// The layer's state in this column.
    pub fn state(self) -> State {
        match self {
            MeColumn::Instantiated => State::Instantiated,
            MeColumn::InitializationMode => State::InitializationMode,
            MeColumn::EventMode => State::EventMode,
            MeColumn::ContinuousTimeMode => State::ContinuousTimeMode,
            MeColumn::Terminated => State::Terminated,
            MeColumn::Fatal => State::Fatal,
        }
    }
}

/// What the event update wrote to its out-arguments: (need update, terminate, nominals changed,
/// values changed, next event time if defined).
pub type Update = (bool, bool, bool, bool, Option<f64>);

/// The event update with valid out-arguments, which hold values it never writes (7, NaN) until
/// it writes them: its status and what it wrote.
pub fn update_discrete_states<M: Model>(inst: &Inst<M>) -> (Status, Update) {
    let mut flags: [Boolean; 5] = [7; 5];
    let mut next = f64::NAN;
    let [need, terminate, nominals, values, defined] = &mut flags;
    // SAFETY: a live instance and valid out-pointers.
    let s = unsafe {
        api::update_discrete_states::<M>(
            inst.c(),
            api::DiscreteStatesOut {
                need_update: need,
                terminate,
                nominals_changed: nominals,
                values_changed: values,
                next_defined: defined,
                next_time: &mut next,
            },
        )
    };
    let [need, terminate, nominals, values, defined] = flags.map(|b| b != 0);
    (s, (need, terminate, nominals, values, defined.then_some(next)))
}

/// Drives a fresh Model Exchange instance into `target` through the API: Initialization Mode
/// entered at 0, then Event Mode with an event update, Continuous-Time Mode, Terminated from
/// Event Mode.
pub fn drive_me<M: Model>(inst: &Inst<M>, target: MeColumn) {
    assert_eq!(inst.state(), State::Instantiated);
    let ok = |s: Status| assert_eq!(s, Status::Ok, "driving to {target:?}: {:?}", inst.records());
    if target != MeColumn::Instantiated {
        ok(inst.enter(0.0, None));
    }
    if !matches!(target, MeColumn::Instantiated | MeColumn::InitializationMode) {
        ok(inst.exit());
        ok(update_discrete_states(inst).0);
    }
    match target {
        // SAFETY: a live instance.
        MeColumn::ContinuousTimeMode => ok(unsafe { api::enter_continuous_time_mode::<M>(inst.c()) }),
        MeColumn::Terminated => ok(inst.terminate()),
        MeColumn::Fatal => unreachable!("the real models do not reach {target:?}"),
        _ => {}
    }
    assert_eq!(inst.state(), target.state(), "{:?}", inst.records());
}
