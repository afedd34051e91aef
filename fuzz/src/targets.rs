//! The targets' entry points, as `fuzz_targets/` calls them: the first byte picks the model.
//!
//! One line per model; each model's library is `fmi2::testing::fmu`, one per process.

use fmu_controller::Controller;
use fmu_plant::Plant;

use crate::CallSequence;

/// The `call_sequence` target.
pub fn call_sequence(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => CallSequence::<Plant>::run(data),
        _ => CallSequence::<Controller>::run(data),
    }
}

/// The `deserialize` target.
pub fn deserialize(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => crate::deserialize::deserialize::<Plant>(data),
        _ => crate::deserialize::deserialize::<Controller>(data),
    }
}

/// The `fmi3_call_sequence` target.
pub fn fmi3_call_sequence(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => crate::Fmi3Sequence::<Plant>::run::<Controller>(data),
        _ => crate::Fmi3Sequence::<Controller>::run::<Plant>(data),
    }
}

/// The `fmi3_deserialize` target.
pub fn fmi3_deserialize(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => crate::fmi3_state::deserialize::<Plant>(data),
        _ => crate::fmi3_state::deserialize::<Controller>(data),
    }
}
