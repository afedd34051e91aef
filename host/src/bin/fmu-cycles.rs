//! `fmu-cycles FMU [--cycles N] [--steps N] [--reload] [--interface cs|me]`: runs N (default
//! 1000) whole instance life cycles of any FMU, FMI 2.0 or 3.0, the load for a leak check under
//! valgrind:
//!
//! instantiate, setup, initialize, a short run with inputs set by name (the plant's `grasp`
//! closes halfway), get the FMU state, serialize and deserialize it, set it, free the states,
//! reset, initialize again, a few steps, terminate, free. Every other cycle runs with debug
//! logging on, and each cycle makes a few refused calls, so the logging and error paths are in
//! the load too.
//!
//! With `--interface me` the instances are Model Exchange ones and the runs the host's Euler
//! (`fmu_host::euler`): the event iteration after initialization, steps of set time, set
//! states, derivatives, event indicators and completed integrator step, continuous inputs set
//! in Continuous Time Mode and `grasp` in an Event Mode the host enters, the FMU's time events;
//! the refused calls add a wrong count of states and a `DoStep` on an ME instance.
//!
//! The library is loaded once and kept mapped until exit (`RTLD_NODELETE`), so that valgrind can
//! still name the FMU's functions in its report. With `--reload`, each cycle loads and unloads
//! the FMU as a fresh library instead, as fmpy's `simulate_fmu` does: its destructor must free
//! what the library built once (its variable table, its GUID), or each cycle loses it.

use std::error::Error;

use std::path::Path;

use fmu_host::cli::{self, Interface};
use fmu_host::euler::Euler;
use fmu_host::{
    fmi2, fmi3, fmi_version, Causality, Fmu, ModelExchange, Slave, Type, Value, Variability, Version,
};

struct Args {
    fmu: String,
    cycles: usize,
    steps: usize,
    reload: bool,
    interface: Interface,
}

fn args() -> Result<Args, String> {
    let usage = "usage: fmu-cycles FMU [--cycles N] [--steps N] [--reload] [--interface cs|me]";
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let interface = cli::take_interface(&mut args, usage)?;
    let mut numbers = [("--cycles", 1000), ("--steps", 20)];
    let mut flags = [("--reload", false)];
    let fmu = cli::parse(args, usage, &mut numbers, &mut flags, false)?;
    let [(_, cycles), (_, steps)] = numbers;
    let [(_, reload)] = flags;
    Ok(Args {
        fmu,
        cycles,
        steps,
        reload,
        interface,
    })
}

/// The FMU's inputs and outputs by type.
struct Io {
    real_inputs: Vec<(u32, f64)>,
    /// Which of `real_inputs` are continuous (an ME master may set them in Continuous Time
    /// Mode; the others only in Event Mode).
    continuous: Vec<bool>,
    grasp: Option<u32>,
    real_outputs: Vec<u32>,
    integer_outputs: Vec<u32>,
    enumeration_outputs: Vec<u32>,
    boolean_outputs: Vec<u32>,
}

fn io(lib: &impl Fmu) -> Io {
    let mut io = Io {
        real_inputs: Vec::new(),
        continuous: Vec::new(),
        grasp: None,
        real_outputs: Vec::new(),
        integer_outputs: Vec::new(),
        enumeration_outputs: Vec::new(),
        boolean_outputs: Vec::new(),
    };
    for v in lib.variables() {
        match (v.causality, v.ty) {
            (Causality::Input, Type::Real) => {
                let start = match v.start {
                    Some(Value::Real(x)) => x,
                    _ => 0.0,
                };
                io.real_inputs.push((v.vr, start));
                io.continuous.push(v.variability == Variability::Continuous);
            }
            (Causality::Input, Type::Boolean) if v.name == "grasp" => io.grasp = Some(v.vr),
            (Causality::Output, Type::Real) => io.real_outputs.push(v.vr),
            (Causality::Output, Type::Integer) => io.integer_outputs.push(v.vr),
            (Causality::Output, Type::Enumeration) => io.enumeration_outputs.push(v.vr),
            (Causality::Output, Type::Boolean) => io.boolean_outputs.push(v.vr),
            _ => {}
        }
    }
    io
}

