//! The closed loop itself: master.py's initialization sequence and Gauss-Seidel stepping, plant
//! first, with every signal recorded at every communication point.

use std::path::Path;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};

use crate::error::Check;
use crate::fmu::{import, vr, vrs, Kind};
use crate::law::{Law, LAW};
use crate::{Error, Recording, Side, Signal, CONTROLLER, PLANT};

/// The loop's wiring, in `master.py`'s order: plant outputs -> controller inputs, and back.
const MEASUREMENTS: [&str; 8] = [
    "theta[1]", "theta[2]", "theta[3]", "theta[4]", "omega[1]", "omega[2]", "omega[3]", "omega[4]",
];
pub(crate) const TORQUES: [&str; 4] = ["u[1]", "u[2]", "u[3]", "u[4]"];
const GRASP: &str = "grasp";

/// Runs the closed loop from t = 0 to `stop_time` at the fixed communication step `step` with
/// the control law `law` (an item of the controller's `law`, see [`Law::of`]) and the paper's
/// gains for it times `scale`, and records `record` at every communication point (the initial
/// values included).
pub fn run_closed_loop(
    fmu_dir: &Path,
    law: &str,
    scale: f64,
    stop_time: f64,
    step: f64,
    record: &[Signal<'_>],
) -> Result<Recording, Error> {
    let start_time = 0.0_f64;
    // The same step count and the same tolerance on it as master.py.
    let n_steps = ((stop_time - start_time) / step).round();
    if !n_steps.is_finite()
        || n_steps < 1.0
        || (start_time + n_steps * step - stop_time).abs() > 1e-9 * stop_time.abs().max(1.0)
    {
        return Err(Error::BadTiming { stop_time, step });
    }
    let n_steps = n_steps as usize;

    // Declared before the instances so that they outlive them: an import owns the extracted
    // FMU folder (the instance's resource location).
    let plant_import = import(fmu_dir, PLANT)?;
    let ctrl_import = import(fmu_dir, CONTROLLER)?;

    // Output buffers as in master.py: the wired variables first, then the recorded ones not
    // already among them; the plant buffer's prefix is the controller's input vector.
    let mut plant_out_names: Vec<&str> = MEASUREMENTS.to_vec();
    let mut ctrl_out_names: Vec<&str> = TORQUES.to_vec();
    // Where each recorded signal sits in its FMU's output buffer.
    let mut columns: Vec<(Side, usize)> = Vec::with_capacity(record.len());
    for s in record {
        let names = match s.side {
            Side::Plant => &mut plant_out_names,
            Side::Controller => &mut ctrl_out_names,
        };
        let i = match names.iter().position(|n| *n == s.name) {
            Some(i) => i,
            None => {
                names.push(s.name);
                names.len() - 1
            }
        };
        columns.push((s.side, i));
    }
    let p_out_vr = vrs(&plant_import, PLANT, plant_out_names.iter().copied(), Kind::Real)?;
    let c_in_vr = vrs(&ctrl_import, CONTROLLER, MEASUREMENTS, Kind::Real)?;
    let c_out_vr = vrs(
        &ctrl_import,
        CONTROLLER,
        ctrl_out_names.iter().copied(),
        Kind::Real,
    )?;
    let p_u_vr = vrs(&plant_import, PLANT, TORQUES, Kind::Real)?;
    let c_grasp_vr = [vr(&ctrl_import, CONTROLLER, GRASP, Kind::Boolean)?];
    let p_grasp_vr = [vr(&plant_import, PLANT, GRASP, Kind::Boolean)?];
    let law_vr = [vr(&ctrl_import, CONTROLLER, LAW, Kind::Integer)?];
    let law = Law::of(&ctrl_import, law)?;
    let gains = law.gains(scale);
    let gain_vr = vrs(
        &ctrl_import,
        CONTROLLER,
        gains.iter().map(|(n, _)| n.as_str()),
        Kind::Real,
    )?;
    let gain_values: Vec<f64> = gains.iter().map(|&(_, v)| v).collect();

    let instantiate = |imp: &Fmi2Import, model: &'static str, name: &str| {
        imp.instantiate_cs(name, false, false)
            .map_err(|source| Error::Instantiate { model, source })
    };
    let mut plant = instantiate(&plant_import, PLANT, "plant")?;
    let mut ctrl = instantiate(&ctrl_import, CONTROLLER, "controller")?;

    let mut p_out = vec![0.0; p_out_vr.len()];
    let mut c_out = vec![0.0; c_out_vr.len()];
    let mut grasp = [0_i32];
    let mut time = Vec::with_capacity(n_steps + 1);
    let mut values = Vec::with_capacity(n_steps + 1);
    let row = |p: &[f64], c: &[f64]| -> Vec<f64> {
        columns
            .iter()
            .map(|&(side, i)| match side {
                Side::Plant => p[i],
                Side::Controller => c[i],
            })
            .collect()
    };

    let mut body = |plant: &mut InstanceCS, ctrl: &mut InstanceCS| -> Result<(), Error> {
        // master.py's initialization: each FMU in turn is set up, enters initialization mode
        // and gets its parameters (the plant runs on its defaults); then the plant leaves
        // initialization mode, its initial measurement goes to the controller, and the
        // controller computes its initial torques as it leaves initialization mode.
        plant
            .setup_experiment(None, start_time, Some(stop_time))
            .check(PLANT, "fmi2SetupExperiment")?;
        plant
            .enter_initialization_mode()
            .check(PLANT, "fmi2EnterInitializationMode")?;
        ctrl.setup_experiment(None, start_time, Some(stop_time))
            .check(CONTROLLER, "fmi2SetupExperiment")?;
        ctrl.enter_initialization_mode()
            .check(CONTROLLER, "fmi2EnterInitializationMode")?;
        ctrl.set_integer(&law_vr, &[law.value])
            .check(CONTROLLER, "fmi2SetInteger")?;
        ctrl.set_real(&gain_vr, &gain_values)
            .check(CONTROLLER, "fmi2SetReal")?;
        plant
            .exit_initialization_mode()
            .check(PLANT, "fmi2ExitInitializationMode")?;
        plant
            .get_real(&p_out_vr, &mut p_out)
            .check(PLANT, "fmi2GetReal")?;
        ctrl.set_real(&c_in_vr, &p_out[..c_in_vr.len()])
            .check(CONTROLLER, "fmi2SetReal")?;
        ctrl.exit_initialization_mode()
            .check(CONTROLLER, "fmi2ExitInitializationMode")?;
        ctrl.get_real(&c_out_vr, &mut c_out)
            .check(CONTROLLER, "fmi2GetReal")?;
        ctrl.get_boolean(&c_grasp_vr, &mut grasp)
            .check(CONTROLLER, "fmi2GetBoolean")?;
        time.push(start_time);
        values.push(row(&p_out, &c_out));

        // Gauss-Seidel, plant first: the plant integrates [t, t + h] with the torques computed
        // from the measurement at t, the controller then takes the measurement at t + h.
        for k in 0..n_steps {
            let t = start_time + k as f64 * step;
            plant
                .set_real(&p_u_vr, &c_out[..p_u_vr.len()])
                .check(PLANT, "fmi2SetReal")?;
            plant
                .set_boolean(&p_grasp_vr, &grasp)
                .check(PLANT, "fmi2SetBoolean")?;
            plant.do_step(t, step, true).check(PLANT, "fmi2DoStep")?;
            plant
                .get_real(&p_out_vr, &mut p_out)
                .check(PLANT, "fmi2GetReal")?;
            ctrl.set_real(&c_in_vr, &p_out[..c_in_vr.len()])
                .check(CONTROLLER, "fmi2SetReal")?;
            ctrl.do_step(t, step, true).check(CONTROLLER, "fmi2DoStep")?;
            ctrl.get_real(&c_out_vr, &mut c_out)
                .check(CONTROLLER, "fmi2GetReal")?;
            ctrl.get_boolean(&c_grasp_vr, &mut grasp)
                .check(CONTROLLER, "fmi2GetBoolean")?;
            time.push(start_time + step * (k + 1) as f64);
            values.push(row(&p_out, &c_out));
        }
        // Terminated in master.py's teardown order (controller, then plant). After a failed
        // call the instances are only freed (their Drop): FMI 2.0 allows no fmi2Terminate
        // after fmi2Error.
        ctrl.terminate().check(CONTROLLER, "fmi2Terminate")?;
        plant.terminate().check(PLANT, "fmi2Terminate")?;
        Ok(())
    };
    let outcome = body(&mut plant, &mut ctrl);
    drop(ctrl);
    drop(plant);
    outcome?;

    Ok(Recording {
        names: record.iter().map(|s| s.name.to_owned()).collect(),
        time,
        values,
    })
}
