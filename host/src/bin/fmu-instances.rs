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

/// Initializes and steps `inst` to `steps * H` and returns its Real outputs (as bits).
fn advance(inst: &mut impl Slave, outs: &[u32], steps: usize) -> Result<Vec<u64>, Box<dyn Error>> {
    inst.initialize(0.0, None)?;
    for k in 0..steps {
        inst.do_step(k as f64 * H, H)?;
    }
    Ok(inst.get_real(outs)?.iter().map(|x| x.to_bits()).collect())
}

/// As [`advance`] for an ME instance: initialized and `steps` Euler steps, its states and Real
/// outputs (as bits), and the Euler loop to go on with.
fn me_advance(
    inst: &mut impl ModelExchange,
    outs: &[u32],
    steps: usize,
) -> Result<(Vec<u64>, Euler), Box<dyn Error>> {
    let mut euler = Euler::initialize(inst, 0.0, None)?;
    for _ in 0..steps {
        euler.step(inst, H)?;
    }
    let y = inst.get_real(outs)?;
    Ok((euler.x.iter().chain(&y).map(|x| x.to_bits()).collect(), euler))
}

fn main() -> Result<(), Box<dyn Error>> {
    let (fmu, count, steps, interface) = args()?;
    match (fmi_version(&fmu)?, interface) {
        (Version::Fmi2, Interface::CoSimulation) => instances::<fmi2::Library>(&fmu, count, steps),
        (Version::Fmi3, Interface::CoSimulation) => instances::<fmi3::Library>(&fmu, count, steps),
        (Version::Fmi2, Interface::ModelExchange) => me_instances::<fmi2::Library>(&fmu, count, steps),
        (Version::Fmi3, Interface::ModelExchange) => me_instances::<fmi3::Library>(&fmu, count, steps),
    }
}

/// [`instances`] as Model Exchange.
fn me_instances<L: Fmu>(fmu: &str, count: usize, steps: usize) -> Result<(), Box<dyn Error>> {
    let lib = L::load(Path::new(fmu))?;
    let outs = lib.outputs(Type::Real);
    let mut lone = lib.instantiate_model_exchange("lone")?;
    let (expected, _) = me_advance(&mut lone, &outs, steps)?;
    let state = lone.get_fmu_state()?;
    let state_size = lone.serialize_fmu_state(&state)?.len();
    lone.free_fmu_state(state)?;
    drop(lone);

    let before = rss()?;
    let mut instances = Vec::with_capacity(count);
    for i in 0..count {
        instances.push(lib.instantiate_model_exchange(&format!("instance{i}"))?);
    }
    let mut loops = Vec::with_capacity(count);
    for inst in &mut instances {
        loops.push(me_advance(inst, &outs, steps)?);
    }
    // One more step for every instance while all are alive: none disturbs another.
    for (inst, (_, euler)) in instances.iter_mut().zip(&mut loops) {
        euler.step(inst, H)?;
    }
    let after = rss()?;
    if let Some(i) = loops.iter().position(|(r, _)| *r != expected) {
        return Err(format!("ME instance {i} differs from the lone instance").into());
    }
    report(
        lib.model_name(),
        " as Model Exchange",
        count,
        steps,
        before,
        after,
        state_size,
    );
    Ok(())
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

fn instances<L: Fmu>(fmu: &str, count: usize, steps: usize) -> Result<(), Box<dyn Error>> {
    let lib = L::load(Path::new(fmu))?;
    let outs = lib.outputs(Type::Real);

    // The lone instance first, so that one-time allocations (the FMU's tables, the allocator's
    // arenas) are in the "before" figure.
    let mut lone = lib.instantiate("lone")?;
    let expected = advance(&mut lone, &outs, steps)?;
    let state = lone.get_fmu_state()?;
    let state_size = lone.serialize_fmu_state(&state)?.len();
    lone.free_fmu_state(state)?;
    drop(lone);

    let before = rss()?;
    let mut instances = Vec::with_capacity(count);
    for i in 0..count {
        instances.push(lib.instantiate(&format!("instance{i}"))?);
    }
    let mut results = Vec::with_capacity(count);
    for inst in &mut instances {
        results.push(advance(inst, &outs, steps)?);
    }
    // One more step for every instance while all are alive: none disturbs another.
    for inst in &mut instances {
        inst.do_step(steps as f64 * H, H)?;
    }
    let after = rss()?;
    if let Some(i) = results.iter().position(|r| *r != expected) {
        return Err(format!("instance {i} differs from the lone instance").into());
    }
    report(lib.model_name(), "", count, steps, before, after, state_size);
    Ok(())
}
