"""The release's reference results (`python reference.py FMU_FOLDER OUT`): every FMU below FMU_FOLDER
(fmi2/, fmi3/) simulated by fmpy through every interface its modelDescription.xml declares, in its
scenario (fmus.py), and the files of its `extra/org.fmi-standard.fmi-ls-ref/` written to
OUT/<version folder>/<model>/ for packaging to put into the FMU:

- `fmi-ls-manifest.xml`, the layered standard's manifest, naming each file below with its role and
  SHA-256;
- `reference.exp`, the experiments (one per interface: start, stop, step, tolerance, stimuli and
  reference result);
- per interface `<cs|me>_ref.csv` (the outputs), `<cs|me>_in.csv` (the inputs, if any), and
  `<cs|me>_ref.opt` (the settings, as the FMI cross-check rules write them)."""

from __future__ import annotations

import hashlib
import pathlib
import sys
from xml.sax.saxutils import quoteattr

import fmus

LS_VERSION = "1.0.0-alpha.1"
NAMES = {"cs": "Co-Simulation", "me": "Model Exchange"}


def related(folder: pathlib.Path, name: str, mime: str, role: str, description: str) -> str:
    digest = hashlib.sha256((folder / name).read_bytes()).hexdigest()
    return (f'  <Related type={quoteattr(mime)} source={quoteattr(name)} role={quoteattr(role)} '
            f'description={quoteattr(description)} checksum="{digest}" checksumType="SHA-256"/>\n')


def write(fmu: fmus.Fmu, folder: pathlib.Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    experiments, entries = [], []
    for i in fmu.interfaces:
        result = fmus.simulate(fmu, i)
        fmus.write_table(folder / f"{i}_ref.csv", result)
        (folder / f"{i}_ref.opt").write_text(fmus.ref_opt(fmu))
        stimuli = ""
        table = fmus.input_table(fmu, i)
        if table is not None:
            fmus.write_table(folder / f"{i}_in.csv", table)
            stimuli = f'    <Stimuli source="{i}_in.csv"/>\n'
        experiments.append(
            f'  <Experiment name="{i}" description="{fmu.model} through {NAMES[i]}: every input at its '
            f'start value" startTime="{fmu.start!r}" stopTime="{fmu.stop!r}" stepSize="{fmu.step!r}" '
            f'tolerance="{fmus.REL_TOL!r}">\n{stimuli}    <References source="{i}_ref.csv"/>\n  </Experiment>\n')
        entries.append((f"{i}_ref.csv", "text/csv", "result", f"Reference result through {NAMES[i]}"))
        if stimuli:
            entries.append((f"{i}_in.csv", "text/csv", "testcase", f"Inputs of the {NAMES[i]} experiment"))
        entries.append((f"{i}_ref.opt", "text/plain", "configuration",
                        f"Settings of the {NAMES[i]} reference result (FMI cross-check _ref.opt)"))
    (folder / "reference.exp").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<Experiments name="{fmu.model}" description="Reference results of {fmu.model}, computed by '
        f'simulating this FMU with fmpy">\n{"".join(experiments)}</Experiments>\n')
    entries.insert(0, ("reference.exp", "application/x-ma-ls-experiments", "experiment/smoke-test",
                       "Smoke tests with reference results, one per interface"))
    body = "".join(related(folder, *e) for e in entries)
    (folder / "fmi-ls-manifest.xml").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<fmiReferences xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest" '
        'fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref" '
        f'fmi-ls:fmi-ls-version="{LS_VERSION}" '
        'fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">\n'
        f"{body}</fmiReferences>\n")


def main(fmu_folder: pathlib.Path, out: pathlib.Path) -> None:
    found = fmus.fmus(fmu_folder)
    if not found:
        raise SystemExit(f"no FMUs below {fmu_folder}")
    for fmu in found:
        write(fmu, out / fmu.path.parent.name / fmu.model)
        print(f"reference results of {fmu.path.parent.name}/{fmu.model}: {', '.join(fmu.interfaces)}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]))
