//! A study's run from a plan (`fmu_host::run_plan`, what the Python extension runs) through the
//! packaged FMUs of both versions: the same plan gives the same records in FMI 2.0 and FMI 3.0
//! (the FMUs agree bit for bit across versions), row 0 and the last row hold the values the
//! FMUs report there, and a refused parameter ends the run at the call fmpy would fail at, with
//! the FMU's message collected.

// Test code: a failed unwrap or expect is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmu_host::run_plan::{self, Plan, Side, Stage, Values};
use fmu_host::{array_names, fmi2, fmi3, Fmu};

const STEPS: usize = 200;
const H: f64 = 1e-4;

fn pair<F: Fmu>() -> (F, F) {
    let load = |name: &str| {
        let path = fmu_host::packaged(F::VERSION, name).unwrap_or_else(|e| panic!("{e}"));
        F::load(&path).unwrap_or_else(|e| panic!("{e}"))
    };
    (load("DualArmPlant"), load("DualArmController"))
}

fn plan<F: Fmu>(plant: &F, ctrl: &F, plant_sets: Vec<(Vec<u32>, Values)>) -> Plan {
    let measured: Vec<String> = [array_names("theta", 4), array_names("omega", 4)].concat();
    let mut plant_out = measured.clone();
    plant_out.extend(["load.x", "F1"].map(String::from));
    let mut ctrl_out = array_names("u", 4);
    ctrl_out.extend(array_names("ise_e", 4));
    let vr = |lib: &F, names: &[String]| lib.vrs(names).unwrap_or_else(|e| panic!("{e}"));
    let categories = Some(vec!["logStatusError".to_string()]);
    Plan {
        start_time: 0.0,
        stop_time: STEPS as f64 * H,
        step: H,
        n_steps: STEPS,
        plant: Side {
            categories: categories.clone(),
            sets: plant_sets,
        },
        controller: Side {
            categories,
            sets: Vec::new(),
        },
        plant_out: vr(plant, &plant_out),
        controller_in: vr(ctrl, &measured),
        controller_out: vr(ctrl, &ctrl_out),
        plant_u: vr(plant, &array_names("u", 4)),
        plant_grasp: vr(plant, &["grasp".to_string()])[0],
        controller_grasp: vr(ctrl, &["grasp".to_string()])[0],
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn one_plan_gives_the_same_records_in_both_versions() {
    let (p2, c2) = pair::<fmi2::Library>();
    let (p3, c3) = pair::<fmi3::Library>();
    let r2 = run_plan::run(&p2, &c2, &plan(&p2, &c2, Vec::new()));
    let r3 = run_plan::run(&p3, &c3, &plan(&p3, &c3, Vec::new()));
    assert_eq!(r2.failure, None);
    assert_eq!(r3.failure, None);
    assert_eq!(r2.plant_record.len(), (STEPS + 1) * 10);
    assert_eq!(r2.controller_record.len(), (STEPS + 1) * 8);
    assert_eq!(bits(&r2.plant_record), bits(&r3.plant_record));
    assert_eq!(bits(&r2.controller_record), bits(&r3.controller_record));
    // The arms move and the controller integrates an error: the records are not their zeros.
    assert!(r2.plant_record[..10] != r2.plant_record[STEPS * 10..]);
    assert!(r2.controller_record[STEPS * 8 + 4] > 0.0);
}

#[test]
fn a_refused_parameter_ends_the_run_where_fmpy_fails_with_the_fmus_message() {
    let (p, c) = pair::<fmi2::Library>();
    let mu = p.vrs(&["mu"]).unwrap();
    let run = run_plan::run(&p, &c, &plan(&p, &c, vec![(mu, Values::Real(vec![-1.0]))]));
    let failure = run.failure.expect("mu = -1 must be refused");
    assert_eq!((failure.instance, failure.stage), ("plant", Stage::Wrapper));
    assert_eq!(failure.function, "fmi2ExitInitializationMode");
    assert!(failure.status >= 2, "{failure:?}");
    assert!(
        run.messages
            .iter()
            .any(|(who, status, _, text)| who == "plant" && *status >= 2 && text.contains("mu = -1")),
        "{:?}",
        run.messages
    );
    assert!(run.plant_record.is_empty() && run.controller_record.is_empty());
}
