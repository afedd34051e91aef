//! One closed-loop run of a study, made with the FMI calls of the Python package's fmpy master
//! (`python/dualarm/cosim/master.py` and `loops.py`, `calls="raw"`) in the same order with the
//! same values, from a [`Plan`] of plain values that the Python side resolves (value
//! references, typed parameter groups, the time grid): so that a native run records the same
//! bits as an fmpy run, and fails at the same call with the same messages.
//!
//! The sequence: instantiate the plant, then the controller (loggingOn false, every message to
//! one shared list); for the plant, then the controller: `SetDebugLogging` of the failure
//! categories (when the plan names them), enter initialization (FMI 2.0: `fmi2SetupExperiment`
//! without tolerance, with the stop time), the parameter groups in order; exit the plant's
//! initialization, read its outputs into row 0, hand the measurements to the controller, exit
//! its initialization, read its outputs and the grasp flag; then per step k: the plant takes the
//! torques (row k of the controller's record) and the grasp flag, steps from t_k, its outputs go
//! to row k + 1, the controller takes the measurements (the head of that row), steps, and its
//! outputs and grasp flag are read. At the end (also after a failure) the controller is
//! terminated (if it was initialized) and freed, then the plant.

use std::sync::{Arc, Mutex};

use crate::logger::Message;
use crate::{Error, Fmu, Options, Slave, Status};

/// The values of one typed set call.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// `SetReal` / `SetFloat64`.
    Real(Vec<f64>),
    /// `SetInteger` / `SetInt32` (FMI 2.0 enumerations too).
    Int32(Vec<i32>),
    /// FMI 3.0 enumerations: `SetInt64`.
    Int64(Vec<i64>),
    /// `SetBoolean`.
    Boolean(Vec<bool>),
}

/// What one FMU of the pair is given before it is initialized.
#[derive(Debug, Clone, Default)]
pub struct Side {
    /// The log categories switched on by `SetDebugLogging` (None: no call).
    pub categories: Option<Vec<String>>,
    /// The parameters: one set call per group, in order.
    pub sets: Vec<(Vec<u32>, Values)>,
}

/// A run: the grid, the two FMUs' settings and the value references of the loop. The plant's
/// outputs begin with the controller's inputs (`controller_in.len()` of them) and the
/// controller's with the plant's torque inputs (`plant_u.len()`), as in the Python master.
#[derive(Debug, Clone, Default)]
pub struct Plan {
    /// The start time.
    pub start_time: f64,
    /// The stop time, passed to the initialization.
    pub stop_time: f64,
    /// The communication step.
    pub step: f64,
    /// The number of steps; t_k = start_time + k step.
    pub n_steps: usize,
    /// The plant's settings.
    pub plant: Side,
    /// The controller's settings.
    pub controller: Side,
    /// The plant's recorded outputs, read after each step.
    pub plant_out: Vec<u32>,
    /// The controller's measurement inputs.
    pub controller_in: Vec<u32>,
    /// The controller's recorded outputs, read after each step.
    pub controller_out: Vec<u32>,
    /// The plant's torque inputs.
    pub plant_u: Vec<u32>,
    /// The plant's grasp input.
    pub plant_grasp: u32,
    /// The controller's grasp output.
    pub controller_grasp: u32,
}

/// Where a failed call was made: through fmpy's wrappers (set-up, initialization, terminate:
/// their exceptions name no instance) or in the stepping loop (whose exceptions do).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Instantiation (fmpy raises a plain Exception).
    Instantiate,
    /// A call fmpy's wrapper makes.
    Wrapper,
    /// A call of the stepping loop.
    Loop,
    /// A step that returned OK or Warning but asked to terminate (FMI 3.0), at time `at`.
    Stopped,
}

/// The call that failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Which instance: "plant" or "controller".
    pub instance: &'static str,
    /// The C function's name.
    pub function: String,
    /// Its raw status.
    pub status: i32,
    /// Where it was made.
    pub stage: Stage,
    /// The step's start time (for a loop call, else 0).
    pub at: f64,
}

