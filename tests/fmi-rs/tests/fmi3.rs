//! The packaged FMI 3.0 pair through the `fmi` crate's FMI 3.0 import: its variables as this
//! master reads them, and its closed loop against the FMI 2.0 pair's, bit for bit.
//!
//! The FMUs come from `facts::fmu_dir(&facts::FMI3)` and `facts::fmu_dir(&facts::FMI2)`. A missing FMU fails the
//! tests (never skips them).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi_rs_master::{
    fmu_path, run_closed_loop, Error, Kind, Record, Recording, Version, CONTROLLER, LAW, PLANT, V2, V3,
};

fn load<V: Version>(dir: &std::path::Path, model: &'static str) -> V::Import {
    if let Err(e) = fmu_path(dir, model) {
        panic!("{e}");
    }
    V::import(dir, model).unwrap_or_else(|e| panic!("{} {model}: {e}", V::NAME))
}

#[test]
fn the_wiring_variables_have_their_types_by_name() {
    let dir = facts::fmu_dir(&facts::FMI3);
    let plant = load::<V3>(&dir, PLANT);
    let ctrl = load::<V3>(&dir, CONTROLLER);
    for j in 1..=4 {
        for name in [format!("theta[{j}]"), format!("omega[{j}]"), format!("u[{j}]")] {
            V3::vr(&plant, PLANT, &name, Kind::Real).unwrap_or_else(|e| panic!("{e}"));
            V3::vr(&ctrl, CONTROLLER, &name, Kind::Real).unwrap_or_else(|e| panic!("{e}"));
        }
    }
    for (imp, model) in [(&plant, PLANT), (&ctrl, CONTROLLER)] {
        V3::vr(imp, model, "grasp", Kind::Boolean).unwrap_or_else(|e| panic!("{e}"));
        // `time`, the independent variable, has value reference 0 (FMI 3.0.2, 2.4.7.4).
        assert_eq!(V3::vr(imp, model, "time", Kind::Real).unwrap(), 0);
    }
    // The law: an Enumeration, which the crate's own reader skips, found beside it.
    let law = V3::vr(&ctrl, CONTROLLER, LAW, Kind::Enumeration).unwrap_or_else(|e| panic!("{e}"));
    assert_ne!(law, 0);
    assert!(matches!(
        V3::vr(&ctrl, CONTROLLER, LAW, Kind::Real),
        Err(Error::WrongType { .. })
    ));
    assert!(matches!(
        V3::vr(&ctrl, CONTROLLER, "grasp", Kind::Real),
        Err(Error::WrongType { .. })
    ));
    assert!(matches!(
        V3::vr(&ctrl, CONTROLLER, "no such variable", Kind::Real),
        Err(Error::UnknownVariable { .. })
    ));
}

/// Item names and values of FMI 3.0's `EnumerationType` are those of FMI 2.0's `SimpleType`.
#[test]
fn the_law_items_are_the_fmi2_items() {
    let v3 = V3::items(
        &load::<V3>(&facts::fmu_dir(&facts::FMI3), CONTROLLER),
        CONTROLLER,
        LAW,
    )
    .unwrap();
    let v2 = V2::items(
        &load::<V2>(&facts::fmu_dir(&facts::FMI2), CONTROLLER),
        CONTROLLER,
        LAW,
    )
    .unwrap();
    assert_eq!(v3, v2);
    let names: Vec<&str> = v3.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["PID", "SMC", "SMC_sign"]);
}

fn every_output<V: Version>(dir: &std::path::Path, law: &str) -> Recording {
    for model in [PLANT, CONTROLLER] {
        if let Err(e) = fmu_path(dir, model) {
            panic!("{e}");
        }
    }
    run_closed_loop::<V>(dir, law, 1.0, 0.5, facts::PAPER_STEP, Record::RealOutputs)
        .unwrap_or_else(|e| panic!("{} {law}: {e}", V::NAME))
}

/// 0.5 s of each law, every Float64 output of both FMUs at every point, as bits.
#[test]
fn the_fmi3_pair_gives_the_fmi2_pairs_outputs_bit_for_bit() {
    for law in ["PID", "SMC", "SMC_sign"] {
        let v3 = every_output::<V3>(&facts::fmu_dir(&facts::FMI3), law);
        let v2 = every_output::<V2>(&facts::fmu_dir(&facts::FMI2), law);
        assert_eq!(v3.names, v2.names, "{law}");
        assert!(v3.names.len() > 20, "{law}: only {:?}", v3.names);
        assert_eq!(v3.time, v2.time, "{law}");
        for (k, (a, b)) in v3.values.iter().zip(&v2.values).enumerate() {
            for ((name, x), y) in v3.names.iter().zip(a).zip(b) {
                assert_eq!(x.to_bits(), y.to_bits(), "{law}: {name} at step {k}: {x} vs {y}");
            }
        }
    }
}
