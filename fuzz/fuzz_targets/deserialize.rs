//! Bytes into fmi2DeSerializeFMUstate: see `deserialize` in src/lib.rs.
#![no_main]

use dual_arm_fuzz::deserialize;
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
        0 => deserialize(&PLANT, data),
        _ => deserialize(&CONTROLLER, data),
    }
});
