//! Random sequences of FMI calls with random arguments on real instances: see
//! `CallSequence` in src/fmi2/call_sequence.rs for the driver and src/fmi2/ops/ for the calls.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_arm_fuzz::targets::fmi2_call_sequence(data));
