//! The targets' entry points, as `fuzz_targets/` calls them: the first byte picks the model.
//!
//! One line per model.

use fmi2::Fmu;

use crate::CallSequence;

static PLANT: Fmu<fmu_plant::Plant> = Fmu::new();
static CONTROLLER: Fmu<fmu_controller::Controller> = Fmu::new();

/// The `call_sequence` target.
pub fn call_sequence(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => CallSequence::run(&PLANT, data),
        _ => CallSequence::run(&CONTROLLER, data),
    }
}

/// The `deserialize` target.
pub fn deserialize(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => crate::deserialize::deserialize(&PLANT, data),
        _ => crate::deserialize::deserialize(&CONTROLLER, data),
    }
}
