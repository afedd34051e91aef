//! `fmu-me-run FMU --out FILE [--steps N] [--hold N]`: one FMU (FMI 2.0 or 3.0) alone as Model
//! Exchange, integrated by the host's explicit Euler at the paper's step (facts.toml) with its
//! events handled (`fmu_host::euler`), writing its continuous states and then every Real
//! (Float64) output after each step to FILE as little-endian f64, so that two platforms' runs
//! can be compared bit for bit.
//!
//! The inputs are a pure function of the step count: every `hold` steps (default 50) the host
//! raises an event and sets each Real input to its start value plus a small offset that cycles
//! through -3e-3..3e-3, and the plant's `grasp` closes at half the run, so the run crosses time
//! events, master events and the grasp's reset.

use std::error::Error;
use std::io::Write;
use std::path::Path;

use fmu_host::euler::Euler;
use fmu_host::{cli, fmi2, fmi3, fmi_version, Causality, Fmu, Slave, Type, Value, Version};

fn main() -> Result<(), Box<dyn Error>> {
    let usage = "usage: fmu-me-run FMU --out FILE [--steps N] [--hold N]";
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let out = cli::take_option(&mut args, "--out", usage)?.ok_or(usage)?;
    let default_steps = (facts::PAPER_STOP_TIME / facts::PAPER_STEP).round() as usize / 10;
    let mut numbers = [("--steps", default_steps), ("--hold", 50)];
    let fmu = cli::parse(args, usage, &mut numbers, &mut [], true)?;
    let [(_, steps), (_, hold)] = numbers;
    let (bytes, events) = match fmi_version(&fmu)? {
        Version::Fmi2 => run(&fmi2::Library::load(&fmu)?, steps, hold)?,
        Version::Fmi3 => run(&fmi3::Library::load(Path::new(&fmu))?, steps, hold)?,
    };
    std::fs::File::create(&out)?.write_all(&bytes)?;
    println!(
        "{steps} Euler steps as Model Exchange, {events} events, {} values written to {out}",
        bytes.len() / 8
    );
    Ok(())
}

/// The Real inputs with their start values, and the `grasp` input if there is one.
fn inputs(lib: &impl Fmu) -> (Vec<u32>, Vec<f64>, Option<u32>) {
    let (mut vrs, mut starts, mut grasp) = (Vec::new(), Vec::new(), None);
    for v in lib.variables() {
        match (v.causality, v.ty) {
            (Causality::Input, Type::Real) => {
                vrs.push(v.vr);
                starts.push(match v.start {
                    Some(Value::Real(x)) => x,
                    _ => 0.0,
                });
            }
            (Causality::Input, Type::Boolean) if v.name == "grasp" => grasp = Some(v.vr),
            _ => {}
        }
    }
    (vrs, starts, grasp)
}

fn run<L: Fmu>(lib: &L, steps: usize, hold: usize) -> Result<(Vec<u8>, usize), Box<dyn Error>> {
    let h = facts::PAPER_STEP;
    let (vrs, starts, grasp) = inputs(lib);
    let outs = lib.outputs(Type::Real);
    let mut inst = lib.instantiate_model_exchange("me-run")?;
    inst.enter_initialization(0.0, Some(steps as f64 * h))?;
    if let Some(g) = grasp {
        inst.set_boolean(&[g], &[false])?;
    }
    let mut euler = Euler::after_initialization(&mut inst, 0.0)?;
    let mut values = vec![0.0; outs.len()];
    let mut bytes = Vec::with_capacity(steps * (euler.x.len() + outs.len()) * 8);
    for k in 0..steps {
        let close = grasp.filter(|_| k == steps / 2);
        if k % hold == 0 || close.is_some() {
            let offset = 1e-3 * ((k / hold % 7) as f64 - 3.0);
            let u: Vec<f64> = starts.iter().map(|s| s + offset).collect();
            euler.event(&mut inst, |i| {
                i.set_real(&vrs, &u)?;
                match close {
                    Some(g) => i.set_boolean(&[g], &[true]),
                    None => Ok(()),
                }
            })?;
        }
        euler.step(&mut inst, h)?;
        inst.get_real_into(&outs, &mut values)?;
        for x in euler.x.iter().chain(&values) {
            bytes.extend_from_slice(&x.to_le_bytes());
        }
        if euler.terminated {
            return Err(format!("the FMU asked to terminate at t = {}", euler.time).into());
        }
    }
    inst.terminate()?;
    Ok((bytes, euler.events))
}
