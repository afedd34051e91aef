//! `cargo run --release -p packaging`: builds the FMUs' shared libraries in release mode and
//! writes `target/fmu/<modelIdentifier>.fmu` for each, with its modelDescription.xml (generated
//! from the model's variable table), `binaries/linux64/<modelIdentifier>.so` and
//! `documentation/index.html`, and `target/fmu/DualArm.ssp` with the two wired together.
//!
//! This binary links the model crates (for their variable tables) but none of the `cdylib`
//! export crates, so no `fmi2*` symbol is defined twice.
//!
//! Options: `--no-build` packages the libraries already built; `--out DIR` writes elsewhere.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use fmi2::description::{documentation_html, model_description_xml};
use fmi2::Model;

mod ssp;

/// One FMU to package: its export crate, the library that crate builds, and the model.
struct Target {
    package: &'static str,
    library: &'static str,
    identifier: &'static str,
    xml: fn() -> Result<String, String>,
    documentation: fn() -> String,
}

fn targets() -> Vec<Target> {
    vec![
        Target {
            package: "fmu-plant-export",
            library: "libdual_arm_plant.so",
            identifier: fmu_plant::Plant::INFO.model_identifier,
            xml: model_description_xml::<fmu_plant::Plant>,
            documentation: documentation_html::<fmu_plant::Plant>,
        },
        Target {
            package: "fmu-controller-export",
            library: "libdual_arm_controller.so",
            identifier: fmu_controller::Controller::INFO.model_identifier,
            xml: model_description_xml::<fmu_controller::Controller>,
            documentation: documentation_html::<fmu_controller::Controller>,
        },
    ]
}

fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent().unwrap_or(here).to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn build(root: &Path, targets: &[Target]) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["build", "--release"]);
    for t in targets {
        cmd.args(["-p", t.package]);
    }
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build failed ({status})"))
    }
}

/// Writes a zip archive of (name, bytes, unix mode) entries. Entries carry a fixed timestamp
/// so that the same sources give the same archive.
fn write_zip(path: &Path, entries: &[(String, &[u8], u32)]) -> Result<(), String> {
    use zip::write::SimpleFileOptions;
    let file = std::fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(*mode))
            .map_err(|e| format!("{}: cannot add {name}: {e}", path.display()))?;
        zip.write_all(bytes)
            .map_err(|e| format!("{}: cannot write {name}: {e}", path.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {}: {e}", path.display()))?;
    Ok(())
}

fn run() -> Result<(), String> {
    let root = workspace_root();
    let mut build_first = true;
    let mut out = target_dir(&root).join("fmu");
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--no-build" => build_first = false,
            "--out" => out = args.next().map(PathBuf::from).ok_or("--out needs a directory")?,
            "-h" | "--help" => {
                println!("usage: packaging [--no-build] [--out DIR]");
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    let targets = targets();
    if build_first {
        build(&root, &targets)?;
    }
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let release = target_dir(&root).join("release");
    for t in &targets {
        let lib_path = release.join(t.library);
        let library =
            std::fs::read(&lib_path).map_err(|e| format!("cannot read {}: {e}", lib_path.display()))?;
        let xml = (t.xml)()?;
        let fmu = out.join(format!("{}.fmu", t.identifier));
        let documentation = (t.documentation)();
        write_zip(
            &fmu,
            &[
                ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
                (format!("binaries/linux64/{}.so", t.identifier), &library, 0o755),
                ("documentation/index.html".into(), documentation.as_bytes(), 0o644),
            ],
        )?;
        println!("wrote {}", fmu.display());
    }
    write_ssp(&out)
}

/// `DualArm.ssp` from the FMUs just written.
fn write_ssp(out: &Path) -> Result<(), String> {
    use fmu_controller::Controller;
    use fmu_plant::Plant;
    let ssd = ssp::system_structure::<Plant, Controller>()?;
    let read = |id: &str| {
        let p = out.join(format!("{id}.fmu"));
        std::fs::read(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))
    };
    let plant = read(Plant::INFO.model_identifier)?;
    let controller = read(Controller::INFO.model_identifier)?;
    let path = out.join("DualArm.ssp");
    write_zip(
        &path,
        &[
            ("SystemStructure.ssd".into(), ssd.as_bytes(), 0o644),
            (
                format!("resources/{}.fmu", Plant::INFO.model_identifier),
                &plant,
                0o644,
            ),
            (
                format!("resources/{}.fmu", Controller::INFO.model_identifier),
                &controller,
                0o644,
            ),
        ],
    )?;
    println!("wrote {}", path.display());
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: {e}");
            ExitCode::FAILURE
        }
    }
}
