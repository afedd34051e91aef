//! The paper's closed loop through the C ABI of the plant and controller FMUs, of either FMI
//! version: the plant steps first, then the controller, as the fmpy master does
//! (`python/dualarm/master.py`), with one law at the paper's gain (facts.toml) and every
//! Real (FMI 3.0: Float64) output of both recorded at every step, `time` not being an output.

use crate::{array_names, Error, Fmu, Result, Slave, Type};

/// The paper's gain of `law` (facts.toml's `[paper.gains]`): its variable's name and value.
pub fn paper_gain(law: &str) -> Result<(&'static str, f64)> {
    facts::PAPER_GAINS
        .iter()
        .find(|(l, _, _)| *l == law)
        .map(|&(_, gain, value)| (gain, value))
        .ok_or_else(|| {
            let known: Vec<&str> = facts::PAPER_GAINS.iter().map(|g| g.0).collect();
            Error::Usage(format!(
                "no paper gain for the law {law:?} (known: {})",
                known.join(", ")
            ))
        })
}

/// Runs `steps` communication steps of `h` from t = 0 with the controller's `law` (an item of
/// its enumeration) at the paper's gain, and hands `record` the plant's and then the
/// controller's Real outputs after each step, in the order of their ModelVariables.
pub fn run<P: Fmu, C: Fmu>(
    plant_lib: &P,
    ctrl_lib: &C,
    law: &str,
    steps: usize,
    h: f64,
    mut record: impl FnMut(&[f64], &[f64]),
) -> Result<()> {
    let measured: Vec<String> = array_names("theta", 4)
        .into_iter()
        .chain(array_names("omega", 4))
        .collect();
    let (p_meas, c_meas) = (plant_lib.vrs(&measured)?, ctrl_lib.vrs(&measured)?);
    let torques = array_names("u", 4);
    let (p_u, c_u) = (plant_lib.vrs(&torques)?, ctrl_lib.vrs(&torques)?);
    let (p_grasp, c_grasp) = (plant_lib.vrs(&["grasp"])?, ctrl_lib.vrs(&["grasp"])?);
    let (p_out, c_out) = (plant_lib.outputs(Type::Real), ctrl_lib.outputs(Type::Real));
    let law_vr = ctrl_lib.vrs(&["law"])?;
    let law_value = ctrl_lib.variable_item("law", law)?;
    let (gain, value) = paper_gain(law)?;
    let gain_vrs = ctrl_lib.vrs(&array_names(gain, 4))?;

    let mut plant = plant_lib.instantiate("plant")?;
    let mut ctrl = ctrl_lib.instantiate("controller")?;
    plant.enter_initialization(0.0, Some(steps as f64 * h))?;
    ctrl.enter_initialization(0.0, Some(steps as f64 * h))?;
    ctrl.set_enumeration(&law_vr, &[law_value])?;
    ctrl.set_real(&gain_vrs, &[value; 4])?;
    plant.exit_initialization_mode()?;
    let y = plant.get_real(&p_meas)?;
    ctrl.set_real(&c_meas, &y)?;
    ctrl.exit_initialization_mode()?;
    let mut u = ctrl.get_real(&c_u)?;
    let mut grasp = ctrl.get_boolean(&c_grasp)?;
    let (mut p_values, mut c_values) = (vec![0.0; p_out.len()], vec![0.0; c_out.len()]);
    for k in 0..steps {
        let t = k as f64 * h;
        plant.set_real(&p_u, &u)?;
        plant.set_boolean(&p_grasp, &grasp)?;
        plant.do_step(t, h)?;
        plant.get_real_into(&p_out, &mut p_values)?;
        let y = plant.get_real(&p_meas)?;
        ctrl.set_real(&c_meas, &y)?;
        ctrl.do_step(t, h)?;
        ctrl.get_real_into(&c_out, &mut c_values)?;
        u = ctrl.get_real(&c_u)?;
        grasp = ctrl.get_boolean(&c_grasp)?;
        record(&p_values, &c_values);
    }
    plant.terminate()?;
    ctrl.terminate()?;
    Ok(())
}
