//! Bytes into fmi3DeserializeFMUState: see src/fmi3/deserialize.rs.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_arm_fuzz::targets::fmi3_deserialize(data));
