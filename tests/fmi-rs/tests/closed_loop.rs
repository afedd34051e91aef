//! The packaged FMUs through the `fmi` crate: their model descriptions as it reads them, and the
//! closed loop for each control law.
//!
//! The FMUs come from `fmi2/` of `$DUALARM_FMU_DIR`, else of the workspace's `target/fmu`. A missing FMU fails
//! the tests (never skips them): a green run must mean the FMUs were exercised.

// Helpers outside #[test] functions are test code too.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashSet;
use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::{
    Causality, Fmi2ModelDescription, ScalarVariableElement, SimpleTypeElement, Variability,
};
use fmi::import::peek_descr_path;
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::FmiImport;
use fmi_rs_master::{
    default_signals, enumeration_items, fmu_path, import, run_closed_loop, Error, Law, Record, Version,
    CONTROLLER, LAW, PLANT, V2, V3,
};

/// The FMI 2.0 FMUs' folder.
fn fmu_dir() -> PathBuf {
    facts::fmu_dir(&facts::FMI2)
}

/// The FMU's path; panics with the build command when it is missing.
fn locate(model: &str) -> PathBuf {
    match fmu_path(&fmu_dir(), model) {
        Ok(path) => path,
        Err(e) => panic!("{e}, or point DUALARM_FMU_DIR at the FMU root holding its fmi2/ folder"),
    }
}

fn load(model: &str) -> Fmi2Import {
    locate(model);
    match import(&fmu_dir(), model) {
        Ok(imp) => imp,
        Err(e) => panic!("fmi-rs could not import {model}: {e}"),
    }
}

/// The FMI 2.0 rules on a parsed description that the `fmi` crate does not check itself (0.8
/// has no validator: its reader only rejects unknown attributes and most unknown elements).
/// Returns one line per problem.
fn problems(md: &Fmi2ModelDescription, model: &str) -> Vec<String> {
    let mut out = Vec::new();
    if md.fmi_version != "2.0" {
        out.push(format!("fmiVersion is {:?}", md.fmi_version));
    }
    if md.model_name != model {
        out.push(format!("modelName is {:?}", md.model_name));
    }
    if md.guid.is_empty() {
        out.push("empty guid".into());
    }
    match &md.co_simulation {
        None => out.push("no <CoSimulation>".into()),
        Some(cs) => {
            if cs.model_identifier != model {
                out.push(format!("modelIdentifier is {:?}", cs.model_identifier));
            }
            if cs.can_handle_variable_communication_step_size != Some(true) {
                out.push("canHandleVariableCommunicationStepSize is not true".into());
            }
        }
    }

    let vars = &md.model_variables.variables;
    let mut names = HashSet::new();
    let mut refs = HashSet::new();
    for v in vars {
        if !names.insert(v.name.as_str()) {
            out.push(format!("{}: duplicate name", v.name));
        }
        // Value references are per base type.
        let base = match v.elem {
            ScalarVariableElement::Real(_) => 0,
            ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => 1,
            ScalarVariableElement::Boolean(_) => 2,
            ScalarVariableElement::String => 3,
        };
        if !refs.insert((base, v.value_reference)) {
            out.push(format!("{}: duplicate valueReference", v.name));
        }
        let is_real = matches!(v.elem, ScalarVariableElement::Real(_));
        let variability = v.variability.unwrap_or(Variability::Continuous);
        if !is_real && variability == Variability::Continuous {
            out.push(format!("{}: a non-Real variable is continuous", v.name));
        }
        // Enumeration and String starts are not kept by the reader, so only these are seen.
        let has_start = match &v.elem {
            ScalarVariableElement::Real(r) => Some(r.start.is_some()),
            ScalarVariableElement::Integer(i) => Some(i.start.is_some()),
            ScalarVariableElement::Boolean(b) => Some(b.start.is_some()),
            _ => None,
        };
        match v.causality {
            Causality::Input => {
                if v.initial.is_some() {
                    out.push(format!("{}: an input has an initial attribute", v.name));
                }
                if has_start == Some(false) {
                    out.push(format!("{}: an input has no start", v.name));
                }
            }
            Causality::Parameter => {
                if !matches!(variability, Variability::Fixed | Variability::Tunable) {
                    out.push(format!("{}: a parameter is neither fixed nor tunable", v.name));
                }
                if has_start == Some(false) {
                    out.push(format!("{}: a parameter has no start", v.name));
                }
            }
            _ => {}
        }
        if v.initial == Some(fmi::fmi2::schema::Initial::Calculated) && has_start == Some(true) {
            out.push(format!("{}: a calculated variable has a start", v.name));
        }
    }

    // ModelStructure: 1-based indices into ModelVariables; <Outputs> is exactly the outputs,
    // in order. (The reader cannot tell dependencies="" from a missing attribute.)
    let outputs: Vec<u32> = (1..)
        .zip(vars)
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i)
        .collect();
    let listed: Vec<u32> = md
        .model_structure
        .outputs
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    if listed != outputs {
        out.push(format!("<Outputs> lists {listed:?}, the outputs are {outputs:?}"));
    }
    let n = vars.len() as u32;
    let lists = [
        ("Outputs", &md.model_structure.outputs.unknowns),
        ("Derivatives", &md.model_structure.derivatives.unknowns),
        ("InitialUnknowns", &md.model_structure.initial_unknowns.unknowns),
    ];
    for (list, unknowns) in lists {
        for u in unknowns {
            if u.index == 0 || u.index > n {
                out.push(format!("{list}: index {} out of range", u.index));
            }
            for &d in &u.dependencies {
                if d == 0 || d > n {
                    out.push(format!("{list}: index {}: dependency {d} out of range", u.index));
                }
            }
        }
        let indices: Vec<u32> = unknowns.iter().map(|u| u.index).collect();
        if !indices.is_sorted_by(|a, b| a < b) {
            out.push(format!("{list}: indices not strictly increasing"));
        }
    }
    out
}

