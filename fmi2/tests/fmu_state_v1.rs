//! An FMU state of the plant serialized by the FMI 2.0 FMU of an earlier build (format version 1,
//! tag "FMI2STATE"): still deserialized, and the run continued from it is bit for bit that of a
//! run from the start.
//!
//! `data/plant_state_v1.bin` was written by that build: the plant initialized at t = 0 with
//! `u[1]` = 2, then 50 steps of 1 ms, serialized. Its GUID is that build's; the plant's
//! interface has grown since (Model Exchange: its `der(...)` variables), which changed the GUID
//! but neither the instance core nor the format, so the test gives the state this build's GUID
//! (and a new checksum) before loading it.

// Test code: a failed unwrap or expect is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::ptr::null_mut;

use fmi2::testing::{vr, Inst, Recorded};
use fmi2::Status;
use fmu_core::testing::white_box::encoded;
use fmu_plant::Plant;

const STATE_V1: &[u8] = include_bytes!("data/plant_state_v1.bin");
const H: f64 = 1e-3;

/// The run the state was saved from, `steps` steps long.
fn run(steps: usize) -> (Inst<Plant>, f64) {
    let inst = Inst::<Plant>::new();
    inst.init(0.0, None);
    assert_eq!(inst.set_real(&[vr::<Plant>("u[1]")], &[2.0]), Status::Ok);
    let mut t = 0.0;
    for _ in 0..steps {
        assert_eq!(inst.step(t, H), Status::Ok);
        t += H;
    }
    (inst, t)
}

/// `state` (magic, version, GUID, payload, checksum) with the GUID `guid` and its checksum anew.
fn with_guid(state: &[u8], guid: &[u8]) -> Vec<u8> {
    let old_len = u32::from_le_bytes(state[14..18].try_into().unwrap()) as usize;
    let mut out = state[..14].to_vec();
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid);
    out.extend_from_slice(&state[18 + old_len..state.len() - 4]);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

#[test]
fn a_version_1_state_loads_and_continues_identically() {
    assert_eq!(&STATE_V1[..10], b"FMI2STATE\0");
    assert_eq!(STATE_V1[10..14], 1u32.to_le_bytes());
    let state = with_guid(STATE_V1, fmi2::testing::guid::<Plant>().as_bytes());
    let (reference, t) = run(50);
    let (restored, _) = run(0);
    let mut s = null_mut();
    assert_eq!(
        restored.deserialize(&state, &mut s),
        Status::Ok,
        "{:?}",
        restored.records()
    );
    assert_eq!(restored.set_state(s), Status::Ok);
    assert_eq!(restored.free_state(&mut s), Status::Ok);
    // SAFETY: both handles own live components, and no call runs meanwhile.
    let same = || unsafe { encoded::<Plant>(reference.c()) == encoded::<Plant>(restored.c()) };
    assert!(same(), "the restored core differs from the run it was saved from");
    let mut t = t;
    for _ in 0..20 {
        assert_eq!(reference.step(t, H), Status::Ok);
        assert_eq!(restored.step(t, H), Status::Ok);
        t += H;
        assert!(same(), "the runs part at t = {t}");
    }
    // Written anew, the state carries the current tag and version.
    let bytes = restored.snapshot();
    assert_eq!(&bytes[..10], fmu_core::snapshot::MAGIC);
    assert_eq!(bytes[10..14], fmu_core::snapshot::FORMAT_VERSION.to_le_bytes());
}
