//! The life-cycle stages of an instance, which both versions share, and the [`Call`] trait: a C
//! function of either version as the shared code sees it (its name and the stages it is allowed in).
//!
//! The stages are those of FMI 2.0.4's Co-Simulation state machine (section 4.2.4) followed by
//! the two that Model Exchange adds (section 3.2.3); FMI 3.0's layer reads them as its own
//! states. They are part of the FMU-state format, so they keep their order: new stages are
//! appended.

use serde::{Deserialize, Serialize};

/// The states of an instance (the `StepInProgress` state does not occur: steps are synchronous).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// After initialization or a successful step.
    StepComplete,
    /// A step is running asynchronously (never, here).
    StepInProgress,
    /// After a step returned fmi2Discard.
    StepFailed,
    /// After fmi2CancelStep (never, here).
    StepCanceled,
    /// After fmi2Terminate.
    Terminated,
    /// After a call returned fmi2Error from a failed computation.
    Error,
    /// After a call returned fmi2Fatal: only fmi2FreeInstance is allowed.
    Fatal,
    /// Model Exchange: after initialization or fmi2EnterEventMode, where discrete states change.
    EventMode,
    /// Model Exchange: between events, where the master integrates the continuous states.
    ContinuousTimeMode,
}

impl State {
    /// Every state, in the order of the standard's tables (Co-Simulation's, then Model
    /// Exchange's own).
    pub const ALL: [State; 11] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];

    /// The state's name as the standard writes it.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
        }
    }

    /// The stage's bit in a mask of stages.
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// A C function of an FMI version's API as the guard of [`crate::api`] sees it: its name and the
/// states of the instance core in which it may be called. Each version has its table of
/// functions (its `state::Function`) over these stages.
pub trait Call: Copy {
    /// The name of the C function, for messages.
    fn name(self) -> &'static str;
    /// Whether the function may be called in `state`.
    fn allowed_in(self, state: State) -> bool;
    /// The name of the version's free-instance function, for the message of a fatal error.
    const FREE_INSTANCE: &'static str;
    /// The name of `state` in the version's state machine, for messages.
    fn state_name(self, state: State) -> &'static str {
        state.name()
    }
}
