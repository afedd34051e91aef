//! Random sequences of FMI calls with random arguments on Model Exchange instances: see
//! src/fmi2/me_call_sequence.rs for the driver, which is `CallSequence` with the ten Model
//! Exchange functions among its operations.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_arm_fuzz::targets::fmi2_me_call_sequence(data));
