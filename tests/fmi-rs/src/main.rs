//! `fmi-rs-master [--fmu-dir DIR] [--law NAME] [--scale X] [--stop T] [--step H]`: runs the dual-arm
//! closed loop through the `fmi` crate and prints the recorded signals as CSV on stdout.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use fmi_rs_master::{default_signals, run_closed_loop};

const USAGE: &str = "usage: fmi-rs-master [--fmu-dir DIR] [--law NAME] [--scale X] [--stop T] [--step H]
  --fmu-dir DIR  folder holding DualArmPlant.fmu and DualArmController.fmu
                 (default: $DUALARM_FMU_DIR, else target/fmu)
  --law NAME     the control law, an item of the controller's law: PID, SMC or SMC_sign
                 (default SMC)
  --scale X      Kp (PID) or Gamma (SMC, SMC_sign) relative to the paper's (default 1)
  --stop T       stop time, s (default 5)
  --step H       communication step, s (default 1e-4)";

struct Options {
    fmu_dir: PathBuf,
    law: String,
    scale: f64,
    stop: f64,
    step: f64,
}

fn parse(mut args: impl Iterator<Item = String>) -> Result<Options, String> {
    let mut o = Options {
        fmu_dir: facts::fmu_dir(),
        law: "SMC".into(),
        scale: 1.0,
        stop: facts::PAPER_STOP_TIME,
        step: facts::PAPER_STEP,
    };
    while let Some(flag) = args.next() {
        if flag == "-h" || flag == "--help" {
            return Err(String::new());
        }
        let value = args.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--fmu-dir" => o.fmu_dir = PathBuf::from(&value),
            "--law" => o.law = value,
            "--scale" => o.scale = value.parse().map_err(|e| bad(&e))?,
            "--stop" => o.stop = value.parse().map_err(|e| bad(&e))?,
            "--step" => o.step = value.parse().map_err(|e| bad(&e))?,
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    Ok(o)
}

fn main() -> ExitCode {
    let o = match parse(std::env::args().skip(1)) {
        Ok(o) => o,
        Err(msg) => {
            if !msg.is_empty() {
                eprintln!("fmi-rs-master: {msg}");
            }
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&o) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmi-rs-master: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(o: &Options) -> Result<(), Box<dyn std::error::Error>> {
    let signals = default_signals();
    let rec = run_closed_loop(&o.fmu_dir, &o.law, o.scale, o.stop, o.step, &signals)?;
    let mut out = BufWriter::new(std::io::stdout().lock());
    writeln!(out, "time,{}", rec.names.join(","))?;
    // `{:e}` prints the shortest digits that parse back to the same f64.
    for (t, row) in rec.time.iter().zip(&rec.values) {
        write!(out, "{t:e}")?;
        for v in row {
            write!(out, ",{v:e}")?;
        }
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}
