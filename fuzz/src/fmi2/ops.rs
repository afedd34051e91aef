//! The call-sequence operations, one file per group of FMI functions.
//!
//! Each operation reads its arguments from the input, makes its call and checks what is
//! particular to it (a time after a step, values read back as set); it hands back a [`Checked`]
//! for the driver's checks of every call.

mod co_simulation;
mod fmu_state;
mod life_cycle;
mod values;

use fmi2::ffi::Component;
use fmi2::state::{Function, State};
use fmi2::Status;

pub use co_simulation::{Step, StepTime};
pub use fmu_state::{BufferSize, Serialization, StateOut};
pub use life_cycle::{Callbacks, Guid, Instantiation, Name, Setup};
pub(crate) use values::vrs;

/// The instance a call is made on (NULL or live) and its state and core before the call.
pub(crate) struct On {
    pub(crate) c: Component,
    pub(crate) before: Option<(State, Vec<u8>)>,
}

impl On {
    pub(crate) fn live(&self) -> bool {
        !self.c.is_null()
    }

    /// The state before the call; Fatal, where every function is refused, for NULL.
    pub(crate) fn state_before(&self) -> State {
        self.before.as_ref().map_or(State::Fatal, |b| b.0)
    }

    /// What fmi2GetDirectionalDerivative may do: in Initialization Mode it first computes the
    /// initial model, as the getters there do, and keeps it if the call succeeds; elsewhere it
    /// changes nothing.
    pub(crate) fn derivative_effect(&self) -> Effect {
        if self.state_before() == State::InitializationMode {
            Effect::OnSuccess
        } else {
            Effect::None
        }
    }
}

/// What a call may do to its instance's core.
#[derive(PartialEq)]
pub(crate) enum Effect {
    /// Never changes the core.
    None,
    /// Changes it only on success.
    OnSuccess,
    /// May change it even when it fails (a step that fails, an initialization that fails).
    Any,
}

/// What an operation called and what it returned, for the driver's checks.
pub(crate) struct Checked {
    pub(crate) function: Function,
    pub(crate) status: Status,
    pub(crate) effect: Effect,
}

impl Checked {
    pub(crate) fn new(function: Function, status: Status, effect: Effect) -> Self {
        Checked {
            function,
            status,
            effect,
        }
    }
}