const H: f64 = 1e-3;

/// Reads every output back into `outputs` (the Reals) and fresh vectors (the others).
fn read_outputs(inst: &mut impl Slave, io: &Io, outputs: &mut [f64]) -> Result<(), Box<dyn Error>> {
    inst.get_real_into(&io.real_outputs, outputs)?;
    inst.get_integer(&io.integer_outputs)?;
    inst.get_enumeration(&io.enumeration_outputs)?;
    inst.get_boolean(&io.boolean_outputs)?;
    Ok(())
}

/// The FMU-state calls once each: a state got, updated, serialized, deserialized into a copy,
/// the copy set, both freed.
fn state_round_trip(inst: &mut impl Slave) -> Result<(), Box<dyn Error>> {
    let state = inst.get_fmu_state()?;
    inst.update_fmu_state(&state)?;
    let bytes = inst.serialize_fmu_state(&state)?;
    let copy = inst.deserialize_fmu_state(&bytes)?;
    inst.set_fmu_state(&copy)?;
    inst.free_fmu_state(state)?;
    inst.free_fmu_state(copy)?;
    Ok(())
}

/// `steps` communication steps from `t`: inputs near their start values, outputs read back.
fn run(
    inst: &mut impl Slave,
    io: &Io,
    t: &mut f64,
    steps: usize,
    grasp_at: usize,
) -> Result<(), Box<dyn Error>> {
    let vrs: Vec<u32> = io.real_inputs.iter().map(|v| v.0).collect();
    let mut outputs = vec![0.0; io.real_outputs.len()];
    for k in 0..steps {
        read_outputs(inst, io, &mut outputs)?;
        let values: Vec<f64> = io
            .real_inputs
            .iter()
            .map(|(_, start)| start + 1e-3 * (k as f64).sin())
            .collect();
        inst.set_real(&vrs, &values)?;
        if let Some(g) = io.grasp {
            inst.set_boolean(&[g], &[k >= grasp_at])?;
        }
        inst.do_step(*t, H)?;
        *t += H;
    }
    Ok(())
}

/// One life cycle; returns the number of messages the FMU logged.
fn cycle<L: Fmu>(lib: &L, io: &Io, i: usize, steps: usize) -> Result<u64, Box<dyn Error>> {
    let mut inst = lib.instantiate(&format!("cycle{i}"))?;
    if i % 2 == 1 {
        inst.set_debug_logging(true, &[])?;
    }
    inst.enter_initialization(0.0, None)?;
    inst.exit_initialization_mode()?;
    let mut t = 0.0;
    run(&mut inst, io, &mut t, steps, steps / 2)?;

    // Refused calls: an unknown value reference, a step from the wrong time.
    if inst.get_real(&[u32::MAX]).is_ok() || inst.do_step(t + 1.0, H).is_ok() {
        return Err("a call that must be refused succeeded".into());
    }

    state_round_trip(&mut inst)?;
    run(&mut inst, io, &mut t, 2, 0)?;

    inst.reset()?;
    inst.initialize(0.0, Some(1.0))?;
    let mut t = 0.0;
    run(&mut inst, io, &mut t, steps / 4, 0)?;
    inst.terminate()?;
    let messages = inst.environment().count();
    drop(inst);
    Ok(messages)
}

