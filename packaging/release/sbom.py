"""One SBOM as the release ships it (`python sbom.py FILE PACKAGE TRIPLE ROOT`): the CycloneDX JSON
that cargo-cyclonedx wrote for the export crate PACKAGE built for TRIPLE in the workspace ROOT,
rewritten in place so that it lists exactly what is linked and is the same bytes from any clone.

- Its components are the crates `cargo tree -e normal --target TRIPLE -p PACKAGE` shows, no more:
  cargo-cyclonedx reads cargo metadata's resolve, whose features are unified over the whole
  workspace, so it lists optional dependencies that only other members turn on (nalgebra's glam
  conversions, postcard's embedded-io, num-bigint, getrandom, a second syn, ...), which are not
  in the library. The dependency graph keeps the edges between the crates kept.
- Its `bom-ref`s name path crates by their folder (`path+file:///<folder of the build>/...`): the
  workspace's folder becomes `/dual-arm`, as the libraries name it (`--remap-path-prefix`).
- Its `metadata.timestamp` is cargo-cyclonedx's reading of SOURCE_DATE_EPOCH, which packaging
  sets to the commit's time (see `packaging/src/dist/sbom.rs`); cargo-cyclonedx 0.5 writes no
  `serialNumber` (optional in CycloneDX), and this step adds none.
- The JSON is written with sorted keys and a fixed indentation, so that nothing depends on the
  order cargo-cyclonedx happened to emit."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

# The workspace folder's name in every path the release's files hold.
WORKSPACE = "/dual-arm"


def linked(root: Path, package: str, triple: str) -> set:
    """(name, version) of every crate `cargo tree` shows linked into `package` for `triple`."""
    cargo = os.environ.get("CARGO", "cargo")
    out = subprocess.run([cargo, "tree", "--locked", "-p", package, "-e", "normal", "--target", triple,
                          "--prefix", "none", "--format", "{p}"], cwd=root, capture_output=True, text=True,
                         check=True).stdout
    return {tuple(m) for m in re.findall(r"^(\S+) v(\S+)", out, re.MULTILINE)}


def relocated(value, prefixes: list):
    """`value` with every string's `file://<prefix>` turned into `file://` + WORKSPACE."""
    if isinstance(value, dict):
        return {k: relocated(v, prefixes) for k, v in value.items()}
    if isinstance(value, list):
        return [relocated(v, prefixes) for v in value]
    if isinstance(value, str):
        for prefix in prefixes:
            value = value.replace(f"file://{prefix}", f"file://{WORKSPACE}")
        return value
    return value


def trimmed(bom: dict, keep: set) -> dict:
    """`bom` with only the components (and dependency entries) of the crates `keep`."""
    components = [c for c in bom.get("components", []) if (c["name"], c["version"]) in keep]
    top = bom["metadata"]["component"]
    refs = {c["bom-ref"] for c in components} | {top["bom-ref"]}
    missing = keep - {(c["name"], c["version"]) for c in components} - {(top["name"], top["version"])}
    if missing:
        raise SystemExit(f"sbom.py: cargo tree shows crates the SBOM lacks: {sorted(missing)}")
    bom["components"] = components
    if "dependencies" in bom:
        bom["dependencies"] = [
            {**d, **({"dependsOn": [r for r in d["dependsOn"] if r in refs]} if "dependsOn" in d else {})}
            for d in bom["dependencies"] if d["ref"] in refs
        ]
    return bom


def main(path: Path, package: str, triple: str, root: Path) -> None:
    bom = json.loads(path.read_text())
    bom = trimmed(bom, linked(root, package, triple))
    prefixes = sorted({str(root), str(root.resolve())}, key=len, reverse=True)
    bom = relocated(bom, prefixes)
    path.write_text(json.dumps(bom, indent=2, sort_keys=True, ensure_ascii=False) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        raise SystemExit(__doc__)
    main(Path(sys.argv[1]), sys.argv[2], sys.argv[3], Path(sys.argv[4]))
