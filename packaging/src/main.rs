//! `cargo run --release -p packaging`: builds the FMUs' shared libraries in release mode and
//! writes each FMU as FMI 2.0 and as FMI 3.0 Co-Simulation, from the same model code:
//!
//! - `target/fmu/fmi2/<modelIdentifier>.fmu` (FMI 2.0), with a library for every platform of
//!   facts.toml's `[fmi.2]` (x86-64 Linux, x86-64 Windows, and macOS as one universal
//!   x86_64 + arm64 library), and `target/fmu/fmi2/DualArm.ssp` with the two wired together;
//! - `target/fmu/fmi3/<modelIdentifier>.fmu` (FMI 3.0), with a library for every platform of
//!   `[fmi.3]` (x86-64 and aarch64 Linux, x86-64 Windows, x86-64 and arm64 macOS, one library
//!   per folder), and `target/fmu/fmi3/DualArm.ssp`.
//!
//! Each version's folder is its `dir` in facts.toml, below the FMU root (`target/fmu`, or
//! `$DUALARM_FMU_DIR`).
//!
//! Each has its modelDescription.xml (generated from the model's variable table by the fmi2 or
//! fmi3 crate), one library per platform in `binaries/<platform>/`, `documentation/index.html`
//! and `documentation/licenses/` (the licence texts of the FMU and of every crate in its
//! library, see [`licenses`]).
//!
//! This binary links the model crates (for their variable tables) but none of the `cdylib`
//! export crates, so no `fmi2*` or `fmi3*` symbol is defined twice. It is also the linker of
//! every target (see [`link`]); [`compile`] says how the build is split into cargo runs.
//!
//! Options: `--platforms LIST` builds only the platforms named (comma-separated folder names of
//! either FMI version, say `linux64,win64`; see [`select`] for what a name brings along); a
//! platform that cannot be built stops the build with what is missing, never a thinner FMU than
//! asked for. `--no-build` packages the libraries already built; `--out DIR` writes elsewhere
//! (the FMUs in `DIR/fmi2` and `DIR/fmi3`); `--idle` builds the benchmarks' idle FMUs instead (the
//! export crates' `idle` feature: every FMI call as usual, but the step computes nothing; by
//! default both versions with the library of the machine's own platform only) into a target
//! directory of their own, `<target>/idle`, and writes them to `<target>/fmu-idle` (or `--out
//! DIR`, never the normal FMU folder). Every library is checked for
//! `fmu_core::instance::IDLE_MARKER` before it is packaged, so an idle library never becomes a normal
//! FMU (say, after a build with `--all-features` and `--no-build`), nor the other way round.
//! `--dist` writes the release folder `dual-arm-fmus-<version>/` (below `<target>/dist`, or
//! `--out DIR`): the FMUs with reference results, SSPs, SBOMs, checksums and compatibility
//! information (see [`dist`]). `--print-targets` prints the Rust targets of the chosen platforms, one per line (the scripts
//! install them with rustup).
//!
//! The Linux libraries are linked against the symbol versions of glibc 2.17 (those of
//! manylinux2014, and the oldest glibc Rust supports), so that the FMUs load on any Linux with
//! glibc 2.17 or newer, not only on systems as new as the build machine: a plain `cargo
//! build` binds to the build machine's glibc (on glibc 2.33 or newer, Rust's std then needs
//! GLIBC_2.33), and the FMU would fail to load on, say, RHEL 8 or Ubuntu 20.04. `--host-glibc`
//! links the machine's own Linux library with its linker and glibc instead (the FMUs then need
//! that glibc).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use compile::{Build, Link};
use fmu_controller::Controller;
use fmu_core::Model;
use fmu_plant::Plant;
use select::{Selection, Version};
use stamp::Stamp;

mod compile;
mod darwin;
mod dist;
mod licenses;
mod link;
mod select;
mod ssp;
mod stamp;
mod zig;

/// One FMU to package: its FMI version, its export crate (name and folder), the name of the
/// library that crate builds (`[lib] name`), and the model.
pub struct Target {
    version: Version,
    package: &'static str,
    dir: &'static str,
    library: &'static str,
    identifier: &'static str,
    xml: Xml,
    documentation: fn() -> String,
}

