"""Checks a downloaded release, run in its folder with fmpy installed (`pip install fmpy`); shipped
in every release as `verify.py`.

- `python verify.py sbom`: every library in every FMU has its CycloneDX SBOM in sbom/, each a valid
  CycloneDX document; prints each SBOM's crates (name, version, licence).
- `python verify.py references`: every reference result an FMU carries
  (`extra/org.fmi-standard.fmi-ls-ref/`, one per interface its modelDescription.xml declares)
  re-simulated with fmpy on this machine and compared with `fmpy.util.validate_result` and within
  the relative tolerance its `_ref.opt` states.

Exits non-zero on any failure. (`sha256sum -c SHA256SUMS` checks the files themselves.)"""

from __future__ import annotations

import json
import pathlib
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile

LS_REF = "extra/org.fmi-standard.fmi-ls-ref"
TYPES = {"CoSimulation": "cs", "ModelExchange": "me"}


def fmus(root: pathlib.Path) -> list:
    return sorted(root.glob("fmi*/*.fmu"))


def sbom(root: pathlib.Path) -> list:
    problems = []
    for path in sorted((root / "sbom").rglob("*.cdx.json")):
        bom = json.loads(path.read_text())
        if bom.get("bomFormat") != "CycloneDX":
            problems.append(f"{path.relative_to(root)} is not a CycloneDX document")
            continue
        top = bom["metadata"]["component"]
        print(f"{path.relative_to(root)}: {top['name']} {top['version']}, {len(bom.get('components', []))} crates")
        for c in bom.get("components", []):
            licences = ", ".join(entry.get("expression") or entry.get("license", {}).get("id", "?")
                                 for entry in c.get("licenses", []))
            print(f"    {c['name']} {c['version']} ({licences or 'no licence given'})")
    # sbom/<fmi2|fmi3>/<model>/<platform>/<Rust target>.cdx.json for every library of every FMU.
    for fmu in fmus(root):
        with zipfile.ZipFile(fmu) as z:
            platforms = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2}
        for platform in sorted(platforms):
            if not list((root / "sbom" / fmu.parent.name / fmu.stem / platform).glob("*.cdx.json")):
                problems.append(f"{fmu.relative_to(root)}: no SBOM of its {platform} library")
    return problems


def references(root: pathlib.Path) -> list:
    import fmpy
    import numpy as np
    from fmpy.util import read_csv, read_ref_opt_file, validate_result

    problems = []
    for fmu in fmus(root):
        with zipfile.ZipFile(fmu) as z:
            md = ET.fromstring(z.read("modelDescription.xml"))
            files = {n[len(LS_REF) + 1:]: z.read(n) for n in z.namelist() if n.startswith(LS_REF + "/")}
        interfaces = [short for tag, short in TYPES.items() if md.find(tag) is not None]
        for i in interfaces:
            name = f"{fmu.relative_to(root)} ({i})"
            if f"{i}_ref.csv" not in files or f"{i}_ref.opt" not in files:
                problems.append(f"{name}: no reference result in {LS_REF}/")
                continue
            with tempfile.TemporaryDirectory() as tmp:
                for f, data in files.items():
                    (pathlib.Path(tmp) / f).write_bytes(data)
                opt = read_ref_opt_file(str(pathlib.Path(tmp) / f"{i}_ref.opt"))
                ref = read_csv(str(pathlib.Path(tmp) / f"{i}_ref.csv"))
                stimuli = pathlib.Path(tmp) / f"{i}_in.csv"
                inputs = read_csv(str(stimuli)) if stimuli.is_file() else None
            result = fmpy.simulate_fmu(str(fmu), fmi_type={"cs": "CoSimulation", "me": "ModelExchange"}[i],
                                       start_time=opt["StartTime"], stop_time=opt["StopTime"],
                                       step_size=opt["StepSize"], output_interval=opt["StepSize"],
                                       relative_tolerance=opt["RelTol"], input=inputs)
            outliers = validate_result(result, ref, stop_time=opt["StopTime"])
            worst = 0.0
            for column in ref.dtype.names[1:]:
                scale = max(float(np.max(np.abs(ref[column]))), 1e-300)
                y = np.interp(ref["time"], result["time"], result[column])
                worst = max(worst, float(np.max(np.abs(y - ref[column]))) / scale)
            ok = outliers == 0 and worst <= opt["RelTol"]
            print(f"{name}: {'passed' if ok else 'FAILED'} (largest deviation {worst:.3g} of a signal's "
                  f"largest value, RelTol {opt['RelTol']:g}; fmpy.util.validate_result: {outliers:g} outside the band)")
            if not ok:
                problems.append(f"{name}: the re-simulation differs from {i}_ref.csv")
    return problems


def main(args: list) -> int:
    root = pathlib.Path.cwd()
    checks = {"sbom": sbom, "references": references}
    if len(args) != 1 or args[0] not in checks:
        print(__doc__)
        return 2
    problems = checks[args[0]](root)
    for p in problems:
        print("problem:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
