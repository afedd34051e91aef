//! Random sequences of FMI calls with random arguments on real instances: see
//! `CallSequence` in src/lib.rs for the calls and the promises checked after each.
#![no_main]

use dual_arm_fuzz::CallSequence;
use fmi2::Fmu;
use libfuzzer_sys::fuzz_target;

static PLANT: Fmu<fmu_plant::Plant> = Fmu::new();
static CONTROLLER: Fmu<fmu_controller::Controller> = Fmu::new();

fuzz_target!(|data: &[u8]| {
    // The first byte picks the model: one line per model.
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => CallSequence::run(&PLANT, data),
        _ => CallSequence::run(&CONTROLLER, data),
    }
});
