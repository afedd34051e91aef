//! A second, independent co-simulation master for the dual-arm FMUs, on the `fmi` crate
//! (rust-fmi) instead of fmpy.
//!
//! It makes the same FMI calls as `python/dualarm/master.py` with the same values in the same
//! order (initialization sequence, Gauss-Seidel stepping with the plant first, parameters as
//! `python/dualarm/paper.py` sets them), so the two masters must produce the same numbers. Any
//! difference points at the FMUs (state leaking between instances, dependence on the host) or
//! at one of the masters, not at the co-simulation scheme.

use std::fmt;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::FmiImport;

pub const PLANT: &str = "DualArmPlant";
pub const CONTROLLER: &str = "DualArmController";

/// The paper's gains (`paper.py`: `PAPER_KP`, `PAPER_GAMMA_SMC`, `PAPER_GAMMA_SIGN`).
pub const PAPER_KP: f64 = 30000.0;
pub const PAPER_GAMMA_SMC: f64 = 1000.0;
pub const PAPER_GAMMA_SIGN: f64 = 70.0;

/// Values of the controller's `law` Enumeration.
pub const LAW_PID: i32 = 1;
pub const LAW_SMC: i32 = 2;
pub const LAW_SMC_SIGN: i32 = 3;

/// The loop's wiring, in `master.py`'s order: plant outputs -> controller inputs, and back.
const MEASUREMENTS: [&str; 8] = [
    "theta[1]", "theta[2]", "theta[3]", "theta[4]", "omega[1]", "omega[2]", "omega[3]", "omega[4]",
];
const TORQUES: [&str; 4] = ["u[1]", "u[2]", "u[3]", "u[4]"];
const GRASP: &str = "grasp";

/// Which FMU a recorded variable belongs to (both have a `theta[1]`: the plant's output and the
/// controller's input).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Plant,
    Controller,
}

/// A variable to record at every communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signal<'a> {
    pub side: Side,
    pub name: &'a str,
}

impl<'a> Signal<'a> {
    pub const fn plant(name: &'a str) -> Self {
        Self {
            side: Side::Plant,
            name,
        }
    }

    pub const fn controller(name: &'a str) -> Self {
        Self {
            side: Side::Controller,
            name,
        }
    }
}

/// Recorded trajectories: `time[k]` and `values[k][i]` for `names[i]`, k = 0..=n_steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

impl Recording {
    /// The trajectory of one recorded variable.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(self.values.iter().map(|row| row[i]).collect())
    }
}