/// A message the FMUs logged: (instance name, status, category, text), in the order they came.
pub type Logged = (String, i32, String, String);

/// What a run gave: the records (row-major, `n_steps + 1` rows of the plan's outputs), every
/// message, and the failure if one ended it.
#[derive(Debug, Clone, Default)]
pub struct Run {
    /// Row k: the plant's outputs at t_k.
    pub plant_record: Vec<f64>,
    /// Row k: the controller's outputs at t_k.
    pub controller_record: Vec<f64>,
    /// Every message of both instances.
    pub messages: Vec<Logged>,
    /// The failed call, if any.
    pub failure: Option<Failure>,
}

/// The raw value of a status.
pub fn raw_status(status: Status) -> i32 {
    match status {
        Status::Ok => 0,
        Status::Warning => 1,
        Status::Discard => 2,
        Status::Error => 3,
        Status::Fatal => 4,
        Status::Pending => 5,
        Status::Invalid(raw) => raw,
    }
}

/// An error of `instance` at `stage`, as a failure.
fn failure(instance: &'static str, stage: Stage, at: f64) -> impl Fn(Error) -> Failure {
    move |e| match e {
        Error::Call { function, status, .. } => Failure {
            instance,
            function: function.to_string(),
            status: raw_status(status),
            stage,
            at,
        },
        other => Failure {
            instance,
            function: other.to_string(),
            status: raw_status(Status::Error),
            stage,
            at,
        },
    }
}

type Step<T> = std::result::Result<T, Failure>;

/// Runs `plan` on a plant and a controller of one version (see the module's docstring).
pub fn run<P: Fmu, C: Fmu>(plant_lib: &P, ctrl_lib: &C, plan: &Plan) -> Run {
    let logged: Arc<Mutex<Vec<Logged>>> = Arc::default();
    let sink = logged.clone();
    let callback: crate::logger::Callback = Arc::new(move |m: &Message| {
        let entry = (
            m.instance_name.clone(),
            raw_status(m.status),
            m.category.clone(),
            m.text.clone(),
        );
        sink.lock().unwrap_or_else(|e| e.into_inner()).push(entry);
    });
    let options = || Options {
        callback: Some(callback.clone()),
        ..Options::default()
    };
    let mut out = Run::default();
    out.failure = instantiated(plant_lib, ctrl_lib, plan, options, &mut out).err();
    drop(callback);
    out.messages = std::mem::take(&mut *logged.lock().unwrap_or_else(|e| e.into_inner()));
    out
}

fn instantiated<P: Fmu, C: Fmu>(
    plant_lib: &P,
    ctrl_lib: &C,
    plan: &Plan,
    options: impl Fn() -> Options,
    out: &mut Run,
) -> Step<()> {
    let mut plant =
        plant_lib
            .instantiate_with("plant", options())
            .map_err(failure("plant", Stage::Instantiate, 0.0))?;
    let mut ctrl = match ctrl_lib.instantiate_with("controller", options()) {
        Ok(c) => c,
        Err(e) => {
            drop(plant);
            return Err(failure("controller", Stage::Instantiate, 0.0)(e));
        }
    };
    let mut initialized = (false, false);
    let result = stepped(&mut plant, &mut ctrl, plan, &mut initialized, out);
    // Closing as master.py's ExitStack does: the controller first, then the plant; a failing
    // terminate replaces the failure being handled, as an exception raised in a callback does.
    let mut result = result;
    if initialized.1 {
        if let Err(e) = ctrl.terminate() {
            result = Err(failure("controller", Stage::Wrapper, 0.0)(e));
        }
    }
    drop(ctrl);
    if initialized.0 {
        if let Err(e) = plant.terminate() {
            result = Err(failure("plant", Stage::Wrapper, 0.0)(e));
        }
    }
    drop(plant);
    result
}