/// What writes a model's modelDescription.xml, stamped with the build's version and commit.
type Xml = fn(&Stamp) -> Result<String, String>;

/// The FMI 2.0 modelDescription.xml of `M` with `stamp`'s `version` and `generationTool`.
fn xml2<M: Model>(stamp: &Stamp) -> Result<String, String> {
    let mut md = fmi2::description::model_description::<M>();
    md.version = Some(stamp.model_version());
    md.generation_tool = Some(stamp.generation_tool(fmi2::description::GENERATION_TOOL));
    md.to_xml().map_err(|e| e.to_string())
}

/// The FMI 3.0 modelDescription.xml of `M` with `stamp`'s `version` and `generationTool`.
fn xml3<M: Model>(stamp: &Stamp) -> Result<String, String> {
    let mut md = fmi3::description::model_description::<M>();
    md.version = Some(stamp.model_version());
    md.generation_tool = Some(stamp.generation_tool(fmi3::description::GENERATION_TOOL));
    md.to_xml().map_err(|e| e.to_string())
}

impl Target {
    fn new<M: Model>(
        version: Version,
        package: &'static str,
        dir: &'static str,
        library: &'static str,
    ) -> Self {
        let (xml, documentation): (Xml, fn() -> String) = match version {
            Version::Fmi2 => (xml2::<M>, fmi2::description::documentation_html::<M>),
            Version::Fmi3 => (xml3::<M>, fmi3::description::documentation_html::<M>),
        };
        Target {
            version,
            package,
            dir,
            library,
            identifier: M::INFO.model_identifier,
            xml,
            documentation,
        }
    }
}

