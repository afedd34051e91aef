//! Enumeration items by name: the controller's `law` through its declared type, and the errors
//! that name what is missing.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmu_host::fmi2::Library;
use fmu_host::{Error, Value};

fn controller() -> Library {
    Library::load_packaged("DualArmController").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_law_items_are_read_from_the_declared_type() {
    let lib = controller();
    let ty = lib.declared_type("law").unwrap().to_string();
    let items: Vec<(String, i32)> = lib
        .enumeration_type(&ty)
        .unwrap()
        .items
        .iter()
        .map(|i| (i.name.clone(), i.value))
        .collect();
    let names: Vec<&str> = items.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["PID", "SMC", "SMC_sign"]);
    for (name, value) in &items {
        assert_eq!(lib.variable_item("law", name).unwrap(), *value, "{name}");
        assert_eq!(lib.type_item(&ty, name).unwrap(), *value, "{name}");
    }
    // The controller starts with the SMC, as its documentation says.
    let smc = lib.variable_item("law", "SMC").unwrap();
    assert_eq!(lib.variable("law").unwrap().start, Some(Value::Integer(smc)));
}

#[test]
fn a_missing_item_type_or_variable_is_named() {
    let lib = controller();
    let usage = |r: Result<i32, Error>| match r {
        Err(Error::Usage(e)) => e,
        other => panic!("not a usage error: {other:?}"),
    };
    let e = usage(lib.variable_item("law", "LQR"));
    assert!(
        e.contains("no item \"LQR\"") && e.contains("PID, SMC, SMC_sign"),
        "{e}"
    );
    let e = usage(lib.type_item("NoSuchType", "PID"));
    assert!(e.contains("no enumeration type \"NoSuchType\""), "{e}");
    let e = usage(lib.variable_item("Kp[1]", "PID"));
    assert!(e.contains("not an Enumeration variable"), "{e}");
    let e = usage(lib.variable_item("no such variable", "PID"));
    assert!(e.contains("no variable"), "{e}");
}
