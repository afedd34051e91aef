//! Bytes into fmi2DeSerializeFMUstate: see `deserialize` in src/fmi2/deserialize.rs.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_arm_fuzz::targets::fmi2_deserialize(data));
