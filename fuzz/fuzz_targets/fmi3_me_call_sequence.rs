//! Random sequences of FMI 3.0 calls with random arguments on Model Exchange instances: see
//! src/fmi3/me_call_sequence.rs for the driver, which is `Fmi3Sequence` with the Model Exchange
//! functions among its operations (src/fmi3/me_calls.rs).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_arm_fuzz::targets::fmi3_me_call_sequence(data));
