//! The library destructor's part (`api::unload`, what `export_fmu!` registers in `.fini_array`):
//! it frees the GUID and the variable table when no instance uses them, keeps both while one
//! does (a process exiting with live instances), and fmi2Instantiate refuses once it has run.
//! Each case has a toy model of its own that no other test uses, since unloading is for good.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ffi::CString;
use std::ptr::null;

use common::*;
use fmi2::ffi::CO_SIMULATION;
use fmu_core::{api, Model, Status};

#[test]
fn unload_frees_the_guid_and_the_variable_table_when_no_instance_is_alive() {
    let fmu = fmu::<UnloadedIdle>();
    {
        let inst = Inst::<UnloadedIdle>::new();
        inst.init(0.0, None);
        assert_eq!(inst.step(0.0, 0.01), Status::Ok);
    }
    assert!(fmu.is_loaded() && UnloadedIdle::variable_table().is_built());
    // SAFETY: no instance is alive, and this test holds no reference to the table or the GUID.
    unsafe { api::unload::<UnloadedIdle>(fmu) };
    assert!(!fmu.is_loaded(), "the GUID is freed");
    assert!(
        !UnloadedIdle::variable_table().is_built(),
        "the variable table is freed"
    );
    refused_after_unload::<UnloadedIdle>();
}

#[test]
fn unload_keeps_what_a_live_instance_uses() {
    let fmu = fmu::<UnloadedBusy>();
    let inst = Inst::<UnloadedBusy>::new();
    inst.init(0.0, None);
    // SAFETY: as at process exit with an instance alive; unload must leave its data alone.
    unsafe { api::unload::<UnloadedBusy>(fmu) };
    assert!(fmu.is_loaded() && UnloadedBusy::variable_table().is_built());
    assert_eq!(inst.step(0.0, 0.01), Status::Ok, "the live instance goes on");
    assert_eq!(inst.get_real(&[var::<UnloadedBusy>("x").vr]).0, Status::Ok);
    refused_after_unload::<UnloadedBusy>();
    drop(inst);
    assert!(
        fmu.is_loaded(),
        "still there: freeing an instance after unload frees nothing"
    );
}

/// fmi2Instantiate refuses, saying why.
fn refused_after_unload<M: Subject>() {
    let host = HostLog::new();
    let cb = host.callbacks();
    let name = CString::new(INSTANCE_NAME).unwrap();
    let guid = CString::new("any").unwrap();
    // SAFETY: valid strings; the host log outlives the call.
    let c = unsafe { instantiate_raw::<M>(name.as_ptr(), CO_SIMULATION, guid.as_ptr(), null(), &cb, true) };
    assert!(c.is_null());
    let messages: Vec<String> = host.records().into_iter().map(|r| r.message).collect();
    assert!(
        messages.iter().any(|m| m.contains("being unloaded")),
        "{messages:?}"
    );
}
