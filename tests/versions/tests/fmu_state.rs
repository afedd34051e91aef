//! FMU states do not cross versions: a state of a model's FMI 2.0 FMU, serialized or live (both
//! libraries loaded in one process), is refused by its FMI 3.0 FMU and the other way round, each
//! refusal logged and leaving the instance as it was.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::ptr::null_mut;

use fmu_core::testing::Recorded;
use fmu_core::{Model, Status};
use versions_agree::for_both_models;

for_both_models!(a_state_of_the_other_version_is_refused);

/// An FMI 3.0 instance in Step Mode, a few steps in.
fn running3<M: Model>() -> fmi3::testing::Inst<M> {
    let inst = fmi3::testing::Inst::<M>::new();
    inst.init(0.0, None);
    for k in 0..3 {
        assert_eq!(
            inst.step(k as f64 * 1e-4, 1e-4),
            Status::Ok,
            "{:?}",
            inst.records()
        );
    }
    inst
}

/// The FMI 2.0 GUID is not the FMI 3.0 instantiationToken, and a state carries which one made
/// it: fmi3DeserializeFMUState refuses the FMI 2.0 bytes, fmi2DeserializeFMUState the FMI 3.0
/// ones, and a live FMI 2.0 state handle is refused by fmi3SetFMUState and fmi3FreeFMUState and
/// stays the FMI 2.0 FMU's to use.
fn a_state_of_the_other_version_is_refused<M: Model>() {
    let fmi2 = fmi2::testing::Inst::<M>::new();
    let bytes2 = fmi2.snapshot();
    let inst = running3::<M>();
    let before = inst.fingerprint();
    inst.take();
    let mut s = null_mut();
    assert_eq!(inst.deserialize(&bytes2, &mut s), Status::Error);
    assert!(s.is_null());
    let errors = inst.errors();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].starts_with("fmi3DeserializeFMUState: "), "{errors:?}");
    assert!(inst.fingerprint() == before);

    let bytes3 = inst.snapshot();
    let before2 = fmi2.fingerprint();
    fmi2.take();
    let mut s2 = null_mut();
    assert_eq!(fmi2.deserialize(&bytes3, &mut s2), Status::Error);
    assert!(s2.is_null());
    let errors = fmi2.errors();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].starts_with("fmi2DeSerializeFMUstate: "), "{errors:?}");
    assert!(fmi2.fingerprint() == before2);

    let mut live2 = null_mut();
    assert_eq!(fmi2.get_state(&mut live2), Status::Ok);
    inst.take();
    assert_eq!(inst.set_state(live2), Status::Error);
    assert_eq!(inst.free_state(&mut live2), Status::Error);
    let errors = inst.errors();
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(errors[0].contains("another FMU of this model"), "{errors:?}");
    assert!(inst.fingerprint() == before);
    assert_eq!(fmi2.set_state(live2), Status::Ok);
    assert_eq!(fmi2.free_state(&mut live2), Status::Ok);
}
