//! The packaged FMUs through their real C ABI: 8 threads, each with its own instance of the
//! same library, run the same 2000-step scenario and give bit for bit the results of a serial
//! run. The FMUs come from `fmu_host::fmu_dir(Version::Fmi2)` (below `DUALARM_FMU_DIR`); a missing FMU fails the
//! test with the command that builds it.

// Test code: a failed unwrap or expect is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmu_host::fmi2::{Instance, Library};
use fmu_host::{array_names, Causality, Type};

const THREADS: usize = 8;
const STEPS: usize = 2000;
const H: f64 = 1e-3;
/// The step at which the plant's grasp closes.
const GRASP_AT: usize = 1000;

fn load(identifier: &str) -> Library {
    Library::load_packaged(identifier).unwrap_or_else(|e| panic!("{e}"))
}

/// Every Real and Boolean output, in ModelVariables order.
fn outputs(lib: &Library) -> (Vec<u32>, Vec<u32>) {
    (lib.outputs(Type::Real), lib.outputs(Type::Boolean))
}

/// The outputs after each step: Real outputs as bits, then Boolean outputs.
type Trace = Vec<Vec<u64>>;

fn record(inst: &mut Instance, reals: &[u32], booleans: &[u32]) -> Vec<u64> {
    let mut row: Vec<u64> = inst
        .get_real(reals)
        .unwrap()
        .iter()
        .map(|x| x.to_bits())
        .collect();
    row.extend(inst.get_boolean(booleans).unwrap().iter().map(|&b| u64::from(b)));
    row
}

/// `lib` instantiated as `name` and run for STEPS steps: `init` in initialization mode, then at
/// each step `inputs` (with the step's number and what `init` returned), the step and the
/// recording of the outputs.
fn stepped<T>(
    lib: &Library,
    name: &str,
    init: impl FnOnce(&mut Instance) -> T,
    mut inputs: impl FnMut(&mut Instance, usize, &T),
) -> Trace {
    let (reals, booleans) = outputs(lib);
    let mut inst = lib.instantiate(name).unwrap();
    inst.setup_experiment(None, 0.0, Some(STEPS as f64 * H)).unwrap();
    inst.enter_initialization_mode().unwrap();
    let initial = init(&mut inst);
    inst.exit_initialization_mode().unwrap();
    let mut trace = Vec::with_capacity(STEPS);
    for k in 0..STEPS {
        inputs(&mut inst, k, &initial);
        inst.do_step(k as f64 * H, H)
            .unwrap_or_else(|e| panic!("{name}, step {k}: {e}"));
        trace.push(record(&mut inst, &reals, &booleans));
    }
    inst.terminate().unwrap();
    trace
}

/// The plant with noise on (sigma 10 N m, a fixed seed), held near its initial pose by a PD law
/// computed here from its outputs, the grasp closing halfway.
fn plant_run(lib: &Library, name: &str) -> Trace {
    let [theta, omega, u, theta0] =
        ["theta", "omega", "u", "theta0"].map(|p| lib.vrs(&array_names(p, 4)).unwrap());
    let grasp = lib.vrs(&["grasp"]).unwrap();
    let noise = lib.vrs(&["noise.sigma", "noise.seed"]).unwrap();
    // Returns the PD law's target, the initial pose.
    let init = |inst: &mut Instance| {
        inst.set_real(&noise[..1], &[10.0]).unwrap();
        inst.set_integer(&noise[1..], &[42]).unwrap();
        inst.get_real(&theta0).unwrap()
    };
    stepped(lib, name, init, |inst, k, target: &Vec<f64>| {
        let q = inst.get_real(&theta).unwrap();
        let qd = inst.get_real(&omega).unwrap();
        let torque: Vec<f64> = (0..4)
            .map(|j| 400.0 * (target[j] - q[j]) - 40.0 * qd[j])
            .collect();
        inst.set_real(&u, &torque).unwrap();
        inst.set_boolean(&grasp, &[k >= GRASP_AT]).unwrap();
    })
}

