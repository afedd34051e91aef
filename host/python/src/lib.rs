//! The Python module `dualarm_native`: a plant and a controller FMU of one FMI version loaded
//! through the native host (`Pair`), a study run on them from a plan of plain values
//! (`fmu_host::run_plan`, the fmpy master's calls) returned as NumPy records with the messages
//! and the failed call, and the host's own closed loop of the paper (`closed_loop`) timed for
//! the benchmark. The GIL is released while the FMUs step.

use std::path::{Path, PathBuf};
use std::time::Instant;

use fmu_host::run_plan::{self, Failure, Plan, Side, Stage, Values};
use fmu_host::{closed_loop, fmi2, fmi3, fmi_version, Fmu, Version};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// The two FMUs, of one version.
enum Libraries {
    Fmi2(fmi2::Library, fmi2::Library),
    Fmi3(fmi3::Library, fmi3::Library),
}

fn host_error(e: fmu_host::Error) -> PyErr {
    PyRuntimeError::new_err(e.to_string())
}

fn load<F: Fmu>(plant: &Path, controller: &Path) -> PyResult<(F, F)> {
    Ok((
        F::load(plant).map_err(host_error)?,
        F::load(controller).map_err(host_error)?,
    ))
}

/// A plant and a controller FMU (each a `.fmu` or an extracted folder), loaded once for many runs.
#[pyclass(frozen, module = "dualarm_native")]
struct Pair {
    libraries: Libraries,
}

/// A required item of the plan.
fn item<'py, T>(plan: &Bound<'py, PyDict>, key: &str) -> PyResult<T>
where
    T: pyo3::conversion::FromPyObjectOwned<'py>,
    PyErr: From<<T as FromPyObject<'static, 'py>>::Error>,
{
    plan.get_item(key)?
        .ok_or_else(|| PyValueError::new_err(format!("the plan has no {key:?}")))?
        .extract()
        .map_err(Into::into)
}

/// A side's settings: `<side>_categories` (a list, or None for no SetDebugLogging) and
/// `<side>_sets`, a list of (kind, value references, values), kind one of "real", "int32",
/// "int64", "bool".
fn side(plan: &Bound<'_, PyDict>, name: &str) -> PyResult<Side> {
    let categories: Option<Vec<String>> = item(plan, &format!("{name}_categories"))?;
    let groups: Vec<(String, Vec<u32>, Bound<'_, PyAny>)> = item(plan, &format!("{name}_sets"))?;
    let mut sets = Vec::with_capacity(groups.len());
    for (kind, vrs, values) in groups {
        let values = match kind.as_str() {
            "real" => Values::Real(values.extract()?),
            "int32" => Values::Int32(values.extract()?),
            "int64" => Values::Int64(values.extract()?),
            "bool" => Values::Boolean(values.extract()?),
            other => {
                return Err(PyValueError::new_err(format!(
                    "{name}: no set call for the kind {other:?}"
                )))
            }
        };
        sets.push((vrs, values));
    }
    Ok(Side { categories, sets })
}

fn plan_of(plan: &Bound<'_, PyDict>) -> PyResult<Plan> {
    Ok(Plan {
        start_time: item(plan, "start_time")?,
        stop_time: item(plan, "stop_time")?,
        step: item(plan, "step")?,
        n_steps: item(plan, "n_steps")?,
        plant: side(plan, "plant")?,
        controller: side(plan, "controller")?,
        plant_out: item(plan, "plant_out")?,
        controller_in: item(plan, "controller_in")?,
        controller_out: item(plan, "controller_out")?,
        plant_u: item(plan, "plant_u")?,
        plant_grasp: item(plan, "plant_grasp")?,
        controller_grasp: item(plan, "controller_grasp")?,
    })
}

fn stage_name(stage: Stage) -> &'static str {
    match stage {
        Stage::Instantiate => "instantiate",
        Stage::Wrapper => "wrapper",
        Stage::Loop => "loop",
        Stage::Stopped => "stopped",
    }
}