fn check_model_description(model: &str) {
    let path = locate(model);
    // fmi-rs's version probe, what a host runs to choose the FMI 2 or FMI 3 importer.
    let min = match peek_descr_path(&path) {
        Ok(min) => min,
        Err(e) => panic!("fmi-rs could not read {model}'s model description: {e}"),
    };
    assert_eq!(min.fmi_version, "2.0");
    let imp = load(model);
    let md = imp.model_description();
    assert_eq!(md.model_name(), model);
    let found = problems(md, model);
    assert!(
        found.is_empty(),
        "{model}: {} problem(s):\n  {}",
        found.len(),
        found.join("\n  ")
    );
    // The shared library is where the importer will look for it.
    let lib = imp.archive_path().join(
        imp.shared_lib_path(model)
            .unwrap_or_else(|e| panic!("{model}: {e}")),
    );
    assert!(lib.is_file(), "{model}: {} missing", lib.display());
}

#[test]
fn plant_model_description_reads_cleanly() {
    check_model_description(PLANT);
}

#[test]
fn controller_model_description_reads_cleanly() {
    check_model_description(CONTROLLER);
}

/// The checks above are not vacuous: a description broken in two ways gets both reported, and
/// the reader itself refuses an unknown attribute.
#[test]
fn broken_descriptions_are_caught() {
    let imp = load(CONTROLLER);
    let xml = std::fs::read_to_string(imp.archive_path().join("modelDescription.xml")).unwrap();
    let first_output = xml
        .lines()
        .find(|l| l.trim_start().starts_with("<Unknown index="))
        .map(|l| format!("{l}\n"))
        .expect("no <Unknown> in the controller's description");
    let grasp = xml
        .lines()
        .find(|l| l.contains(r#"name="grasp""#))
        .expect("no grasp variable");
    assert!(grasp.contains(r#"variability="discrete""#), "{grasp}");
    let broken = xml.replacen(&first_output, "", 1).replacen(
        grasp,
        &grasp.replace(r#"variability="discrete""#, r#"variability="continuous""#),
        1,
    );
    let md: Fmi2ModelDescription = broken.parse().expect("the broken description still parses");
    let found = problems(&md, CONTROLLER);
    assert!(
        found.iter().any(|p| p.starts_with("<Outputs> lists")),
        "{found:?}"
    );
    assert!(
        found.iter().any(|p| p.starts_with("grasp: a non-Real")),
        "{found:?}"
    );

    let unknown = xml.replacen(r#"name="grasp" "#, r#"name="grasp" bogus="1" "#, 1);
    assert!(unknown.parse::<Fmi2ModelDescription>().is_err());
}

/// The wired variables, as both masters look them up by name: type and causality.
#[test]
fn wiring_variables_have_the_right_type_and_causality() {
    let plant = load(PLANT);
    let ctrl = load(CONTROLLER);
    // (causality, is Real)
    let find = |imp: &Fmi2Import, name: &str| {
        let v = imp
            .model_description()
            .model_variable_by_name(name)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        (
            v.causality.clone(),
            matches!(v.elem, ScalarVariableElement::Real(_)),
        )
    };
    for j in 1..=4 {
        for name in [format!("theta[{j}]"), format!("omega[{j}]")] {
            assert_eq!(find(&plant, &name), (Causality::Output, true), "plant {name}");
            assert_eq!(find(&ctrl, &name), (Causality::Input, true), "controller {name}");
        }
        let u = format!("u[{j}]");
        assert_eq!(find(&ctrl, &u), (Causality::Output, true), "controller {u}");
        assert_eq!(find(&plant, &u), (Causality::Input, true), "plant {u}");
    }
    assert_eq!(find(&ctrl, "grasp"), (Causality::Output, false));
    assert_eq!(find(&plant, "grasp"), (Causality::Input, false));
    let law = ctrl
        .model_description()
        .model_variable_by_name("law")
        .unwrap_or_else(|e| panic!("law: {e}"));
    assert_eq!(law.causality, Causality::Parameter);
    assert!(matches!(law.elem, ScalarVariableElement::Enumeration));
}

const STOP: f64 = 0.5;
const STEP: f64 = facts::PAPER_STEP;

/// The largest |e[j]| over the 0.5 s run, per law: what the model gives (the same on every
/// platform and in both versions, bit for bit), pinned to a relative 1e-9. That margin only
/// absorbs the last digits of a printed number; a change of the plant, the controller or the
/// master's stepping that matters moves them by far more.
/// Regenerate with `cargo test -p fmi-rs-master --test closed_loop -- --nocapture`, which
/// prints them, when a change of the results is meant.
const MAX_ERRORS: [(&str, [f64; 4]); 3] = [
    (
        "PID",
        [
            0.009469386429949045,
            0.007808648744560331,
            0.00954346133550521,
            0.007715003092038097,
        ],
    ),
    (
        "SMC",
        [
            0.00044426515246809295,
            0.0011677610831799523,
            0.0004504571611771979,
            0.0011463987349171756,
        ],
    ),
    (
        "SMC_sign",
        [
            3.640396596504836e-5,
            0.0001699114934681223,
            2.8043661069787618e-5,
            0.0001452802670454112,
        ],
    ),
];

/// Runs 0.5 s and checks what must hold for any sane law; returns ise_e at the end per joint.
fn sane_run(law: &str) -> [f64; 4] {
    let max_errors = MAX_ERRORS
        .iter()
        .find(|(l, _)| *l == law)
        .map(|(_, m)| *m)
        .unwrap_or_else(|| panic!("no recorded errors for {law}"));
    for model in [PLANT, CONTROLLER] {
        locate(model);
    }
    let rec = run_closed_loop::<V2>(
        &fmu_dir(),
        law,
        1.0,
        STOP,
        STEP,
        Record::Signals(&default_signals()),
    )
    .unwrap_or_else(|e| panic!("law {law}: {e}"));
    let n = (STOP / STEP).round() as usize;
    assert_eq!(rec.time.len(), n + 1);
    assert_eq!(rec.time[0], 0.0);
    assert!((rec.time[n] - STOP).abs() < 1e-12);
    for (k, row) in rec.values.iter().enumerate() {
        for (name, v) in rec.names.iter().zip(row) {
            assert!(v.is_finite(), "law {law}: {name} = {v} at step {k}");
        }
    }
    let col = |name: &str| rec.column(name).unwrap_or_else(|| panic!("{name} not recorded"));
    let mut ise_end = [0.0; 4];
    for j in 1..=4 {
        let e = col(&format!("e[{j}]"));
        let u = col(&format!("u[{j}]"));
        let ise_e = col(&format!("ise_e[{j}]"));
        let ise_u = col(&format!("ise_u[{j}]"));
        let e_max = e.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        println!("law {law}: max |e[{j}]| = {e_max:?}");
        let recorded = max_errors[j - 1];
        assert!(
            (e_max - recorded).abs() <= 1e-9 * recorded,
            "law {law}: |e[{j}]| reaches {e_max:?} rad, recorded {recorded:?}"
        );
        for (name, ise) in [("ise_e", &ise_e), ("ise_u", &ise_u)] {
            assert_eq!(ise[0], 0.0, "law {law}: {name}[{j}] starts at {}", ise[0]);
            assert!(
                ise.windows(2).all(|w| w[1] >= w[0]),
                "law {law}: {name}[{j}] decreases"
            );
            assert!(
                ise[n] > ise[n / 2] && ise[n / 2] > 0.0,
                "law {law}: {name}[{j}] does not grow"
            );
        }
        // The running integrals are the sums of the recorded squares times h (the controller's
        // rule): an identity, to rounding.
        let sum_e: f64 = e[1..].iter().map(|v| v * v * STEP).sum();
        let sum_u: f64 = u[1..].iter().map(|v| v * v * STEP).sum();
        for (name, ise, sum) in [("ise_e", ise_e[n], sum_e), ("ise_u", ise_u[n], sum_u)] {
            assert!(
                (ise - sum).abs() <= 1e-9 * sum,
                "law {law}: {name}[{j}] = {ise}, sum of squares x h = {sum}"
            );
        }
        ise_end[j - 1] = ise_e[n];
    }
    ise_end
}

#[test]
fn closed_loop_pid() {
    sane_run("PID");
}

#[test]
fn closed_loop_smc() {
    sane_run("SMC");
}

#[test]
fn closed_loop_smc_sign() {
    sane_run("SMC_sign");
}

/// The paper's ranking: both sliding-mode laws track better than the PID on every joint.
#[test]
fn sliding_mode_beats_pid() {
    let pid = sane_run("PID");
    for law in ["SMC", "SMC_sign"] {
        let smc = sane_run(law);
        for j in 0..4 {
            assert!(
                smc[j] < pid[j],
                "law {law}: ISE(e[{}]) = {} not below the PID's {}",
                j + 1,
                smc[j],
                pid[j]
            );
        }
    }
}

/// For either version.
#[test]
fn missing_fmu_names_the_build_command() {
    let dir = std::env::temp_dir().join("fmi-rs-master-no-fmus");
    let signals = default_signals();
    let errors = [
        run_closed_loop::<V2>(&dir, "SMC", 1.0, STOP, STEP, Record::Signals(&signals)).err(),
        run_closed_loop::<V3>(&dir, "SMC", 1.0, STOP, STEP, Record::Signals(&signals)).err(),
    ];
    for err in errors {
        let err = err.map(|e| e.to_string()).unwrap_or_default();
        assert!(
            err.contains("cargo run --release -p packaging"),
            "unexpected error: {err:?}"
        );
    }
}

/// A stop time that is not a whole number of steps is refused before any FMU is loaded (the
/// folder here holds none), as `BadTiming` naming both times.
#[test]
fn a_bad_stop_time_is_refused() {
    let dir = std::env::temp_dir().join("fmi-rs-master-no-fmus");
    let signals = default_signals();
    let errors = [
        run_closed_loop::<V2>(&dir, "SMC", 1.0, 0.00015, STEP, Record::Signals(&signals)).err(),
        run_closed_loop::<V3>(&dir, "SMC", 1.0, 0.00015, STEP, Record::Signals(&signals)).err(),
    ];
    for err in errors {
        match err {
            Some(e @ Error::BadTiming { stop_time, step }) => {
                assert_eq!((stop_time, step), (0.00015, STEP));
                assert_eq!(
                    e.to_string(),
                    format!("stop time 0.00015 is not a multiple of step {STEP}")
                );
            }
            other => panic!("not refused as a bad timing: {other:?}"),
        }
    }
}

/// The law's items as this master reads them, named as the options and tests name them; the
/// fmi crate's own reader sees their enumeration type but keeps none of its items.
#[test]
fn the_law_items_come_from_the_type_definitions() {
    let ctrl = load(CONTROLLER);
    let items = enumeration_items(&ctrl, CONTROLLER, LAW).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = items.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(names, ["PID", "SMC", "SMC_sign"]);
    let types = &ctrl.model_description().type_definitions;
    assert!(types
        .iter()
        .flat_map(|t| &t.types)
        .any(|t| t.elem == SimpleTypeElement::Enumeration));
    let laws = V2::items(&ctrl, CONTROLLER, LAW).unwrap_or_else(|e| panic!("{e}"));
    for item in &items {
        let law = Law::among(&laws, &item.name).unwrap();
        assert_eq!(
            (law.name.as_str(), law.value),
            (item.name.as_str(), i64::from(item.value))
        );
    }
    // A law is named by its item, never by its value.
    for wrong in ["LQR", "0", "2"] {
        match Law::among(&laws, wrong) {
            Err(e @ Error::UnknownItem { .. }) => {
                assert!(e.to_string().contains("SMC_sign = "), "{e}")
            }
            other => panic!("{wrong}: {other:?}"),
        }
    }
    assert!(matches!(
        enumeration_items(&ctrl, CONTROLLER, "Kp[1]"),
        Err(Error::WrongType { .. })
    ));
}
