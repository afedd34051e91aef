//! `fmu-closed-loop PLANT CONTROLLER --law NAME --out FILE [--steps N]`: the paper's closed loop
//! (default 5 s at its step, facts.toml) through the two FMUs' C ABI, FMI 2.0 or 3.0 (each
//! FMU's version read from its archive), writing every Real (Float64) output of the plant and
//! then of the controller after each step to FILE as little-endian f64, so that two platforms'
//! runs can be compared bit for bit. Both versions give the same outputs in the same order.

use std::error::Error;
use std::io::Write;
use std::path::Path;

use fmu_host::{closed_loop, fmi2, fmi3, fmi_version, Fmu, Version};

/// The loop on the plant of type `P` and the controller at `ctrl`, of the version it is.
fn with_plant<P: Fmu>(plant: &str, ctrl: &str, law: &str, steps: usize) -> Result<Vec<u8>, Box<dyn Error>> {
    let plant = P::load(Path::new(plant))?;
    match fmi_version(ctrl)? {
        Version::Fmi2 => run(&plant, &fmi2::Library::load(ctrl)?, law, steps),
        Version::Fmi3 => run(&plant, &fmi3::Library::load(ctrl)?, law, steps),
    }
}

fn run<P: Fmu, C: Fmu>(plant: &P, ctrl: &C, law: &str, steps: usize) -> Result<Vec<u8>, Box<dyn Error>> {
    let mut bytes = Vec::new();
    closed_loop::run(plant, ctrl, law, steps, facts::PAPER_STEP, |p, c| {
        for x in p.iter().chain(c) {
            bytes.extend_from_slice(&x.to_le_bytes());
        }
    })?;
    Ok(bytes)
}

fn main() -> Result<(), Box<dyn Error>> {
    let usage = "usage: fmu-closed-loop PLANT CONTROLLER --law NAME --out FILE [--steps N]";
    let mut args = std::env::args().skip(1);
    let (mut fmus, mut law, mut out) = (Vec::new(), None, None);
    let mut steps = (facts::PAPER_STOP_TIME / facts::PAPER_STEP).round() as usize;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--law" => law = args.next(),
            "--out" => out = args.next(),
            "--steps" => steps = args.next().and_then(|s| s.parse().ok()).ok_or(usage)?,
            "-h" | "--help" => return Err(usage.into()),
            _ if !arg.starts_with('-') => fmus.push(arg),
            _ => return Err(format!("unexpected argument {arg:?}; {usage}").into()),
        }
    }
    let ([plant, ctrl], Some(law), Some(out)) = (<[String; 2]>::try_from(fmus).map_err(|_| usage)?, law, out)
    else {
        return Err(usage.into());
    };
    let bytes = match fmi_version(&plant)? {
        Version::Fmi2 => with_plant::<fmi2::Library>(&plant, &ctrl, &law, steps)?,
        Version::Fmi3 => with_plant::<fmi3::Library>(&plant, &ctrl, &law, steps)?,
    };
    std::fs::File::create(&out)?.write_all(&bytes)?;
    println!(
        "{law}: {steps} steps, {} values written to {out}",
        bytes.len() / 8
    );
    Ok(())
}