/// The settings of one instance before its initialization ends.
fn set_up<S: Slave>(inst: &mut S, name: &'static str, side: &Side, plan: &Plan) -> Step<()> {
    let fail = failure(name, Stage::Wrapper, 0.0);
    if let Some(categories) = &side.categories {
        let names: Vec<&str> = categories.iter().map(String::as_str).collect();
        inst.set_debug_logging(true, &names).map_err(&fail)?;
    }
    inst.enter_initialization(plan.start_time, Some(plan.stop_time))
        .map_err(&fail)?;
    for (vrs, values) in &side.sets {
        match values {
            Values::Real(v) => inst.set_real(vrs, v),
            Values::Int32(v) => inst.set_integer(vrs, v),
            Values::Int64(v) => inst.set_enumeration(vrs, v),
            Values::Boolean(v) => inst.set_boolean(vrs, v),
        }
        .map_err(&fail)?;
    }
    Ok(())
}

fn stepped<P: Slave, C: Slave>(
    plant: &mut P,
    ctrl: &mut C,
    plan: &Plan,
    initialized: &mut (bool, bool),
    out: &mut Run,
) -> Step<()> {
    set_up(plant, "plant", &plan.plant, plan)?;
    set_up(ctrl, "controller", &plan.controller, plan)?;
    let (np, nc) = (plan.plant_out.len(), plan.controller_out.len());
    let (n_in, n_u) = (plan.controller_in.len(), plan.plant_u.len());
    if n_in > np || n_u > nc {
        return Err(failure("plant", Stage::Wrapper, 0.0)(Error::Usage(
            "the recorded outputs must begin with the other FMU's inputs".into(),
        )));
    }
    let rows = plan.n_steps + 1;
    let mut rec_p = vec![0.0; rows * np];
    let mut rec_c = vec![0.0; rows * nc];
    let (p_grasp, c_grasp) = ([plan.plant_grasp], [plan.controller_grasp]);
    let wrapper = |name| failure(name, Stage::Wrapper, 0.0);

    plant.exit_initialization_mode().map_err(wrapper("plant"))?;
    initialized.0 = true;
    let in_loop = |name, t| failure(name, Stage::Loop, t);
    plant
        .get_real_into(&plan.plant_out, &mut rec_p[..np])
        .map_err(in_loop("plant", 0.0))?;
    ctrl.set_real(&plan.controller_in, &rec_p[..n_in])
        .map_err(in_loop("controller", 0.0))?;
    ctrl.exit_initialization_mode().map_err(wrapper("controller"))?;
    initialized.1 = true;
    ctrl.get_real_into(&plan.controller_out, &mut rec_c[..nc])
        .map_err(in_loop("controller", 0.0))?;
    let mut grasp = ctrl.get_boolean(&c_grasp).map_err(in_loop("controller", 0.0))?;

    for k in 0..plan.n_steps {
        let t = plan.start_time + k as f64 * plan.step;
        let next_p = (k + 1) * np;
        let (row_c, next_c) = (k * nc, (k + 1) * nc);
        plant
            .set_real(&plan.plant_u, &rec_c[row_c..row_c + n_u])
            .map_err(in_loop("plant", t))?;
        plant.set_boolean(&p_grasp, &grasp).map_err(in_loop("plant", t))?;
        if plant.do_step_asking(t, plan.step).map_err(in_loop("plant", t))? {
            return Err(stopped("plant", t));
        }
        plant
            .get_real_into(&plan.plant_out, &mut rec_p[next_p..next_p + np])
            .map_err(in_loop("plant", t))?;
        ctrl.set_real(&plan.controller_in, &rec_p[next_p..next_p + n_in])
            .map_err(in_loop("controller", t))?;
        if ctrl
            .do_step_asking(t, plan.step)
            .map_err(in_loop("controller", t))?
        {
            return Err(stopped("controller", t));
        }
        ctrl.get_real_into(&plan.controller_out, &mut rec_c[next_c..next_c + nc])
            .map_err(in_loop("controller", t))?;
        grasp = ctrl.get_boolean(&c_grasp).map_err(in_loop("controller", t))?;
    }
    out.plant_record = rec_p;
    out.controller_record = rec_c;
    Ok(())
}

fn stopped(instance: &'static str, at: f64) -> Failure {
    Failure {
        instance,
        function: String::new(),
        status: raw_status(Status::Error),
        stage: Stage::Stopped,
        at,
    }
}
