//! A model's FMI 2.0 GUID is not its FMI 3.0 instantiationToken: fmi3InstantiateCoSimulation
//! given the GUID returns NULL and logs why, and fmi2Instantiate given the token does the same.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::ffi::CString;

use fmu_core::testing::Recorded;
use fmu_core::{Model, Status};
use versions_agree::for_both_models;

for_both_models!(the_other_versions_identity_is_refused);

fn the_other_versions_identity_is_refused<M: Model>() {
    let guid = fmi2::testing::guid::<M>();
    let token = fmi3::testing::token::<M>();
    assert_ne!(guid, token);

    let host = fmi3::testing::HostLog::new(fmi3::testing::INSTANCE_NAME);
    let name = CString::new(fmi3::testing::INSTANCE_NAME).unwrap();
    let a = fmi3::testing::Instantiation::valid(&name, &guid, host.env(), fmi3::testing::logger());
    let c = unsafe { fmi3::testing::instantiate_raw::<M>(&a) };
    assert!(c.is_null(), "the FMI 2.0 GUID instantiated the FMI 3.0 FMU");
    let records = host.take();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].status, Status::Error);
    assert!(
        records[0].message.starts_with("fmi3InstantiateCoSimulation: ")
            && records[0].message.contains("wrong instantiationToken"),
        "{records:?}"
    );

    let host2 = fmi2::testing::HostLog::new();
    let callbacks = host2.callbacks();
    // SAFETY: the strings are NUL-terminated; the host log outlives the (refused) instance.
    let c2 = unsafe {
        fmi2::testing::instantiate_raw::<M>(
            name.as_ptr(),
            fmi2::ffi::CO_SIMULATION,
            token.as_ptr(),
            std::ptr::null(),
            &callbacks,
            true,
        )
    };
    assert!(c2.is_null(), "the FMI 3.0 token instantiated the FMI 2.0 FMU");
    let records = host2.take();
    assert!(
        records.iter().any(|r| r.status == Status::Error
            && r.message.starts_with("fmi2Instantiate: ")
            && r.message.contains("wrong GUID")),
        "{records:?}"
    );
}
