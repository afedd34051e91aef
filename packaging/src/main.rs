//! `cargo run --release -p packaging`: builds the FMUs' shared libraries in release mode, for
//! every platform of facts.toml's `[[platforms]]` (x86-64 Linux, x86-64 Windows, and macOS as
//! one universal x86_64 + arm64 library), and writes `target/fmu/<modelIdentifier>.fmu` for each,
//! with its modelDescription.xml (generated from the model's variable table), one library per
//! platform in `binaries/<platform>/`, `documentation/index.html` and `documentation/licenses/`
//! (the licence texts of the FMU and of every crate in its library, see [`licenses`]), and
//! `target/fmu/DualArm.ssp` with the two wired together.
//!
//! This binary links the model crates (for their variable tables) but none of the `cdylib`
//! export crates, so no `fmi2*` symbol is defined twice. It is also the linker of every target
//! (see [`link`]).
//!
//! Options: `--platforms LIST` builds only the platforms named (comma-separated folder names,
//! say `linux64,win64`); a platform that cannot be built stops the build with what is missing,
//! never a thinner FMU than asked for. `--no-build` packages the libraries already built;
//! `--out DIR` writes elsewhere; `--idle` builds the benchmarks' idle FMUs instead (the export
//! crates' `idle` feature: every FMI call as usual, but fmi2DoStep computes nothing; by default
//! with the library of the machine's own platform only) into a
//! target directory of their own, `<target>/idle`, and writes them to `<target>/fmu-idle` (or
//! `--out DIR`, never the normal FMU folder). Every library is checked for
//! `fmi2::instance::IDLE_MARKER` before it is packaged, so an idle library never becomes a normal
//! FMU (say, after a build with `--all-features` and `--no-build`), nor the other way round.
//! `--print-targets` prints the Rust targets of the chosen platforms, one per line (the scripts
//! install them with rustup).
//!
//! The Linux library is linked against the symbol versions of glibc 2.17 (those of
//! manylinux2014, and the oldest glibc Rust supports), so that the FMUs load on any x86-64 Linux
//! with glibc 2.17 or newer, not only on systems as new as the build machine: a plain `cargo
//! build` binds to the build machine's glibc (on glibc 2.33 or newer, Rust's std then needs
//! GLIBC_2.33), and the FMU would fail to load on, say, RHEL 8 or Ubuntu 20.04. `--host-glibc`
//! links it with the build machine's linker and glibc instead (the FMUs then need that glibc).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use compile::{Build, Link};
use facts::Platform;
use fmi2::description::{documentation_html, model_description_xml};
use fmi2::Model;

mod compile;
mod darwin;
mod licenses;
mod link;
mod ssp;
mod zig;

/// One FMU to package: its export crate (name and folder), the name of the library that crate
/// builds (`[lib] name`), and the model.
pub struct Target {
    package: &'static str,
    dir: &'static str,
    library: &'static str,
    identifier: &'static str,
    xml: fn() -> Result<String, String>,
    documentation: fn() -> String,
}