#[derive(Debug)]
pub enum Error {
    /// An FMU file is not where it should be.
    MissingFmu(PathBuf),
    /// Loading, extracting or instantiating an FMU failed.
    Import {
        path: PathBuf,
        source: fmi::Error,
    },
    /// fmi2Instantiate failed (or the shared library did not load).
    Instantiate {
        model: &'static str,
        source: fmi::Error,
    },
    /// An FMI call returned fmi2Discard, fmi2Error or fmi2Fatal.
    Call {
        model: &'static str,
        call: &'static str,
        status: Fmi2Error,
    },
    UnknownVariable {
        model: &'static str,
        name: String,
    },
    WrongType {
        model: &'static str,
        name: String,
        expected: &'static str,
    },
    /// The stop time is not a whole number of steps.
    BadTiming {
        stop_time: f64,
        step: f64,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::MissingFmu(path) => write!(
                f,
                "{} not found: build it with `cargo run --release -p packaging`",
                path.display()
            ),
            Error::Import { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Instantiate { model, source } => {
                write!(f, "{model}: instantiation failed: {source}")
            }
            Error::Call { model, call, status } => write!(f, "{model}: {call} returned {status}"),
            Error::UnknownVariable { model, name } => {
                write!(f, "{model} has no variable named {name:?}")
            }
            Error::WrongType {
                model,
                name,
                expected,
            } => write!(f, "{model}: {name:?} is not of type {expected}"),
            Error::BadTiming { stop_time, step } => {
                write!(f, "stop time {stop_time} is not a multiple of step {step}")
            }
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Import { source, .. } | Error::Instantiate { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// The path of a packaged FMU, or an error telling how to build it.
pub fn fmu_path(fmu_dir: &Path, model: &str) -> Result<PathBuf, Error> {
    let path = fmu_dir.join(format!("{model}.fmu"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(Error::MissingFmu(path))
    }
}

/// Extracts an FMU and parses its model description (fmi-rs's strict `hard-xml` reader).
pub fn import(fmu_dir: &Path, model: &str) -> Result<Fmi2Import, Error> {
    let path = fmu_path(fmu_dir, model)?;
    fmi::import::from_path(&path).map_err(|source| Error::Import { path, source })
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Real,
    Integer,
    Boolean,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer or Enumeration",
            Kind::Boolean => "Boolean",
        }
    }
}

/// Value references looked up by name in the model description fmi-rs parsed.
fn vr(md: &Fmi2Import, model: &'static str, name: &str, kind: Kind) -> Result<u32, Error> {
    let var = md
        .model_description()
        .model_variable_by_name(name)
        .map_err(|_| Error::UnknownVariable {
            model,
            name: name.to_owned(),
        })?;
    let found = match var.elem {
        ScalarVariableElement::Real(_) => Some(Kind::Real),
        ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => Some(Kind::Integer),
        ScalarVariableElement::Boolean(_) => Some(Kind::Boolean),
        ScalarVariableElement::String => None,
    };
    if found == Some(kind) {
        Ok(var.value_reference)
    } else {
        Err(Error::WrongType {
            model,
            name: name.to_owned(),
            expected: kind.name(),
        })
    }
}

fn vrs<'a>(
    md: &Fmi2Import,
    model: &'static str,
    names: impl IntoIterator<Item = &'a str>,
    kind: Kind,
) -> Result<Vec<u32>, Error> {
    names.into_iter().map(|n| vr(md, model, n, kind)).collect()
}

/// Turns an FMI status into an error naming the model and the call.
trait Check {
    fn check(self, model: &'static str, call: &'static str) -> Result<(), Error>;
}

impl Check for Result<Fmi2Res, Fmi2Error> {
    fn check(self, model: &'static str, call: &'static str) -> Result<(), Error> {
        self.map(|_| ())
            .map_err(|status| Error::Call { model, call, status })
    }
}

/// The gains a paper run sets besides `law`, as `paper.Run.controller_parameters` builds them:
/// Kp[1..4] (PID) or Gamma[1..4] (SMC, SMC_sign), the paper's value times `scale`.
pub fn controller_gains(law: i32, scale: f64) -> Vec<(String, f64)> {
    let (name, base) = match law {
        LAW_PID => ("Kp", PAPER_KP),
        LAW_SMC_SIGN => ("Gamma", PAPER_GAMMA_SIGN),
        // SMC; any other value is passed on for the FMU to refuse at initialization.
        _ => ("Gamma", PAPER_GAMMA_SMC),
    };
    (1..=4).map(|j| (format!("{name}[{j}]"), base * scale)).collect()
}

/// Runs the closed loop from t = 0 to `stop_time` at the fixed communication step `step` and
/// records `record` at every communication point (the initial values included).
pub fn run_closed_loop(
    fmu_dir: &Path,
    law: i32,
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
    let law_vr = [vr(&ctrl_import, CONTROLLER, "law", Kind::Integer)?];
    let gains = controller_gains(law, scale);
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
        ctrl.set_integer(&law_vr, &[law])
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

/// The signals the command-line master prints: the plant's angles and the controller's
/// torques, errors and running integrals.
pub fn default_signals() -> Vec<Signal<'static>> {
    const THETA: [&str; 4] = ["theta[1]", "theta[2]", "theta[3]", "theta[4]"];
    const E: [&str; 4] = ["e[1]", "e[2]", "e[3]", "e[4]"];
    const ISE_E: [&str; 4] = ["ise_e[1]", "ise_e[2]", "ise_e[3]", "ise_e[4]"];
    const ISE_U: [&str; 4] = ["ise_u[1]", "ise_u[2]", "ise_u[3]", "ise_u[4]"];
    THETA
        .into_iter()
        .map(Signal::plant)
        .chain(
            TORQUES
                .into_iter()
                .chain(E)
                .chain(ISE_E)
                .chain(ISE_U)
                .map(Signal::controller),
        )
        .collect()
}
