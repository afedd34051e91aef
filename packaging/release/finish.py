"""The release's last step (`python finish.py RELEASE`), after packaging wrote the FMUs with their
reference results, the SBOMs and the licences into RELEASE:

- `compatibility/`: compatibility information in the FMI vendor layout,
  `<fmi version>/<cs|me>/<platform>/<tool>/<tool version>/<model>/` for every FMU, interface and
  platform, with the FMU, `<model>_ref.csv`, `<model>_ref.opt`, `<model>_in.csv` (the FMU's own
  fmi-ls-ref files), `ReadMe.txt`, and `<model>_cc.log`, the validator's log: fmpy's vendor-repository
  checker (`fmpy.cross_check`) for FMI 2.0, and on this machine's platform the case re-simulated with
  fmpy and checked against `_ref.csv` (`fmpy.util.validate_result`); a failure stops the release;
- `RELEASE-NOTES.md`, generated from the FMUs: version and commit, interfaces, platforms, exports;
- `verify.py` (a copy of this folder's), the user's check of the SBOMs and reference results;
- `SHA256SUMS` of every file (the format `sha256sum -c` reads)."""

from __future__ import annotations

import hashlib
import pathlib
import platform as host
import shutil
import sys
import xml.etree.ElementTree as ET
import zipfile

import lief
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
from fmpy.util import validate_result

import fmus

TOOL = "dual-arm-fmus"
# This machine's platform folder in each FMI version (only there can fmpy load the library).
HERE = {"2.0": {"Linux": "linux64", "Windows": "win64", "Darwin": "darwin64"}.get(host.system()),
        "3.0": f"{host.machine().replace('arm64', 'aarch64').replace('AMD64', 'x86_64')}-"
               f"{ {'Linux': 'linux', 'Windows': 'windows', 'Darwin': 'darwin'}.get(host.system())}"}


def ls_ref(fmu: fmus.Fmu) -> dict:
    """The fmi-ls-ref files in the FMU: name -> bytes."""
    with zipfile.ZipFile(fmu.path) as z:
        return {n[len(fmus.LS_REF) + 1:]: z.read(n) for n in z.namelist() if n.startswith(fmus.LS_REF + "/")}


def check(fmu: fmus.Fmu, interface: str, case: pathlib.Path, platform: str) -> list:
    """The validator's log lines of one case; a problem line starts with 'problem:'."""
    log = []
    if fmu.fmi_version == "2.0":
        problems = validate_test_fmu(str(case))
        log.append(f"fmpy.cross_check.validate_vendor_repo.validate_test_fmu: {len(problems)} problem(s)")
        log += [f"problem: {p}" for p in problems]
    if platform != HERE[fmu.fmi_version]:
        log.append(f"not re-simulated: the {platform} library does not load on this machine ({HERE[fmu.fmi_version]})")
        return log
    m = fmu.model
    opt = fmus.read_opt(case / f"{m}_ref.opt")
    reference = fmus.read_table(case / f"{m}_ref.csv")
    stimuli = case / f"{m}_in.csv"
    inputs = fmus.read_table(stimuli) if stimuli.is_file() else None
    result = fmus.simulate(fmu, interface, case / f"{m}.fmu", inputs)
    # The share of samples outside the band around the reference of the worst signal: 0 passes.
    outliers = validate_result(result, reference, stop_time=opt["StopTime"])
    log.append(f"fmpy {fmus.fmpy.__version__} re-simulated {m}.fmu through {fmus.FMPY_TYPE[interface]} "
               f"from {opt['StartTime']} to {opt['StopTime']} s at {opt['StepSize']} s")
    verdict = "passed" if outliers == 0 else f"{outliers:.3g} of the samples outside the band"
    log.append(f"fmpy.util.validate_result against {m}_ref.csv: {verdict}")
    if outliers != 0:
        log.append(f"problem: {verdict}")
    return log


def readme(fmu: fmus.Fmu, interface: str, platform: str) -> str:
    return (f"{fmu.model} {fmu.fmi_version} {fmus.FMPY_TYPE[interface]}, platform {platform}\n\n"
            f"{fmu.model}_ref.csv: the outputs of the FMU from {fmu.start!r} to {fmu.stop!r} s, every input "
            f"held at its start value ({fmu.model}_in.csv), computed by simulating this FMU with fmpy at "
            f"communication step {fmu.step!r} s; {fmu.model}_ref.opt: these settings.\n"
            f"The same files are inside the FMU, in {fmus.LS_REF}/ (fmi-ls-ref).\n"
            f"{fmu.model}_cc.log: the validator's log of this case.\n")


