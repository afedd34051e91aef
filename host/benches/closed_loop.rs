//! The paper's closed loop driven natively through the C ABI: both FMUs' shared libraries loaded
//! from the packaged archives as a master loads them, stepped with the call sequence of
//! python/dualarm/master.py (the SMC run of the paper scenario: 5 s at h = 1e-4 s, plant first,
//! then controller, every signal of the scenario read and recorded at each step).
//!
//! Reports the time of a 5 s run, ns per step and the real-time factor (5 s over the wall time
//! of a 5 s run). Besides our FMI 2.0 FMUs (`fmi2/` of the FMU root, env DUALARM_FMU_DIR, else
//! `<target>/fmu`) it runs, when they are there, the idle FMUs (`fmi2/` of DUALARM_IDLE_FMU_DIR,
//! else of `<target>/fmu-idle`: every FMI call as usual but fmi2DoStep computes nothing, so they
//! time the master and the FMI layer alone) and a baseline build to compare with
//! (DUALARM_BASELINE_FMU_DIR, the folder holding its FMI 2.0 FMUs), interleaved in one run; the
//! baseline must give the same recording as ours to rounding.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput};
use fmu_host::fmi2::ffi::Boolean;
use fmu_host::fmi2::{Instance, Library};
use fmu_host::{array_names as names, Error, Status};

const H: f64 = 1e-4;
const STOP: f64 = 5.0;
const STEPS: usize = 50_000;

/// master.py's outputs: the measurements (plant) and torques (controller) first, then the
/// signals the paper scenario records.
fn plant_outputs() -> Vec<String> {
    let mut v = [names("theta", 4), names("omega", 4)].concat();
    v.extend(
        [
            "tip1.x", "tip1.y", "tip2.x", "tip2.y", "load.x", "load.y", "load.m", "F1", "F2", "Fs_y",
        ]
        .map(String::from),
    );
    v.extend(names("w", 4));
    v
}

fn controller_outputs() -> Vec<String> {
    let mut v = names("u", 4);
    for p in ["theta_ref", "omega_ref", "e", "ise_e", "ise_u"] {
        v.extend(names(p, 4));
    }
    v.extend(["load_ref.x", "load_ref.y"].map(String::from));
    v
}

/// The host's boolean wrappers convert through a Vec; the loop calls these two directly.
fn get_grasp(inst: &Instance, vr: &[u32; 1], grasp: &mut [Boolean; 1]) -> Result<(), Error> {
    let f = inst.functions().get_boolean;
    // SAFETY: a live instance; both arrays have one element.
    let raw = unsafe { f(inst.component(), vr.as_ptr(), 1, grasp.as_mut_ptr()) };
    Status::from_raw(raw).check("fmi2GetBoolean", Vec::new)
}

fn set_grasp(inst: &Instance, vr: &[u32; 1], grasp: &[Boolean; 1]) -> Result<(), Error> {
    let f = inst.functions().set_boolean;
    // SAFETY: as above.
    let raw = unsafe { f(inst.component(), vr.as_ptr(), 1, grasp.as_ptr()) };
    Status::from_raw(raw).check("fmi2SetBoolean", Vec::new)
}

/// A plant and a controller FMU with the value references of the loop and its recording.
struct ClosedLoop {
    plant: Library,
    controller: Library,
    p_out: Vec<u32>,
    c_in: Vec<u32>,
    c_out: Vec<u32>,
    p_u: Vec<u32>,
    p_grasp: [u32; 1],
    c_grasp: [u32; 1],
    law: [u32; 1],
    /// The `law` item SMC.
    smc: i32,
    gamma: Vec<u32>,
    /// One row per communication point, as master.py records them.
    rec_p: Vec<f64>,
    rec_c: Vec<f64>,
}

impl ClosedLoop {
    fn load(dir: &Path) -> Result<ClosedLoop, Error> {
        let plant = Library::load(dir.join("DualArmPlant.fmu"))?;
        let controller = Library::load(dir.join("DualArmController.fmu"))?;
        let measurements = [names("theta", 4), names("omega", 4)].concat();
        let one = |lib: &Library, name: &str| {
            lib.vr(name)
                .ok_or_else(|| Error::Usage(format!("no variable {name}")))
        };
        let p_out = plant.vrs(&plant_outputs())?;
        let c_out = controller.vrs(&controller_outputs())?;
        Ok(ClosedLoop {
            c_in: controller.vrs(&measurements)?,
            p_u: plant.vrs(&names("u", 4))?,
            p_grasp: [one(&plant, "grasp")?],
            c_grasp: [one(&controller, "grasp")?],
            law: [one(&controller, "law")?],
            smc: controller.variable_item("law", "SMC")?,
            gamma: controller.vrs(&names("Gamma", 4))?,
            rec_p: vec![0.0; (STEPS + 1) * p_out.len()],
            rec_c: vec![0.0; (STEPS + 1) * c_out.len()],
            p_out,
            c_out,
            plant,
            controller,
        })
    }

