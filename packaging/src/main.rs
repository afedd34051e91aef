//! `cargo run --release -p packaging`: builds the FMUs' shared libraries in release mode and
//! writes `target/fmu/<modelIdentifier>.fmu` for each, with its modelDescription.xml (generated
//! from the model's variable table), `binaries/linux64/<modelIdentifier>.so`,
//! `documentation/index.html` and `documentation/licenses/` (the licence texts of the FMU and of
//! every crate in its library, see [`licenses`]; cargo-about writes them, so it must be
//! installed), and `target/fmu/DualArm.ssp` with the two wired together.
//!
//! This binary links the model crates (for their variable tables) but none of the `cdylib`
//! export crates, so no `fmi2*` symbol is defined twice.
//!
//! Options: `--no-build` packages the libraries already built; `--out DIR` writes elsewhere;
//! `--idle` builds the benchmarks' idle FMUs instead (the export crates' `idle` feature: every
//! FMI call as usual, but fmi2DoStep computes nothing) into a target directory of their own,
//! `<target>/idle`, and writes them to `<target>/fmu-idle` (or `--out DIR`, never the normal
//! FMU folder). Every library is checked for `fmi2::instance::IDLE_MARKER` before it is packaged,
//! so an idle library never becomes a normal FMU (say, after a build with `--all-features` and
//! `--no-build`), nor the other way round.
//!
//! The libraries are linked against the symbol versions of glibc 2.17 (those of manylinux2014,
//! and the oldest glibc Rust supports), so that the FMUs load on any x86-64 Linux with glibc 2.17
//! or newer, not only on systems as new as the build machine: a plain `cargo build` binds to the
//! build machine's glibc (on glibc 2.33 or newer, Rust's std then needs GLIBC_2.33), and the FMU
//! would fail to load on, say, RHEL 8 or Ubuntu 20.04. The link goes through `cargo zigbuild` (cargo-zigbuild and the
//! zig toolchain, both from PyPI, which `scripts/env.sh` installs into `.venv`); packaging looks
//! for `cargo-zigbuild` in `$CARGO_ZIGBUILD`, on `PATH` and in the project's virtual environment.
//! `--host-glibc` links with the build machine's glibc instead (the FMUs then need that glibc).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use fmi2::description::{documentation_html, model_description_xml};
use fmi2::Model;

mod licenses;
mod ssp;

/// One FMU to package: its export crate (name and folder), the library that crate builds, and
/// the model.
struct Target {
    package: &'static str,
    dir: &'static str,
    library: &'static str,
    identifier: &'static str,
    xml: fn() -> Result<String, String>,
    documentation: fn() -> String,
}