/// A record as a (rows x columns) NumPy array that owns the Vec.
fn record<'py>(py: Python<'py>, values: Vec<f64>, columns: usize) -> PyResult<Bound<'py, PyAny>> {
    let rows = values.len().checked_div(columns).unwrap_or(0);
    Ok(PyArray1::from_vec(py, values)
        .reshape([rows, columns])?
        .into_any())
}

#[pymethods]
impl Pair {
    #[new]
    fn new(plant: PathBuf, controller: PathBuf) -> PyResult<Self> {
        let (p, c) = (
            fmi_version(&plant).map_err(host_error)?,
            fmi_version(&controller).map_err(host_error)?,
        );
        let libraries = match (p, c) {
            (Version::Fmi2, Version::Fmi2) => {
                let (p, c) = load::<fmi2::Library>(&plant, &controller)?;
                Libraries::Fmi2(p, c)
            }
            (Version::Fmi3, Version::Fmi3) => {
                let (p, c) = load::<fmi3::Library>(&plant, &controller)?;
                Libraries::Fmi3(p, c)
            }
            _ => {
                return Err(PyValueError::new_err(format!(
                    "the plant is an {} FMU, the controller an {} one: a loop takes a pair of one version",
                    p.name(),
                    c.name()
                )))
            }
        };
        Ok(Pair { libraries })
    }

    /// The FMI version: 2 or 3.
    #[getter]
    fn fmi(&self) -> u8 {
        match self.libraries {
            Libraries::Fmi2(..) => 2,
            Libraries::Fmi3(..) => 3,
        }
    }

    /// Runs the plan (a dict, see `fmu_host::run_plan::Plan`), the GIL released while it runs.
    /// Returns (plant record, controller record, messages, failure): the records as
    /// (n_steps + 1) x outputs arrays (None after a failure), the messages as (instance,
    /// status, category, text) tuples, the failure None or (instance, function, status,
    /// stage, t).
    fn run<'py>(&self, py: Python<'py>, plan: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyTuple>> {
        let plan = plan_of(plan)?;
        let run = py.detach(|| match &self.libraries {
            Libraries::Fmi2(p, c) => run_plan::run(p, c, &plan),
            Libraries::Fmi3(p, c) => run_plan::run(p, c, &plan),
        });
        let messages = PyList::empty(py);
        for m in run.messages {
            messages.append(m)?;
        }
        let none = || py.None().into_bound(py);
        let (p, c) = match run.failure {
            None => (
                record(py, run.plant_record, plan.plant_out.len())?,
                record(py, run.controller_record, plan.controller_out.len())?,
            ),
            Some(_) => (none(), none()),
        };
        let failure = match run.failure {
            None => none(),
            Some(Failure {
                instance,
                function,
                status,
                stage,
                at,
            }) => (instance, function, status, stage_name(stage), at)
                .into_pyobject(py)?
                .into_any(),
        };
        PyTuple::new(py, [p, c, messages.into_any(), failure])
    }

    /// The host's closed loop of the paper (`fmu_host::closed_loop`: `law` at its paper gain,
    /// every Real output of both FMUs copied out after each of `steps` steps of `h`), run once
    /// with the GIL released; returns its wall time in seconds.
    fn closed_loop(&self, py: Python<'_>, law: &str, steps: usize, h: f64) -> PyResult<f64> {
        py.detach(|| {
            let mut rows: Vec<f64> = Vec::new();
            let keep = |p: &[f64], c: &[f64]| {
                rows.extend_from_slice(p);
                rows.extend_from_slice(c);
            };
            let started = Instant::now();
            match &self.libraries {
                Libraries::Fmi2(p, c) => closed_loop::run(p, c, law, steps, h, keep),
                Libraries::Fmi3(p, c) => closed_loop::run(p, c, law, steps, h, keep),
            }
            .map(|()| started.elapsed().as_secs_f64())
        })
        .map_err(host_error)
    }
}

#[pymodule]
fn dualarm_native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Pair>()
}