    /// One run of the paper's SMC scenario, recorded into `rec_p` and `rec_c`.
    fn run(&mut self) -> Result<(), Error> {
        let (np, nc, nm, nu) = (
            self.p_out.len(),
            self.c_out.len(),
            self.c_in.len(),
            self.p_u.len(),
        );
        let mut plant = self.plant.instantiate("plant")?;
        let mut ctrl = self.controller.instantiate("controller")?;
        for inst in [&mut plant, &mut ctrl] {
            inst.setup_experiment(None, 0.0, Some(STOP))?;
            inst.enter_initialization_mode()?;
        }
        ctrl.set_integer(&self.law, &[self.smc])?;
        ctrl.set_real(&self.gamma, &[1000.0; 4])?;
        let mut grasp: [Boolean; 1] = [0];
        plant.exit_initialization_mode()?;
        plant.get_real_into(&self.p_out, &mut self.rec_p[..np])?;
        ctrl.set_real(&self.c_in, &self.rec_p[..nm])?;
        ctrl.exit_initialization_mode()?;
        ctrl.get_real_into(&self.c_out, &mut self.rec_c[..nc])?;
        get_grasp(&ctrl, &self.c_grasp, &mut grasp)?;
        for k in 0..STEPS {
            let t = k as f64 * H;
            let (u, u_next) = self.rec_c[k * nc..(k + 2) * nc].split_at_mut(nc);
            let y = &mut self.rec_p[(k + 1) * np..(k + 2) * np];
            plant.set_real(&self.p_u, &u[..nu])?;
            set_grasp(&plant, &self.p_grasp, &grasp)?;
            plant.do_step(t, H)?;
            plant.get_real_into(&self.p_out, y)?;
            ctrl.set_real(&self.c_in, &y[..nm])?;
            ctrl.do_step(t, H)?;
            ctrl.get_real_into(&self.c_out, u_next)?;
            get_grasp(&ctrl, &self.c_grasp, &mut grasp)?;
        }
        plant.terminate()?;
        ctrl.terminate()?;
        Ok(())
    }
}

/// The FMU folders to run: ours always, idle and baseline when present.
fn variants() -> Vec<(&'static str, PathBuf)> {
    let env = |var: &str| std::env::var_os(var).map(PathBuf::from);
    let ours = facts::fmu_dir(&facts::FMI2);
    let idle = facts::fmu_idle_dir(&facts::FMI2);
    let mut v = vec![("ours", ours)];
    if idle.join("DualArmPlant.fmu").is_file() {
        v.push(("idle", idle));
    }
    if let Some(base) = env("DUALARM_BASELINE_FMU_DIR") {
        v.push(("baseline", base));
    }
    v
}

fn load_all() -> Vec<(&'static str, ClosedLoop)> {
    variants()
        .into_iter()
        .map(|(name, dir)| match ClosedLoop::load(&dir) {
            Ok(l) => (name, l),
            Err(e) => {
                eprintln!(
                    "{name} FMUs in {}: {e}\n(build them with `cargo run --release -p packaging`, \
                     and `-- --idle` for the idle ones)",
                    dir.display()
                );
                std::process::exit(1)
            }
        })
        .collect()
}

fn run(l: &mut ClosedLoop) {
    if let Err(e) = l.run() {
        eprintln!("closed loop failed: {e}");
        std::process::exit(1)
    }
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// Interleaved runs of every variant, the medians, the real-time factors and our FMUs' share.
fn summary(loops: &mut [(&'static str, ClosedLoop)], rounds: usize) {
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); loops.len()];
    for r in 0..rounds {
        for i in 0..loops.len() {
            let i = (i + r) % loops.len();
            let t0 = Instant::now();
            run(&mut loops[i].1);
            times[i].push(t0.elapsed());
        }
    }
    println!("\nclosed loop, paper SMC run ({STOP} s, h = {H} s, {STEPS} steps), median of {rounds} interleaved runs:");
    let med: Vec<Duration> = times.into_iter().map(median).collect();
    for ((name, _), m) in loops.iter().zip(&med) {
        let s = m.as_secs_f64();
        println!(
            "  {name:9} {:8.2} ms per run  {:7.0} ns per step  real-time factor {:6.0}x",
            s * 1e3,
            s / STEPS as f64 * 1e9,
            STOP / s
        );
    }
    let find = |n: &str| {
        loops
            .iter()
            .position(|(name, _)| *name == n)
            .map(|i| med[i].as_secs_f64())
    };
    let ours = find("ours").unwrap_or(f64::NAN);
    if let Some(idle) = find("idle") {
        println!(
            "  our FMUs' share of the native loop (ours - idle) / ours = {:.1} % ({:.0} of {:.0} ns per step)",
            100.0 * (ours - idle) / ours,
            (ours - idle) / STEPS as f64 * 1e9,
            ours / STEPS as f64 * 1e9
        );
    }
    if let Some(base) = find("baseline") {
        println!("  this build against the baseline: {:.2}x faster", base / ours);
    }
    let rec = |n: &str| {
        loops
            .iter()
            .find(|(name, _)| *name == n)
            .map(|(_, l)| (&l.rec_p, &l.rec_c))
    };
    if let (Some(a), Some(b)) = (rec("ours"), rec("baseline")) {
        // Another build may round differently, but must compute the same.
        let worst =
            a.0.iter()
                .zip(b.0)
                .chain(a.1.iter().zip(b.1))
                .map(|(x, y)| (x - y).abs() / x.abs().max(1.0))
                .fold(0.0, f64::max);
        assert!(
            worst < 1e-6,
            "the baseline's recording differs from ours by {worst:e}"
        );
        println!("  checked: the baseline's recording agrees with ours to {worst:.1e} (relative, or absolute below 1)");
    }
}

fn main() {
    let mut loops = load_all();
    let mut c = Criterion::default()
        .sample_size(10)
        .measurement_time(Duration::from_secs(8))
        .configure_from_args();
    {
        let mut group = c.benchmark_group(format!("closed loop {STOP} s"));
        group.throughput(Throughput::Elements(STEPS as u64));
        for (name, l) in loops.iter_mut() {
            group.bench_function(BenchmarkId::from_parameter(*name), |b| b.iter(|| run(l)));
        }
        group.finish();
    }
    c.final_summary();
    // `cargo bench` passes --bench; `cargo test --benches` does not and only checks that it runs.
    if std::env::args().any(|a| a == "--bench") {
        summary(&mut loops, 5);
    }
}
