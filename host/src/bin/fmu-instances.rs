//! `fmu-instances FMU [--count N] [--steps N] [--interface cs|me]`: keeps N (default 1000)
//! instances of one FMU (FMI 2.0 or 3.0) alive at once in this process, each initialized and
//! stepped a few times, checks that they all give the results of a lone instance, and reports
//! the memory per instance (resident set from /proc/self/statm before and after, divided by N)
//! and the size of one serialized state. With `--interface me` they are Model Exchange
//! instances, stepped by the host's Euler (`fmu_host::euler`), and their states and outputs are
//! compared.

use std::error::Error;

use std::path::Path;

use fmu_host::cli::{self, Interface};
use fmu_host::euler::Euler;
use fmu_host::{fmi2, fmi3, fmi_version, Fmu, ModelExchange, Slave, Type, Version};

fn args() -> Result<(String, usize, usize, Interface), String> {
    let usage = "usage: fmu-instances FMU [--count N] [--steps N] [--interface cs|me]";
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let interface = cli::take_interface(&mut args, usage)?;
    let mut numbers = [("--count", 1000), ("--steps", 5)];
    let fmu = cli::parse(args, usage, &mut numbers, &mut [], true)?;
    let [(_, count), (_, steps)] = numbers;
    Ok((fmu, count, steps, interface))
}

/// Resident set size of this process, bytes (Linux; elsewhere not measured).
#[cfg(not(target_os = "linux"))]
fn rss() -> Result<u64, Box<dyn Error>> {
    Ok(0)
}

/// Resident set size of this process, bytes.
#[cfg(target_os = "linux")]
fn rss() -> Result<u64, Box<dyn Error>> {
    let statm = std::fs::read_to_string("/proc/self/statm")?;
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .ok_or("/proc/self/statm has no resident field")?
        .parse()?;
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    Ok(pages * u64::try_from(page).unwrap_or(4096))
}

const H: f64 = 1e-3;

/// Initializes `inst` and advances it `steps` steps of `H` in `interface`: its results as bits
/// (Co-Simulation: its Real outputs after `do_step`s; Model Exchange: its states and Real
/// outputs after Euler steps) and, for Model Exchange, the Euler loop to go on with.
fn advance<I: ModelExchange>(
    inst: &mut I,
    interface: Interface,
    outs: &[u32],
    steps: usize,
) -> Result<(Vec<u64>, Option<Euler>), Box<dyn Error>> {
    let (x, euler) = match interface {
        Interface::CoSimulation => {
            inst.initialize(0.0, None)?;
            for k in 0..steps {
                inst.do_step(k as f64 * H, H)?;
            }
            (Vec::new(), None)
        }
        Interface::ModelExchange => {
            let mut euler = Euler::initialize(inst, 0.0, None)?;
            for _ in 0..steps {
                euler.step(inst, H)?;
            }
            (euler.x.clone(), Some(euler))
        }
    };
    let y = inst.get_real(outs)?;
    Ok((x.iter().chain(&y).map(|x| x.to_bits()).collect(), euler))
}

/// One more step of `H` after `steps` of them: by the Euler loop of Model Exchange, if there is
/// one, else `do_step`.
fn one_more<I: ModelExchange>(
    inst: &mut I,
    euler: Option<&mut Euler>,
    steps: usize,
) -> Result<(), Box<dyn Error>> {
    match euler {
        Some(euler) => {
            euler.step(inst, H)?;
        }
        None => inst.do_step(steps as f64 * H, H)?,
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let (fmu, count, steps, interface) = args()?;
    match fmi_version(&fmu)? {
        Version::Fmi2 => instances::<fmi2::Library>(&fmu, count, steps, interface),
        Version::Fmi3 => instances::<fmi3::Library>(&fmu, count, steps, interface),
    }
}

fn report(
    model: &str,
    interface: &str,
    count: usize,
    steps: usize,
    before: u64,
    after: u64,
    state_size: usize,
) {
    let per_instance = after.saturating_sub(before) as f64 / count as f64;
    println!(
        "{model}{interface}: {count} instances alive, each initialized and stepped {} times, all equal to a lone instance",
        steps + 1
    );
    println!(
        "resident set {:.1} MiB before, {:.1} MiB after: {:.0} bytes ({:.1} KiB) per instance",
        before as f64 / 1048576.0,
        after as f64 / 1048576.0,
        per_instance,
        per_instance / 1024.0
    );
    println!("serialized FMU state: {state_size} bytes");
}

fn instances<L: Fmu>(
    fmu: &str,
    count: usize,
    steps: usize,
    interface: Interface,
) -> Result<(), Box<dyn Error>> {
    let lib = L::load(Path::new(fmu))?;
    let outs = lib.outputs(Type::Real);
    let instantiate = |name: &str| match interface {
        Interface::CoSimulation => lib.instantiate(name),
        Interface::ModelExchange => lib.instantiate_model_exchange(name),
    };
    let (what, suffix) = match interface {
        Interface::CoSimulation => ("instance", ""),
        Interface::ModelExchange => ("ME instance", " as Model Exchange"),
    };

    // The lone instance first, so that one-time allocations (the FMU's tables, the allocator's
    // arenas) are in the "before" figure.
    let mut lone = instantiate("lone")?;
    let (expected, _) = advance(&mut lone, interface, &outs, steps)?;
    let state = lone.get_fmu_state()?;
    let state_size = lone.serialize_fmu_state(&state)?.len();
    lone.free_fmu_state(state)?;
    drop(lone);

    let before = rss()?;
    let mut instances = Vec::with_capacity(count);
    for i in 0..count {
        instances.push(instantiate(&format!("instance{i}"))?);
    }
    let mut results = Vec::with_capacity(count);
    for inst in &mut instances {
        results.push(advance(inst, interface, &outs, steps)?);
    }
    // One more step for every instance while all are alive: none disturbs another.
    for (inst, (_, euler)) in instances.iter_mut().zip(&mut results) {
        one_more(inst, euler.as_mut(), steps)?;
    }
    let after = rss()?;
    if let Some(i) = results.iter().position(|(r, _)| *r != expected) {
        return Err(format!("{what} {i} differs from the lone instance").into());
    }
    report(lib.model_name(), suffix, count, steps, before, after, state_size);
    Ok(())
}
