"""What the workers of a dask cluster get from the client: the package, its facts.toml and the two FMUs.

No shared file system is assumed: the client zips them once, the plugin carries the bytes, and each
worker (also one that joins or is restarted later) unpacks them into its own local directory and
puts the package first on its path; the package finds facts.toml beside its modules, as in a
wheel. The module uses the standard library and distributed only, and is pickled by value, so a
worker needs nothing of ours installed.
"""

from __future__ import annotations

import hashlib
import io
import os
import shutil
import sys
import tempfile
import zipfile

from distributed.diagnostics.plugin import WorkerPlugin

FMU_FOLDER = "fmus"


def bundle(package: str, facts_file: str, fmus: list[str]) -> bytes:
    """A zip of the package's Python files (under python/, its subpackages too) with `facts_file`
    as the package's own facts.toml, and the FMUs (under fmus/)."""
    buffer = io.BytesIO()
    name = os.path.basename(package)
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
        for folder, dirs, files in os.walk(package):
            dirs[:] = sorted(d for d in dirs if d != "__pycache__")
            for file in sorted(f for f in files if f.endswith(".py")):
                path = os.path.join(folder, file)
                z.write(path, f"python/{name}/{os.path.relpath(path, package)}")
        z.write(facts_file, f"python/{name}/facts.toml")
        for path in fmus:
            z.write(path, f"{FMU_FOLDER}/{os.path.basename(path)}")
    return buffer.getvalue()


class Payload(WorkerPlugin):
    """Unpacks the bundle on each worker; `root` is where, `loop` the worker's closed loop once built."""

    def __init__(self, data: bytes):
        self.data = data
        self.digest = hashlib.sha256(data).hexdigest()[:16]
        self.name = f"dualarm-{self.digest}"
        self.root = None
        self.loop = None

    def setup(self, worker):
        root = os.path.join(worker.local_directory, self.name)
        if not os.path.isdir(root):
            staging = tempfile.mkdtemp(dir=worker.local_directory)
            with zipfile.ZipFile(io.BytesIO(self.data)) as z:
                z.extractall(staging)
            try:
                os.rename(staging, root)
            except OSError:  # another worker of the same directory was first
                shutil.rmtree(staging, ignore_errors=True)
        python = os.path.join(root, "python")
        if python not in sys.path:
            sys.path.insert(0, python)
        self.root = root

    @property
    def fmu_dir(self) -> str:
        return os.path.join(self.root, FMU_FOLDER)
