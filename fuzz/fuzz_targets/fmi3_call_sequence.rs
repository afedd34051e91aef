//! Random sequences of FMI 3.0 calls with random arguments on real instances: see
//! `Fmi3Sequence` in src/fmi3/call_sequence.rs.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_arm_fuzz::targets::fmi3_call_sequence(data));
