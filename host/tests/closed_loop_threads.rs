//! The paper's closed loop through the packaged FMUs' C ABI: 8 threads, each with its own plant
//! and controller instances (SMC, 5 s at 1e-4 s, disturbances on), give bit for bit the results
//! of the same loop run serially. Same call order as the fmpy master: plant first, then the
//! controller.

// Test code: a failed unwrap or expect is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmu_host::array_names;
use fmu_host::fmi2::Library;

const THREADS: usize = 8;
const STEPS: usize = 50_000;
const H: f64 = 1e-4;

fn load(identifier: &str) -> Library {
    Library::load_packaged(identifier).unwrap_or_else(|e| panic!("{e}"))
}

fn names(prefix: &str) -> Vec<String> {
    array_names(prefix, 4)
}

fn vrs(lib: &Library, names: &[String]) -> Vec<u32> {
    lib.vrs(names).unwrap_or_else(|e| panic!("{e}"))
}

/// Every 100th step: the plant's angles and rates and the controller's torques and ISE
/// integrals, as bits.
fn closed_loop(plant_lib: &Library, ctrl_lib: &Library, name: &str) -> Vec<u64> {
    let measured: Vec<String> = names("theta").into_iter().chain(names("omega")).collect();
    let (p_meas, c_meas) = (vrs(plant_lib, &measured), vrs(ctrl_lib, &measured));
    let torques = names("u");
    let (p_u, c_u) = (vrs(plant_lib, &torques), vrs(ctrl_lib, &torques));
    let ise: Vec<String> = names("ise_e").into_iter().chain(names("ise_u")).collect();
    let c_ise = vrs(ctrl_lib, &ise);
    let (p_grasp, c_grasp) = (
        vrs(plant_lib, &["grasp".into()]),
        vrs(ctrl_lib, &["grasp".into()]),
    );
    let law = vrs(ctrl_lib, &["law".into()]);
    let smc = ctrl_lib.variable_item("law", "SMC").unwrap();

    let mut plant = plant_lib.instantiate(&format!("{name}.plant")).unwrap();
    let mut ctrl = ctrl_lib.instantiate(&format!("{name}.controller")).unwrap();
    for inst in [&mut plant, &mut ctrl] {
        inst.setup_experiment(None, 0.0, Some(STEPS as f64 * H)).unwrap();
        inst.enter_initialization_mode().unwrap();
    }
    ctrl.set_integer(&law, &[smc]).unwrap();
    plant.exit_initialization_mode().unwrap();
    let mut y = plant.get_real(&p_meas).unwrap();
    ctrl.set_real(&c_meas, &y).unwrap();
    ctrl.exit_initialization_mode().unwrap();
    let mut u = ctrl.get_real(&c_u).unwrap();
    let mut grasp = ctrl.get_boolean(&c_grasp).unwrap();
    let mut trace = Vec::new();
    for k in 0..STEPS {
        let t = k as f64 * H;
        plant.set_real(&p_u, &u).unwrap();
        plant.set_boolean(&p_grasp, &grasp).unwrap();
        plant.do_step(t, H).unwrap();
        y = plant.get_real(&p_meas).unwrap();
        ctrl.set_real(&c_meas, &y).unwrap();
        ctrl.do_step(t, H).unwrap();
        u = ctrl.get_real(&c_u).unwrap();
        grasp = ctrl.get_boolean(&c_grasp).unwrap();
        if k % 100 == 99 {
            trace.extend(y.iter().chain(&u).map(|x| x.to_bits()));
            trace.extend(ctrl.get_real(&c_ise).unwrap().iter().map(|x| x.to_bits()));
        }
    }
    plant.terminate().unwrap();
    ctrl.terminate().unwrap();
    trace
}

#[test]
fn closed_loops_in_threads_give_the_serial_results() {
    let plant = load("DualArmPlant");
    let ctrl = load("DualArmController");
    let serial = closed_loop(&plant, &ctrl, "serial");
    // The loop really ran: every recorded value is finite and the integrals grew.
    assert_eq!(serial.len(), STEPS / 100 * 20);
    assert!(serial.iter().all(|&b| f64::from_bits(b).is_finite()));
    let last_ise = &serial[serial.len() - 8..];
    assert!(
        last_ise.iter().all(|&b| f64::from_bits(b) > 0.0),
        "ISE integrals did not grow"
    );
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|i| {
                let (plant, ctrl) = (&plant, &ctrl);
                s.spawn(move || closed_loop(plant, ctrl, &format!("thread{i}")))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, trace) in parallel.iter().enumerate() {
        assert!(trace == &serial, "thread {i} differs from the serial closed loop");
    }
}