def compatibility(release: pathlib.Path, found: list) -> list:
    """Writes compatibility/ and returns every problem found."""
    root = release / "compatibility"
    shutil.rmtree(root, ignore_errors=True)
    version = release.name.rsplit("-", 1)[-1]
    problems = []
    for fmu in found:
        files = ls_ref(fmu)
        for interface in fmu.interfaces:
            for platform in fmu.platforms:
                case = root / fmu.fmi_version / interface / platform / TOOL / version / fmu.model
                case.mkdir(parents=True)
                m = fmu.model
                shutil.copyfile(fmu.path, case / f"{m}.fmu")
                for suffix in ("ref.csv", "ref.opt", "in.csv"):
                    if f"{interface}_{suffix}" in files:
                        (case / f"{m}_{suffix}").write_bytes(files[f"{interface}_{suffix}"])
                (case / "ReadMe.txt").write_text(readme(fmu, interface, platform))
                log = check(fmu, interface, case, platform)
                (case / f"{m}_cc.log").write_text("\n".join(log) + "\n")
                problems += [f"{case.relative_to(release)}: {line}" for line in log if line.startswith("problem:")]
    return problems


def exports(data: bytes, macos: bool) -> list:
    """The exported function names of one library (ELF, PE, or Mach-O: a universal one's first
    slice, without C's leading underscore)."""
    binary = lief.MachO.parse(list(data)) if macos else lief.parse(list(data))
    if isinstance(binary, lief.MachO.FatBinary):
        binary = binary.at(0)
    if isinstance(binary, lief.ELF.Binary):
        return sorted({s.name for s in binary.dynamic_symbols if s.exported and s.is_function})
    if isinstance(binary, lief.PE.Binary):
        return sorted({e.name for e in binary.get_export().entries})
    return sorted({s.name.removeprefix("_") for s in binary.exported_symbols})


def note(release: pathlib.Path, found: list) -> str:
    lines = [f"# {release.name}", ""]
    for fmu in found:
        with zipfile.ZipFile(fmu.path) as z:
            root = ET.fromstring(z.read("modelDescription.xml"))
            libraries = {n.split("/")[1]: z.read(n) for n in z.namelist()
                         if n.startswith("binaries/") and not n.endswith("/")}
        lines += [f"## {fmu.path.parent.name}/{fmu.path.name}", "",
                  f"- FMI {fmu.fmi_version}; version {root.get('version')}; {root.get('generationTool')}",
                  f"- interfaces: {', '.join(fmus.FMPY_TYPE[i] for i in fmu.interfaces)}",
                  f"- platforms: {', '.join(fmu.platforms)}",
                  f"- reference results: {fmus.LS_REF}/ ({', '.join(fmu.interfaces)}), "
                  f"{fmu.start!r} to {fmu.stop!r} s"]
        names = {p: exports(data, "darwin" in p) for p, data in sorted(libraries.items())}
        first = next(iter(names.values()), [])
        same = [p for p, n in names.items() if n == first]
        lines.append(f"- exported functions ({len(first)}, the same on {', '.join(same)}): {', '.join(first)}")
        for p, n in names.items():
            if n != first:
                lines.append(f"- exported functions on {p} ({len(n)}): {', '.join(n)}")
        lines.append("")
    lines += ["## Verifying", "", "In this folder, with Python and fmpy (`pip install fmpy`):", "",
              "    sha256sum -c SHA256SUMS          # every file as released",
              "    python verify.py sbom            # an SBOM of every library, its crates listed",
              "    python verify.py references      # the reference results re-simulated with fmpy", "",
              "`sbom/<fmi2|fmi3>/<model>/<platform>/<Rust target>.cdx.json` is the CycloneDX SBOM of each "
              "library; `compatibility/` holds the reference results in the FMI vendor layout with the "
              "validator's logs.", ""]
    return "\n".join(lines)


def checksums(release: pathlib.Path) -> str:
    files = sorted(p for p in release.rglob("*") if p.is_file() and p.name != "SHA256SUMS")
    return "".join(f"{hashlib.sha256(p.read_bytes()).hexdigest()}  {p.relative_to(release).as_posix()}\n"
                   for p in files)


def main(release: pathlib.Path) -> None:
    found = fmus.fmus(release)
    problems = compatibility(release, found)
    if problems:
        raise SystemExit("the compatibility check failed:\n" + "\n".join(problems))
    (release / "RELEASE-NOTES.md").write_text(note(release, found))
    shutil.copyfile(pathlib.Path(__file__).with_name("verify.py"), release / "verify.py")
    (release / "SHA256SUMS").write_text(checksums(release))
    print(f"wrote {release}/compatibility, RELEASE-NOTES.md and SHA256SUMS")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]))