/// `steps` Euler steps of an ME instance from where `euler` is: continuous inputs near their
/// start values set in Continuous Time Mode, the others and `grasp` (from `grasp_at` on) in an
/// Event Mode the host enters when they change, outputs read back.
fn me_run(
    inst: &mut impl ModelExchange,
    euler: &mut Euler,
    io: &Io,
    steps: usize,
    grasp_at: usize,
) -> Result<(), Box<dyn Error>> {
    let mut outputs = vec![0.0; io.real_outputs.len()];
    let split = |continuous: bool, k: usize| -> (Vec<u32>, Vec<f64>) {
        io.real_inputs
            .iter()
            .zip(&io.continuous)
            .filter(|(_, c)| **c == continuous)
            .map(|((vr, start), _)| (*vr, start + 1e-3 * (k as f64).sin()))
            .unzip()
    };
    for k in 0..steps {
        read_outputs(inst, io, &mut outputs)?;
        let (vrs, values) = split(true, k);
        inst.set_real(&vrs, &values)?;
        if k == 0 || k == grasp_at {
            let (vrs, values) = split(false, k);
            euler.event(inst, |i| {
                i.set_real(&vrs, &values)?;
                match io.grasp {
                    Some(g) => i.set_boolean(&[g], &[k >= grasp_at]),
                    None => Ok(()),
                }
            })?;
        }
        euler.step(inst, H)?;
    }
    Ok(())
}

/// One Model Exchange life cycle; returns the number of messages the FMU logged.
fn me_cycle<L: Fmu>(lib: &L, io: &Io, i: usize, steps: usize) -> Result<u64, Box<dyn Error>> {
    let mut inst = lib.instantiate_model_exchange(&format!("me-cycle{i}"))?;
    if i % 2 == 1 {
        inst.set_debug_logging(true, &[])?;
    }
    let mut euler = Euler::initialize(&mut inst, 0.0, None)?;
    me_run(&mut inst, &mut euler, io, steps, steps / 2)?;

    // Refused calls: an unknown value reference, one state too many, a step of Co-Simulation.
    let too_many = vec![0.0; euler.x.len() + 1];
    if inst.get_real(&[u32::MAX]).is_ok()
        || inst.set_continuous_states(&too_many).is_ok()
        || inst.do_step(euler.time, H).is_ok()
    {
        return Err("a call that must be refused succeeded".into());
    }

    state_round_trip(&mut inst)?;
    euler.read_back(&mut inst)?;
    me_run(&mut inst, &mut euler, io, 2, 0)?;

    inst.reset()?;
    let mut euler = Euler::initialize(&mut inst, 0.0, Some(1.0))?;
    me_run(&mut inst, &mut euler, io, steps / 4, 0)?;
    inst.terminate()?;
    let messages = inst.environment().count();
    drop(inst);
    Ok(messages)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = args()?;
    match fmi_version(&args.fmu)? {
        Version::Fmi2 => cycles::<fmi2::Library>(&args),
        Version::Fmi3 => cycles::<fmi3::Library>(&args),
    }
}

fn cycles<L: Fmu>(args: &Args) -> Result<(), Box<dyn Error>> {
    let path = Path::new(&args.fmu);
    let lib = L::load_resident(path)?;
    let io = io(&lib);
    let start = std::time::Instant::now();
    let mut messages = 0;
    let one = match args.interface {
        Interface::CoSimulation => cycle::<L>,
        Interface::ModelExchange => me_cycle::<L>,
    };
    for i in 0..args.cycles {
        let result = if args.reload {
            L::load(path)
                .map_err(Box::from)
                .and_then(|fresh| one(&fresh, &io, i, args.steps))
        } else {
            one(&lib, &io, i, args.steps)
        };
        messages += result.map_err(|e| format!("cycle {i}: {e}"))?;
    }
    println!(
        "{}{}: {} cycles{} of {} + {} steps, {messages} messages logged, in {:.1} s",
        lib.model_name(),
        match args.interface {
            Interface::CoSimulation => "",
            Interface::ModelExchange => " as Model Exchange",
        },
        args.cycles,
        if args.reload {
            ", each with its own load of the library,"
        } else {
            ""
        },
        args.steps + 2,
        args.steps / 4,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
