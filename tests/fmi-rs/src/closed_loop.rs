//! The closed loop itself, on either FMI version: master.py's initialization sequence and
//! Gauss-Seidel stepping, plant first, with the chosen signals recorded at every communication
//! point.

use std::path::Path;

use crate::version::{Calls, Kind, Version};
use crate::{Error, Law, Recording, Side, Signal, CONTROLLER, LAW, PLANT};

/// The loop's wiring, in `master.py`'s order: plant outputs -> controller inputs, and back.
const MEASUREMENTS: [&str; 8] = [
    "theta[1]", "theta[2]", "theta[3]", "theta[4]", "omega[1]", "omega[2]", "omega[3]", "omega[4]",
];
pub(crate) const TORQUES: [&str; 4] = ["u[1]", "u[2]", "u[3]", "u[4]"];
const GRASP: &str = "grasp";

/// What a run records at every communication point.
#[derive(Debug, Clone, Copy)]
pub enum Record<'a> {
    /// These signals, in this order.
    Signals(&'a [Signal<'a>]),
    /// Every Real (FMI 2.0) or Float64 (FMI 3.0) output of the plant, then of the controller,
    /// each in its modelDescription's order.
    RealOutputs,
}

/// Runs the closed loop of the FMI version `V`'s pair in `fmu_dir` from t = 0 to `stop_time`
/// at the fixed communication step `step` with the control law `law` (an item of the
/// controller's `law`, see [`Law::among`]) and the paper's gains for it times `scale`, and
/// records `record` at every communication point (the initial values included).
pub fn run_closed_loop<V: Version>(
    fmu_dir: &Path,
    law: &str,
    scale: f64,
    stop_time: f64,
    step: f64,
    record: Record<'_>,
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
    let plant_import = V::import(fmu_dir, PLANT)?;
    let ctrl_import = V::import(fmu_dir, CONTROLLER)?;
    let record: Vec<(Side, String)> = match record {
        Record::Signals(signals) => signals.iter().map(|s| (s.side, s.name.to_owned())).collect(),
        Record::RealOutputs => V::real_outputs(&plant_import)
            .into_iter()
            .map(|n| (Side::Plant, n))
            .chain(
                V::real_outputs(&ctrl_import)
                    .into_iter()
                    .map(|n| (Side::Controller, n)),
            )
            .collect(),
    };

    // Output buffers as in master.py: the wired variables first, then the recorded ones not
    // already among them; the plant buffer's prefix is the controller's input vector.
    let mut plant_out_names: Vec<&str> = MEASUREMENTS.to_vec();
    let mut ctrl_out_names: Vec<&str> = TORQUES.to_vec();
    // Where each recorded signal sits in its FMU's output buffer.
    let mut columns: Vec<(Side, usize)> = Vec::with_capacity(record.len());
    for (side, name) in &record {
        let names = match side {
            Side::Plant => &mut plant_out_names,
            Side::Controller => &mut ctrl_out_names,
        };
        let i = match names.iter().position(|n| n == name) {
            Some(i) => i,
            None => {
                names.push(name);
                names.len() - 1
            }
        };
        columns.push((*side, i));
    }
    let p_out_vr = vrs::<V>(&plant_import, PLANT, &plant_out_names, Kind::Real)?;
    let c_in_vr = vrs::<V>(&ctrl_import, CONTROLLER, &MEASUREMENTS, Kind::Real)?;
    let c_out_vr = vrs::<V>(&ctrl_import, CONTROLLER, &ctrl_out_names, Kind::Real)?;
    let p_u_vr = vrs::<V>(&plant_import, PLANT, &TORQUES, Kind::Real)?;
    let c_grasp_vr = vrs::<V>(&ctrl_import, CONTROLLER, &[GRASP], Kind::Boolean)?;
    let p_grasp_vr = vrs::<V>(&plant_import, PLANT, &[GRASP], Kind::Boolean)?;
    let law_vr = V::vr(&ctrl_import, CONTROLLER, LAW, Kind::Enumeration)?;
    let law = Law::among(&V::items(&ctrl_import, CONTROLLER, LAW)?, law)?;
    let gains = law.gains(scale);
    let gain_names: Vec<&str> = gains.iter().map(|(n, _)| n.as_str()).collect();
    let gain_vr = vrs::<V>(&ctrl_import, CONTROLLER, &gain_names, Kind::Real)?;
    let gain_values: Vec<f64> = gains.iter().map(|&(_, v)| v).collect();

    let mut plant = V::instantiate(&plant_import, PLANT, "plant")?;
    let mut ctrl = V::instantiate(&ctrl_import, CONTROLLER, "controller")?;

    let mut p_out = vec![0.0; p_out_vr.len()];
    let mut c_out = vec![0.0; c_out_vr.len()];
    let mut grasp = [false];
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

    let mut body = |plant: &mut V::Instance, ctrl: &mut V::Instance| -> Result<(), Error> {
        // master.py's initialization: each FMU in turn is set up, enters initialization mode
        // and gets its parameters (the plant runs on its defaults); then the plant leaves
        // initialization mode, its initial measurement goes to the controller, and the
        // controller computes its initial torques as it leaves initialization mode.
        plant.enter_initialization(start_time, stop_time)?;
        ctrl.enter_initialization(start_time, stop_time)?;
        ctrl.set_enumeration(law_vr, law.value)?;
        ctrl.set_reals(&gain_vr, &gain_values)?;
        plant.exit_initialization()?;
        plant.get_reals(&p_out_vr, &mut p_out)?;
        ctrl.set_reals(&c_in_vr, &p_out[..c_in_vr.len()])?;
        ctrl.exit_initialization()?;
        ctrl.get_reals(&c_out_vr, &mut c_out)?;
        ctrl.get_booleans(&c_grasp_vr, &mut grasp)?;
        time.push(start_time);
        values.push(row(&p_out, &c_out));

        // Gauss-Seidel, plant first: the plant integrates [t, t + h] with the torques computed
        // from the measurement at t, the controller then takes the measurement at t + h.
        for k in 0..n_steps {
            let t = start_time + k as f64 * step;
            plant.set_reals(&p_u_vr, &c_out[..p_u_vr.len()])?;
            plant.set_booleans(&p_grasp_vr, &grasp)?;
            plant.do_step(t, step)?;
            plant.get_reals(&p_out_vr, &mut p_out)?;
            ctrl.set_reals(&c_in_vr, &p_out[..c_in_vr.len()])?;
            ctrl.do_step(t, step)?;
            ctrl.get_reals(&c_out_vr, &mut c_out)?;
            ctrl.get_booleans(&c_grasp_vr, &mut grasp)?;
            time.push(start_time + step * (k + 1) as f64);
            values.push(row(&p_out, &c_out));
        }
        // Terminated in master.py's teardown order (controller, then plant). After a failed
        // call the instances are only freed (their Drop): neither FMI 2.0 nor 3.0 allows
        // Terminate after an Error.
        ctrl.terminate()?;
        plant.terminate()?;
        Ok(())
    };
    let outcome = body(&mut plant, &mut ctrl);
    drop(ctrl);
    drop(plant);
    outcome?;

    Ok(Recording {
        names: record.into_iter().map(|(_, name)| name).collect(),
        time,
        values,
    })
}

/// The value references of `names`, each of `kind`.
fn vrs<V: Version>(
    imp: &V::Import,
    model: &'static str,
    names: &[&str],
    kind: Kind,
) -> Result<Vec<u32>, Error> {
    names.iter().map(|n| V::vr(imp, model, n, kind)).collect()
}