pub fn targets() -> Vec<Target> {
    vec![
        Target {
            package: "fmu-plant-export",
            dir: "fmu-plant/export",
            library: "dual_arm_plant",
            identifier: fmu_plant::Plant::INFO.model_identifier,
            xml: model_description_xml::<fmu_plant::Plant>,
            documentation: documentation_html::<fmu_plant::Plant>,
        },
        Target {
            package: "fmu-controller-export",
            dir: "fmu-controller/export",
            library: "dual_arm_controller",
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

/// The platforms of a `--platforms` list (folder names, comma-separated).
fn parse_platforms(list: &str) -> Result<Vec<&'static Platform>, String> {
    let known = || {
        facts::PLATFORMS
            .iter()
            .map(|p| p.folder)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut chosen: Vec<&'static Platform> = Vec::new();
    for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        let platform = facts::platform(name)
            .ok_or_else(|| format!("--platforms: unknown platform {name:?} (known: {})", known()))?;
        if !chosen.contains(&platform) {
            chosen.push(platform);
        }
    }
    if chosen.is_empty() {
        return Err(format!("--platforms needs at least one of {}", known()));
    }
    Ok(chosen)
}

fn run() -> Result<(), String> {
    let root = workspace_root();
    let mut build_first = true;
    let mut idle = false;
    let mut host_glibc = false;
    let mut print_targets = false;
    let mut out = None;
    let mut platforms: Option<Vec<&'static Platform>> = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--no-build" => build_first = false,
            "--idle" => idle = true,
            "--host-glibc" => host_glibc = true,
            "--print-targets" => print_targets = true,
            "--out" => out = Some(args.next().map(PathBuf::from).ok_or("--out needs a directory")?),
            "--platforms" => {
                platforms = Some(parse_platforms(&args.next().ok_or("--platforms needs a list")?)?)
            }
            "--write-licenses" => {
                let crates: Vec<(&str, &str)> = targets().iter().map(|t| (t.dir, t.identifier)).collect();
                return licenses::write_notices(&root, &crates);
            }
            "-h" | "--help" => {
                println!(
                    "usage: packaging [--platforms LIST] [--no-build] [--idle] [--host-glibc] [--out DIR]\n       \
                     packaging [--platforms LIST] --print-targets   (the Rust targets, one per line)\n       \
                     packaging --write-licenses   (the licence notices, with cargo-about)\n\
                     platforms: {}",
                    facts::PLATFORMS.iter().map(|p| p.folder).collect::<Vec<_>>().join(", ")
                );
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    // The idle FMUs time a master on this machine: by default only its platform's library.
    let platforms = match platforms {
        Some(chosen) => chosen,
        None if idle => facts::platform(facts::THIS_PLATFORM).into_iter().collect(),
        None => facts::PLATFORMS.iter().collect(),
    };
    if platforms.is_empty() {
        return Err(format!(
            "--idle: no platform {} in facts.toml: name one with --platforms",
            facts::THIS_PLATFORM
        ));
    }
    if print_targets {
        for target in platforms.iter().flat_map(|p| p.targets) {
            println!("{}", target.triple);
        }
        return Ok(());
    }
    let normal_out = facts::fmu_dir();
    let out = out.unwrap_or_else(|| {
        if idle {
            facts::fmu_idle_dir()
        } else {
            normal_out.clone()
        }
    });
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    // Compared as canonical paths, so that no spelling of the normal folder slips through.
    let canonical = |p: &Path| std::fs::canonicalize(p).ok();
    if idle && canonical(&normal_out).is_some() && canonical(&out) == canonical(&normal_out) {
        return Err(format!(
            "--idle would overwrite the normal FMUs in {}: choose another --out",
            normal_out.display()
        ));
    }
    let targets = targets();
    let link = if host_glibc { Link::Host } else { Link::Zig };
    let build = Build {
        platforms: &platforms,
        idle,
        link,
    };
    if build_first {
        build.run(&root, &targets)?;
    }
    for t in &targets {
        let mut libraries = Vec::new();
        for platform in &platforms {
            let library = build.library(t, platform)?;
            check_idle(&library, idle, t.identifier, platform.folder)?;
            let name = format!(
                "binaries/{}/{}.{}",
                platform.folder, t.identifier, platform.extension
            );
            libraries.push((name, library));
        }
        let xml = (t.xml)()?;
        let fmu = out.join(format!("{}.fmu", t.identifier));
        let documentation = (t.documentation)();
        let licenses = licenses::files(&root, t.identifier)?;
        let mut entries = vec![("modelDescription.xml".into(), xml.as_bytes(), 0o644)];
        for (name, library) in &libraries {
            entries.push((name.clone(), library.as_slice(), 0o755));
        }
        entries.push(("documentation/index.html".into(), documentation.as_bytes(), 0o644));
        for (name, text) in &licenses {
            entries.push((name.clone(), text.as_slice(), 0o644));
        }
        write_zip(&fmu, &entries)?;
        println!("wrote {}", fmu.display());
    }
    if idle {
        // The idle FMUs are for timing a master only: no SSP archive of them.
        Ok(())
    } else {
        write_ssp(&out)
    }
}

/// Fails when a library is an idle build and a normal one is packaged, or the other way round.
fn check_idle(library: &[u8], idle: bool, identifier: &str, folder: &str) -> Result<(), String> {
    let marker = fmi2::instance::IDLE_MARKER.as_bytes();
    let built_idle = library.windows(marker.len()).any(|w| w == marker);
    if built_idle == idle {
        return Ok(());
    }
    let what = if built_idle {
        "an idle build, not to be packaged as a normal FMU (build again, without --no-build)"
    } else {
        "not an idle build"
    };
    Err(format!("the {folder} library of {identifier} is {what}"))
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
    if let Some(triple) = link::linking_for() {
        return link::run(&triple);
    }
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: {e}");
            ExitCode::FAILURE
        }
    }
}
