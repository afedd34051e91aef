//! The linker of every target: rustc runs packaging itself as the linker (a link named after the
//! target, see [`linker_for`]), which passes the link on to the tool that makes that platform's
//! library with exactly the exports of the export crate, and nothing of this machine in it.
//!
//! - Linux, x86-64 and aarch64 (glibc 2.17's symbol versions), and Windows: `zig cc` through cargo-zigbuild, which
//!   turns rustc's gcc-style arguments into zig's. zig skips a module-definition file given as
//!   `-Wl,<file>.def`, which is how rustc names a DLL's exports; without it every global symbol
//!   of the DLL is exported (1,650 for a small library), so the file goes to zig as an input.
//!   A DLL is linked with `-Brepro`: zig cc links in its debug mode (rustc gives the linker no
//!   `-O`), where lld-link writes the time of the link, or SOURCE_DATE_EPOCH, into the COFF
//!   header's TimeDateStamp; `-Brepro` writes a hash of the DLL's contents there instead.
//! - macOS: `rust-lld` (LLVM's ld64, shipped with the Rust toolchain) against the stub SDK of
//!   [`crate::darwin`]. zig's own Mach-O linker ignores `-exported_symbols_list` (all of std's
//!   symbols would be exported) and writes the build folder as the library's install name;
//!   ld64 keeps exactly the listed exports, takes `-install_name`, and signs arm64 code ad hoc
//!   as macOS requires. It links with `-S` (no debug map): rustc strips the debug information
//!   only after the link (`rust-objcopy --strip-debug`), but ld64 computes the library's
//!   `LC_UUID` from what it wrote, which held the debug map's stabs naming the LTO object by
//!   its absolute path in the target directory (N_OSO) and std's sources; the UUID, and with it
//!   the arm64 code signature, then differed between two clones although every other byte was
//!   the same. Without the stabs the UUID is a hash of the library as it ships.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use crate::{darwin, targets, zig};

/// The prefix of the linker's file name; the rest is the target triple.
const LINKER_PREFIX: &str = "link-";

/// The environment variable through which the build hands the linker the cargo-zigbuild program.
pub const ZIGBUILD_ENV: &str = "DUALARM_LINK_ZIGBUILD";

/// The linker for `triple`: a hard link (or copy) of this program named `link-<triple>` in
/// `folder`, so that the program knows, when rustc runs it, which target it links for.
pub fn linker_for(triple: &str, folder: &Path) -> Result<PathBuf, String> {
    let me = std::env::current_exe().map_err(|e| format!("cannot find the packaging program: {e}"))?;
    std::fs::create_dir_all(folder).map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
    let link = folder.join(format!("{LINKER_PREFIX}{triple}{}", std::env::consts::EXE_SUFFIX));
    let _ = std::fs::remove_file(&link);
    if std::fs::hard_link(&me, &link).is_err() {
        std::fs::copy(&me, &link)
            .map_err(|e| format!("cannot copy {} to {}: {e}", me.display(), link.display()))?;
    }
    Ok(link)
}

/// The target this program links for when it runs as a linker (its name is `link-<triple>`).
pub fn linking_for() -> Option<String> {
    let me = std::env::args_os().next()?;
    let name = Path::new(&me).file_stem()?.to_str()?;
    name.strip_prefix(LINKER_PREFIX).map(str::to_owned)
}

/// Runs the link rustc asked for, for `triple`, and returns its exit code.
pub fn run(triple: &str) -> ExitCode {
    let args: Vec<OsString> = std::env::args_os().skip(1).collect();
    let command = if triple.ends_with("-apple-darwin") {
        ld64(triple, &args)
    } else {
        zig_cc(triple, &args)
    };
    let result = command.and_then(|mut cmd| {
        cmd.status()
            .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))
    });
    match result {
        Ok(status) if status.success() => ExitCode::SUCCESS,
        Ok(status) => {
            eprintln!("packaging: the link for {triple} failed ({status})");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("packaging: linking for {triple}: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `cargo-zigbuild zig cc` for `triple`, with a `.def` file as an input.
fn zig_cc(triple: &str, args: &[OsString]) -> Result<Command, String> {
    let zigbuild = std::env::var_os(ZIGBUILD_ENV)
        .map(PathBuf::from)
        .ok_or_else(|| format!("${ZIGBUILD_ENV} is not set: packaging sets it when it builds"))?;
    let mut cmd = zig::command(&zigbuild)?;
    cmd.args([
        "zig",
        "cc",
        "--",
        "-g",
        "-fno-sanitize=all",
        "-target",
        &zig::target(triple)?,
    ]);
    if triple.contains("-windows-") {
        cmd.arg("-Wl,-Brepro");
    }
    for arg in args {
        match arg.to_str().and_then(|a| a.strip_prefix("-Wl,")) {
            Some(file) if file.ends_with(".def") => cmd.arg(file),
            _ => cmd.arg(arg),
        };
    }
    Ok(cmd)
}

/// `rust-lld -flavor darwin` (rustc's arguments start with `-flavor darwin`, and name the stub
/// SDK as `-syslibroot`, from `SDKROOT`), with the install name `@rpath/<modelIdentifier>.dylib`,
/// no dependency on a system library it does not use, no debug map (`-S`),
/// and facts.toml's minimum macOS version for `triple` in `-platform_version macos MIN SDK`.
fn ld64(triple: &str, args: &[OsString]) -> Result<Command, String> {
    let minimum = facts::target(triple)
        .and_then(|t| t.macos)
        .ok_or_else(|| format!("facts.toml names no minimum macOS version for {triple}"))?;
    let mut args = args.to_vec();
    let at = args
        .windows(2)
        .position(|w| w[0] == "-platform_version" && w[1] == "macos")
        .filter(|i| i + 2 < args.len())
        .ok_or("rustc gave the linker no -platform_version macos")?;
    args[at + 2] = minimum.into();
    let output = args
        .iter()
        .position(|a| a == "-o")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from)
        .ok_or("rustc gave the linker no output file (-o)")?;
    let stem = output.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    let identifier = targets()
        .iter()
        .find(|t| stem == format!("lib{}", t.library))
        .map_or(stem.to_owned(), |t| t.identifier.to_owned());
    let mut cmd = Command::new(darwin::rust_lld()?);
    cmd.args(&args);
    // Only the system libraries the library uses: not the libiconv that std names.
    cmd.arg("-dead_strip_dylibs");
    // No debug map, so that LC_UUID hashes no path of the build machine (see above).
    cmd.arg("-S");
    cmd.arg("-install_name").arg(format!("@rpath/{identifier}.dylib"));
    Ok(cmd)
}