/// The controller fed the plant's recorded measurements: each Real input takes the plant output
/// of the same name (theta[i], omega[i]) at that step.
fn controller_run(lib: &Library, plant: &Library, measured: &Trace, name: &str) -> Trace {
    let plant_reals = plant.outputs(Type::Real);
    let mut inputs = Vec::new();
    let mut columns = Vec::new();
    for v in lib.variables() {
        if v.causality == Causality::Input && v.ty == Type::Real {
            let source = plant
                .vr(&v.name)
                .unwrap_or_else(|| panic!("the plant has no {}", v.name));
            inputs.push(v.vr);
            columns.push(plant_reals.iter().position(|&r| r == source).unwrap());
        }
    }
    assert!(!inputs.is_empty(), "the controller has no Real input");
    assert_eq!(measured.len(), STEPS);
    let values = |row: &[u64]| -> Vec<f64> { columns.iter().map(|&c| f64::from_bits(row[c])).collect() };
    stepped(
        lib,
        name,
        |_| (),
        |inst, k, ()| {
            inst.set_real(&inputs, &values(&measured[k])).unwrap();
        },
    )
}

fn in_threads(run: impl Fn(usize) -> Trace + Sync) -> Vec<Trace> {
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|i| {
                s.spawn({
                    let run = &run;
                    move || run(i)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

fn assert_same(serial: &Trace, parallel: &[Trace]) {
    for (i, trace) in parallel.iter().enumerate() {
        assert_eq!(trace.len(), serial.len());
        if let Some(k) = trace.iter().zip(serial).position(|(a, b)| a != b) {
            panic!("thread {i} differs from the serial run at step {k}");
        }
    }
}

#[test]
fn plant_threads_give_the_serial_results() {
    let lib = load("DualArmPlant");
    let serial = plant_run(&lib, "serial");
    // The scenario must exercise the model: noise on, the grasp closed with contact forces.
    let (reals, _) = outputs(&lib);
    let column = |name: &str| reals.iter().position(|&r| Some(r) == lib.vr(name)).unwrap();
    let value = |k: usize, name: &str| f64::from_bits(serial[k][column(name)]);
    assert!(
        (0..STEPS).any(|k| value(k, "w[1]") != value(0, "w[1]")),
        "no noise"
    );
    assert_eq!(value(GRASP_AT - 1, "F1"), 0.0);
    assert!(value(STEPS - 1, "F1") > 0.0, "the grasp did not close");
    let parallel = in_threads(|i| plant_run(&lib, &format!("thread{i}")));
    assert_same(&serial, &parallel);
}

#[test]
fn controller_threads_give_the_serial_results() {
    let plant = load("DualArmPlant");
    let lib = load("DualArmController");
    let measured = plant_run(&plant, "plant");
    let serial = controller_run(&lib, &plant, &measured, "serial");
    assert_ne!(serial[0], serial[STEPS - 1]);
    let parallel = in_threads(|i| controller_run(&lib, &plant, &measured, &format!("thread{i}")));
    assert_same(&serial, &parallel);
}

/// Each thread loads the library itself, as independent masters in one process would, and all
/// make their first fmi2Instantiate at once: the FMU's one-time initialization (its variable
/// table, its GUID) races and must still give every thread the same results.
#[test]
fn separate_loads_in_threads_give_the_serial_results() {
    // Extracted but not instantiated yet; loading the same directory again maps the same copy.
    let first = load("DualArmPlant");
    let dir = first.root().to_path_buf();
    let start = std::sync::Barrier::new(THREADS);
    let parallel = in_threads(|i| {
        let lib = Library::load(&dir).unwrap();
        start.wait();
        plant_run(&lib, &format!("thread{i}"))
    });
    let serial = plant_run(&first, "serial");
    assert_same(&serial, &parallel);
}
