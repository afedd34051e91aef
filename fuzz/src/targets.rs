//! The targets' entry points, as `fuzz_targets/` calls them: the first byte picks the model.
//!
//! One line per model; each model's library is `fmi2::testing::fmu`, one per process.

use fmu_controller::Controller;
use fmu_plant::Plant;

use crate::CallSequence;

/// The `fmi2_call_sequence` target.
pub fn fmi2_call_sequence(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => CallSequence::<Plant>::run(data),
        _ => CallSequence::<Controller>::run(data),
    }
}

/// The `fmi2_me_call_sequence` target: the call-sequence driver on Model Exchange instances.
pub fn fmi2_me_call_sequence(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => CallSequence::<Plant>::run_model_exchange(data),
        _ => CallSequence::<Controller>::run_model_exchange(data),
    }
}

/// The `fmi2_deserialize` target.
pub fn fmi2_deserialize(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => crate::fmi2::deserialize::deserialize::<Plant>(data),
        _ => crate::fmi2::deserialize::deserialize::<Controller>(data),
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

/// The `fmi3_me_call_sequence` target: the FMI 3.0 call-sequence driver on Model Exchange
/// instances.
pub fn fmi3_me_call_sequence(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => crate::Fmi3Sequence::<Plant>::run_model_exchange::<Controller>(data),
        _ => crate::Fmi3Sequence::<Controller>::run_model_exchange::<Plant>(data),
    }
}

/// The `fmi3_deserialize` target.
pub fn fmi3_deserialize(data: &[u8]) {
    let Some((&model, data)) = data.split_first() else {
        return;
    };
    match model % 2 {
        0 => crate::fmi3::deserialize::deserialize::<Plant>(data),
        _ => crate::fmi3::deserialize::deserialize::<Controller>(data),
    }
}

/// A target's entry point.
pub type Target = fn(&[u8]);

/// Every target by name, as `fuzz_targets/` and `regressions/` name them.
pub const ALL: [(&str, Target); 6] = [
    ("fmi2_call_sequence", fmi2_call_sequence),
    ("fmi2_me_call_sequence", fmi2_me_call_sequence),
    ("fmi2_deserialize", fmi2_deserialize),
    ("fmi3_call_sequence", fmi3_call_sequence),
    ("fmi3_me_call_sequence", fmi3_me_call_sequence),
    ("fmi3_deserialize", fmi3_deserialize),
];

#[cfg(test)]
mod tests {
    /// The inputs in `regressions/<target>/`, which `run.sh` runs before fuzzing, run here too,
    /// for every target (strictly: a model panic on a crafted state fails, as in `run.sh`).
    #[test]
    #[cfg_attr(
        debug_assertions,
        ignore = "a plant step of a million internal steps, a minute in a debug build: cargo test --release"
    )]
    fn regression_inputs_pass() {
        for (target, run) in super::ALL {
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("regressions")
                .join(target);
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            for entry in entries {
                let path = entry.expect("a directory entry").path();
                run(&std::fs::read(&path).expect("a regression input"));
            }
        }
    }
}