pub fn targets() -> Vec<Target> {
    use Version::{Fmi2, Fmi3};
    vec![
        Target::new::<Plant>(Fmi2, "fmu-plant-fmi2", "fmu-plant/fmi2", "dual_arm_plant"),
        Target::new::<Controller>(
            Fmi2,
            "fmu-controller-fmi2",
            "fmu-controller/fmi2",
            "dual_arm_controller",
        ),
        Target::new::<Plant>(Fmi3, "fmu-plant-fmi3", "fmu-plant/fmi3", "dual_arm_plant_fmi3"),
        Target::new::<Controller>(
            Fmi3,
            "fmu-controller-fmi3",
            "fmu-controller/fmi3",
            "dual_arm_controller_fmi3",
        ),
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

fn run() -> Result<(), String> {
    let root = workspace_root();
    let mut build_first = true;
    let mut idle = false;
    let mut host_glibc = false;
    let mut print_targets = false;
    let mut dist = false;
    let mut out = None;
    let mut named: Option<Selection> = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--no-build" => build_first = false,
            "--idle" => idle = true,
            "--host-glibc" => host_glibc = true,
            "--print-targets" => print_targets = true,
            "--dist" => dist = true,
            "--out" => out = Some(args.next().map(PathBuf::from).ok_or("--out needs a directory")?),
            "--platforms" => named = Some(Selection::named(&args.next().ok_or("--platforms needs a list")?)?),
            "--write-licenses" => {
                let crates: Vec<(&str, &str)> = targets().iter().map(|t| (t.dir, t.package)).collect();
                return licenses::write_notices(&root, &crates);
            }
            "-h" | "--help" => {
                println!(
                    "usage: packaging [--platforms LIST] [--no-build] [--idle] [--host-glibc] [--out DIR]\n       \
                     packaging [--platforms LIST] --print-targets   (the Rust targets, one per line)\n       \
                     packaging --write-licenses   (the licence notices, with cargo-about)\n       \
                     packaging [--platforms LIST] [--no-build] [--out DIR] --dist   (the release folder)\n\
                     platforms: {}",
                    select::known()
                );
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    // The idle FMUs time a master on this machine: by default only its platform's libraries.
    let selection = match named {
        Some(chosen) => chosen,
        None if idle => Selection::this_machine()?,
        None => Selection::all(),
    };
    if print_targets {
        for triple in selection.triples() {
            println!("{triple}");
        }
        return Ok(());
    }
    if dist && idle {
        return Err("--dist packages the normal FMUs, not the idle ones".into());
    }
    let normal_out = facts::fmu_root();
    let out = out.unwrap_or_else(|| {
        if dist {
            facts::target_dir().join("dist")
        } else if idle {
            facts::fmu_idle_root()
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
        selection: &selection,
        idle,
        link,
    };
    if build_first {
        build.run(&root, &targets)?;
    }
    if dist {
        return dist::run(&root, &build, &out, &targets);
    }
    let stamp = Stamp::of(&root);
    write_fmus(&root, &build, &targets, &out, &stamp, &|_, _| Ok(Vec::new()))?;
    Ok(())
}

/// Files an FMU carries besides its own, (path in the archive, contents), for a target and the
/// folder its FMU goes to.
pub type Extra<'a> = dyn Fn(&Target, &Path) -> Result<Vec<(String, Vec<u8>)>, String> + 'a;

/// Every FMU of `targets` for the chosen platforms, each version's in its folder below `out`,
/// with `extra`'s files, and each version's SSP (but of the idle FMUs).
pub fn write_fmus(
    root: &Path,
    build: &Build,
    targets: &[Target],
    out: &Path,
    stamp: &Stamp,
    extra: &Extra,
) -> Result<(), String> {
    for version in Version::ALL {
        if build.selection.platforms(version).is_empty() {
            println!(
                "no {} platform chosen: no {} FMUs written",
                version.name(),
                version.name()
            );
            continue;
        }
        let folder = version.folder(out);
        std::fs::create_dir_all(&folder).map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
        for t in targets.iter().filter(|t| t.version == version) {
            let files = extra(t, &folder)?;
            write_fmu(root, build, t, &folder, stamp, &files)?;
        }
        // The idle FMUs are for timing a master only: no SSP archive of them.
        if !build.idle {
            write_ssp(&folder)?;
        }
    }
    Ok(())
}

/// `<folder>/<modelIdentifier>.fmu` of `t`, with the libraries `build` made for its version's
/// chosen platforms, stamped with `stamp`, and with the `extra` files.
fn write_fmu(
    root: &Path,
    build: &Build,
    t: &Target,
    folder: &Path,
    stamp: &Stamp,
    extra: &[(String, Vec<u8>)],
) -> Result<(), String> {
    let mut libraries = Vec::new();
    for platform in build.selection.platforms(t.version) {
        let library = build.library(t, platform)?;
        check_idle(&library, build.idle, t.identifier, platform.folder)?;
        let name = format!(
            "binaries/{}/{}.{}",
            platform.folder, t.identifier, platform.extension
        );
        libraries.push((name, library));
    }
    let xml = (t.xml)(stamp)?;
    let fmu = folder.join(format!("{}.fmu", t.identifier));
    let documentation = (t.documentation)();
    let licenses = licenses::files(root, t.package)?;
    let mut entries = vec![("modelDescription.xml".into(), xml.as_bytes(), 0o644)];
    for (name, library) in &libraries {
        entries.push((name.clone(), library.as_slice(), 0o755));
    }
    entries.push(("documentation/index.html".into(), documentation.as_bytes(), 0o644));
    for (name, text) in &licenses {
        entries.push((name.clone(), text.as_slice(), 0o644));
    }
    for (name, bytes) in extra {
        entries.push((name.clone(), bytes.as_slice(), 0o644));
    }
    write_zip(&fmu, &entries)?;
    println!("wrote {}", fmu.display());
    Ok(())
}

/// Fails when a library is an idle build and a normal one is packaged, or the other way round.
fn check_idle(library: &[u8], idle: bool, identifier: &str, folder: &str) -> Result<(), String> {
    // The FMI 3.0 layer steps through fmi2's instance code, which holds the marker.
    let marker = fmu_core::instance::IDLE_MARKER.as_bytes();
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

/// `DualArm.ssp` from the FMUs just written to `out`, of either FMI version: the system
/// structure is the same, as the two versions' variables have the same names and types.
fn write_ssp(out: &Path) -> Result<(), String> {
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