fn targets() -> Vec<Target> {
    vec![
        Target {
            package: "fmu-plant-export",
            dir: "fmu-plant/export",
            library: "libdual_arm_plant.so",
            identifier: fmu_plant::Plant::INFO.model_identifier,
            xml: model_description_xml::<fmu_plant::Plant>,
            documentation: documentation_html::<fmu_plant::Plant>,
        },
        Target {
            package: "fmu-controller-export",
            dir: "fmu-controller/export",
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

/// The target whose libraries are packaged: x86-64 Linux, glibc 2.17's symbol versions.
const TRIPLE: &str = "x86_64-unknown-linux-gnu";
const GLIBC: &str = "2.17";

/// How the libraries are linked.
#[derive(Clone, Copy)]
enum Link {
    /// Through `cargo zigbuild`, against glibc [`GLIBC`].
    Zig,
    /// With the build machine's linker and glibc.
    Host,
}

/// `cargo-zigbuild`: `$CARGO_ZIGBUILD`, else on `PATH`, else in the project's virtual
/// environment (`$DUALARM_VENV`, default `.venv`), as the scripts create it.
fn find_zigbuild(root: &Path) -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("CARGO_ZIGBUILD") {
        return Ok(PathBuf::from(path));
    }
    let venv = std::env::var_os("DUALARM_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv"));
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([venv.join("bin")])
        .map(|dir| dir.join("cargo-zigbuild"))
        .find(|candidate| candidate.is_file())
        .ok_or_else(|| {
            format!(
                "cargo-zigbuild not found (on PATH, in $CARGO_ZIGBUILD or in {}): it links the FMU \
                 libraries against glibc {GLIBC} so that they load on older Linux systems too. \
                 Install it with `{}/bin/pip install -r requirements.txt` (scripts/run.sh and \
                 scripts/test.sh do), or pass --host-glibc to link against this machine's glibc",
                venv.display(),
                venv.display()
            )
        })
}

/// The target directory of a build: the normal build's is the workspace's, the idle build's
/// `<target>/idle`.
fn build_dir(idle: bool) -> PathBuf {
    let target = facts::target_dir();
    if idle {
        target.join("idle")
    } else {
        target
    }
}

/// Where the libraries of a build are: `release` in its target directory, below the target
/// triple's folder for the build through `cargo zigbuild`.
fn release_dir(idle: bool, link: Link) -> PathBuf {
    match link {
        Link::Zig => build_dir(idle).join(TRIPLE).join("release"),
        Link::Host => build_dir(idle).join("release"),
    }
}

fn build(root: &Path, targets: &[Target], idle: bool, link: Link) -> Result<(), String> {
    let mut cmd = match link {
        Link::Zig => {
            let zigbuild = find_zigbuild(root)?;
            let mut cmd = Command::new(&zigbuild);
            cmd.args(["zigbuild", "--release", "--target", &format!("{TRIPLE}.{GLIBC}")]);
            // cargo-zigbuild runs zig as `python3 -m ziglang` when zig itself is not on PATH:
            // the directory it is installed in (a virtual environment's bin) comes first.
            if let Some(dir) = zigbuild.parent() {
                let path = std::env::var_os("PATH").unwrap_or_default();
                let dirs = std::iter::once(dir.to_path_buf()).chain(std::env::split_paths(&path));
                let joined = std::env::join_paths(dirs).map_err(|e| format!("cannot set PATH: {e}"))?;
                cmd.env("PATH", joined);
            }
            cmd
        }
        Link::Host => {
            let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
            let mut cmd = Command::new(cargo);
            cmd.args(["build", "--release"]);
            cmd
        }
    };
    cmd.current_dir(root);
    for t in targets {
        cmd.args(["-p", t.package]);
    }
    if idle {
        let features: Vec<String> = targets.iter().map(|t| format!("{}/idle", t.package)).collect();
        cmd.arg("--features").arg(features.join(","));
        cmd.arg("--target-dir").arg(build_dir(true));
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("the build failed ({status})"))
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
    let mut idle = false;
    let mut host_glibc = false;
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--no-build" => build_first = false,
            "--idle" => idle = true,
            "--host-glibc" => host_glibc = true,
            "--out" => out = Some(args.next().map(PathBuf::from).ok_or("--out needs a directory")?),
            "--write-licenses" => {
                let crates: Vec<(&str, &str)> = targets().iter().map(|t| (t.dir, t.identifier)).collect();
                return licenses::write_notices(&root, &crates);
            }
            "-h" | "--help" => {
                println!(
                    "usage: packaging [--no-build] [--idle] [--host-glibc] [--out DIR]\n       \
                     packaging --write-licenses   (the licence notices, with cargo-about)"
                );
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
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
    if build_first {
        build(&root, &targets, idle, link)?;
    }
    let release = release_dir(idle, link);
    for t in &targets {
        let lib_path = release.join(t.library);
        let library =
            std::fs::read(&lib_path).map_err(|e| format!("cannot read {}: {e}", lib_path.display()))?;
        let marker = fmi2::instance::IDLE_MARKER.as_bytes();
        let built_idle = library.windows(marker.len()).any(|w| w == marker);
        if built_idle != idle {
            let what = if built_idle {
                "an idle build, not to be packaged as a normal FMU (build again, without --no-build)"
            } else {
                "not an idle build"
            };
            return Err(format!("{} is {what}", lib_path.display()));
        }
        let xml = (t.xml)()?;
        let fmu = out.join(format!("{}.fmu", t.identifier));
        let documentation = (t.documentation)();
        let licenses = licenses::files(&root, t.identifier)?;
        let so = format!("binaries/linux64/{}.so", t.identifier);
        let mut entries = vec![
            ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
            (so, library.as_slice(), 0o755),
            ("documentation/index.html".into(), documentation.as_bytes(), 0o644),
        ];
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
