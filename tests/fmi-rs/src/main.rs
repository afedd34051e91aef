//! `fmi-rs-master [--fmi 2|3] [--fmu-dir DIR] [--law NAME] [--scale X] [--stop T] [--step H]
//! [--record paper|outputs]`: runs the dual-arm closed loop through the `fmi` crate and prints
//! the recorded signals as CSV on stdout.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use fmi_rs_master::{default_signals, run_closed_loop, Record, Recording, V2, V3};

const USAGE: &str = "usage: fmi-rs-master [--fmi 2|3] [--fmu-dir DIR] [--law NAME] [--scale X] [--stop T] [--step H] [--record paper|outputs]
  --fmi 2|3      the FMI version of the FMUs (default 2)
  --fmu-dir DIR  folder holding DualArmPlant.fmu and DualArmController.fmu of that version
                 (default: fmi2/ or fmi3/ of $DUALARM_FMU_DIR, else of target/fmu)
  --law NAME     the control law, an item of the controller's law: PID, SMC or SMC_sign
                 (default SMC)
  --scale X      Kp (PID) or Gamma (SMC, SMC_sign) relative to the paper's (default 1)
  --stop T       stop time, s (default 5)
  --step H       communication step, s (default 1e-4)
  --record WHAT  paper: the plant's angles, the controller's torques, errors and integrals
                 (default); outputs: every Real / Float64 output of the plant, then the
                 controller";

struct Options {
    fmi: u8,
    fmu_dir: Option<PathBuf>,
    law: String,
    scale: f64,
    stop: f64,
    step: f64,
    all_outputs: bool,
}

fn parse(mut args: impl Iterator<Item = String>) -> Result<Options, String> {
    let mut o = Options {
        fmi: 2,
        fmu_dir: None,
        law: "SMC".into(),
        scale: 1.0,
        stop: facts::PAPER_STOP_TIME,
        step: facts::PAPER_STEP,
        all_outputs: false,
    };
    while let Some(flag) = args.next() {
        if flag == "-h" || flag == "--help" {
            return Err(String::new());
        }
        let value = args.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--fmi" => {
                o.fmi = match value.as_str() {
                    "2" => 2,
                    "3" => 3,
                    _ => return Err(bad(&"must be 2 or 3")),
                }
            }
            "--fmu-dir" => o.fmu_dir = Some(PathBuf::from(&value)),
            "--record" => {
                o.all_outputs = match value.as_str() {
                    "paper" => false,
                    "outputs" => true,
                    _ => return Err(bad(&"must be paper or outputs")),
                }
            }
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
    let record = if o.all_outputs {
        Record::RealOutputs
    } else {
        Record::Signals(&signals)
    };
    let rec: Recording = if o.fmi == 2 {
        let dir = o.fmu_dir.clone().unwrap_or_else(|| facts::fmu_dir(&facts::FMI2));
        run_closed_loop::<V2>(&dir, &o.law, o.scale, o.stop, o.step, record)?
    } else {
        let dir = o.fmu_dir.clone().unwrap_or_else(|| facts::fmu_dir(&facts::FMI3));
        run_closed_loop::<V3>(&dir, &o.law, o.scale, o.stop, o.step, record)?
    };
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
