//! The macOS pieces of the build: the stub SDK the libraries link against, rust-lld, and the
//! universal library made of the x86_64 and arm64 ones.
//!
//! A macOS library links against `libSystem` (the C library, libm, pthreads and libunwind in
//! one), which a Linux machine has only as the text stub that zig ships (`libSystem.tbd`: the
//! symbols and the install name `/usr/lib/libSystem.B.dylib`, no code). zig's stub is newer than
//! the LLVM in rust-lld: it names architectures (`arm64e.x1`, `x86_64h`) that lld cannot parse,
//! and lists arm64 code as `arm64e` only. The stub SDK is zig's file with each of those names
//! turned into the architecture lld links for (`arm64e*` into `arm64`, `x86_64h` into `x86_64`;
//! each exports the same symbols).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The environment variable through which the build hands the linker rust-lld's path.
pub const RUST_LLD_ENV: &str = "DUALARM_RUST_LLD";

/// rust-lld, as the build found it.
pub fn rust_lld() -> Result<PathBuf, String> {
    std::env::var_os(RUST_LLD_ENV)
        .map(PathBuf::from)
        .ok_or_else(|| format!("${RUST_LLD_ENV} is not set: packaging sets it when it builds"))
}

/// rust-lld of the Rust toolchain that builds (`$RUSTC`, else `rustc`): in its sysroot, under
/// the host's target folder.
pub fn find_rust_lld() -> Result<PathBuf, String> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let output = |args: &[&str]| {
        Command::new(&rustc)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
            .ok_or_else(|| format!("cannot run {} {}", rustc.to_string_lossy(), args.join(" ")))
    };
    let sysroot = output(&["--print", "sysroot"])?;
    let version = output(&["-vV"])?;
    let host = version
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .ok_or("rustc -vV names no host")?;
    let lld = Path::new(sysroot.trim())
        .join("lib/rustlib")
        .join(host.trim())
        .join("bin")
        .join(format!("rust-lld{}", std::env::consts::EXE_SUFFIX));
    if lld.is_file() {
        Ok(lld)
    } else {
        Err(format!(
            "{} not found: it links the macOS libraries. It comes with the Rust toolchain \
             (rustup's default profile), or leave darwin64 out (--platforms)",
            lld.display()
        ))
    }
}

/// The stub of libiconv, which Rust's `libc` crate names for every Apple target (`-liconv`): no
/// exports, so a library that called into it would fail to link here, and the linker's
/// `-dead_strip_dylibs` leaves it out of the libraries that use none of it.
const ICONV_STUB: &str = "--- !tapi-tbd
tbd-version:     4
targets:         [ x86_64-macos, arm64-macos ]
install-name:    '/usr/lib/libiconv.2.dylib'
current-version: 7
compatibility-version: 7
...
";

/// Writes the stub SDK into `sdk` (`usr/lib/libSystem.tbd`, and `libc.tbd`, `libm.tbd`, which a
/// real SDK has as links to it, and `libiconv.tbd`) from the zig toolchain that `zigbuild` runs.
pub fn write_stub_sdk(zigbuild: &Path, sdk: &Path) -> Result<(), String> {
    let source = zig_lib_dir(zigbuild)?.join("libc/darwin/libSystem.tbd");
    let text =
        std::fs::read_to_string(&source).map_err(|e| format!("cannot read {}: {e}", source.display()))?;
    let stub = lld_architectures(&text);
    let lib = sdk.join("usr/lib");
    std::fs::create_dir_all(&lib).map_err(|e| format!("cannot create {}: {e}", lib.display()))?;
    for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
        let path = lib.join(name);
        std::fs::write(&path, &stub).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let iconv = lib.join("libiconv.tbd");
    std::fs::write(&iconv, ICONV_STUB).map_err(|e| format!("cannot write {}: {e}", iconv.display()))?;
    Ok(())
}

/// zig's library folder (`zig env`'s `lib_dir`), zig run as cargo-zigbuild runs it: `zig` on
/// PATH, else the Python beside cargo-zigbuild with `-m ziglang`.
fn zig_lib_dir(zigbuild: &Path) -> Result<PathBuf, String> {
    let python = zigbuild.with_file_name(format!("python3{}", std::env::consts::EXE_SUFFIX));
    let mut cmd = if python.is_file() {
        let mut cmd = Command::new(python);
        cmd.args(["-m", "ziglang"]);
        cmd
    } else {
        Command::new("zig")
    };
    let out = cmd
        .arg("env")
        .output()
        .map_err(|e| format!("cannot run zig env ({:?}): {e}", cmd.get_program()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    // `zig env` prints JSON (zig 0.14 and older) or ZON (0.15 and newer): `lib_dir` either way,
    // as `"lib_dir": "..."` or `.lib_dir = "..."`.
    let rest = text
        .split_once("lib_dir")
        .map(|(_, rest)| rest)
        .ok_or_else(|| format!("zig env names no lib_dir: {text}"))?;
    let value = rest
        .split('"')
        .nth(1)
        .filter(|_| out.status.success())
        .ok_or_else(|| format!("cannot read lib_dir from zig env: {text}"))?;
    Ok(PathBuf::from(value.replace("\\\\", "\\")))
}

/// `text` with every target name of its `[ ... ]` lists turned into an architecture lld knows,
/// each kept once per list.
fn lld_architectures(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(open) = rest.find('[') {
        let Some(close) = rest[open..].find(']').map(|c| open + c) else {
            break;
        };
        out.push_str(&rest[..=open]);
        let mut items: Vec<String> = Vec::new();
        for item in rest[open + 1..close].split(',') {
            let item = item.trim();
            let item = match item.rsplit_once('-') {
                Some((arch, platform)) if platform == "macos" || platform == "maccatalyst" => {
                    let arch = if arch.starts_with("arm64e") {
                        "arm64"
                    } else if arch == "x86_64h" {
                        "x86_64"
                    } else {
                        arch
                    };
                    format!("{arch}-{platform}")
                }
                _ => item.to_owned(),
            };
            if !item.is_empty() && !items.contains(&item) {
                items.push(item);
            }
        }
        out.push(' ');
        out.push_str(&items.join(", "));
        out.push_str(" ]");
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

/// One universal library of the x86_64 and arm64 libraries `slices`.
pub fn universal(slices: &[Vec<u8>]) -> Result<Vec<u8>, String> {
    let mut fat = fat_macho::FatWriter::new();
    for slice in slices {
        fat.add(slice.as_slice())
            .map_err(|e| format!("cannot add a library to the universal library: {e}"))?;
    }
    let mut bytes = Vec::new();
    fat.write_to(&mut bytes)
        .map_err(|e| format!("cannot write the universal library: {e}"))?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::lld_architectures;

    #[test]
    fn target_lists_name_only_architectures_lld_links() {
        let tbd = "targets:  [ x86_64-macos, x86_64h-macos, arm64e-macos,\n  arm64e.x1-macos ]\n\
                   symbols: [ _a, '_b' ]\n";
        assert_eq!(
            lld_architectures(tbd),
            "targets:  [ x86_64-macos, arm64-macos ]\nsymbols: [ _a, '_b' ]\n"
        );
    }
}
