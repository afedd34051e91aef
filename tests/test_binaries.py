"""The FMUs' shared libraries load on any x86-64 Linux with glibc 2.17 or newer.

A library records, for each shared library it needs, the symbol versions it binds to; the
dynamic loader refuses to load it where one of them is missing ("version `GLIBC_2.33' not
found"). Linked with a new glibc's linker stubs, Rust's std binds to new versions (stat64 and
fstat64 at GLIBC_2.33, exp and log at GLIBC_2.29), so packaging links against glibc 2.17's
(manylinux2014's, and the oldest Rust supports). Read back from the archives here with
pyelftools: a library built against the build machine's glibc fails these tests.
"""

from __future__ import annotations

import io
import re
import zipfile

import pytest
from elftools.elf.dynamic import DynamicSection
from elftools.elf.elffile import ELFFile
from elftools.elf.gnuversions import GNUVerNeedSection

from conftest import locate

OLDEST_GLIBC = (2, 17)

# glibc's own libraries, and libgcc_s for unwinding: on every glibc system.
SYSTEM_LIBRARIES = {
    "libc.so.6",
    "libm.so.6",
    "libpthread.so.0",
    "libdl.so.2",
    "librt.so.1",
    "ld-linux-x86-64.so.2",
    "libgcc_s.so.1",
}

FMUS = ["DualArmPlant", "DualArmController"]


def library(model_identifier: str) -> ELFFile:
    with zipfile.ZipFile(locate(model_identifier)) as zf:
        data = zf.read(f"binaries/linux64/{model_identifier}.so")
    return ELFFile(io.BytesIO(data))


def needed_versions(elf: ELFFile) -> dict[str, set[str]]:
    """For each library the ELF file needs, the symbol versions it binds to."""
    needs: dict[str, set[str]] = {}
    for section in elf.iter_sections():
        if isinstance(section, GNUVerNeedSection):
            for verneed, auxiliaries in section.iter_versions():
                needs.setdefault(verneed.name, set()).update(aux.name for aux in auxiliaries)
    return needs


def needed_libraries(elf: ELFFile) -> set[str]:
    return {tag.needed for section in elf.iter_sections() if isinstance(section, DynamicSection)
            for tag in section.iter_tags("DT_NEEDED")}


def glibc_version(name: str) -> tuple[int, ...] | None:
    m = re.fullmatch(r"GLIBC_(\d+(?:\.\d+)*)", name)
    return tuple(int(p) for p in m.group(1).split(".")) if m else None


@pytest.mark.parametrize("model_identifier", FMUS)
def test_library_needs_no_glibc_newer_than_2_17(model_identifier):
    needs = needed_versions(library(model_identifier))
    # Something to check: the loader's own version needs are always there.
    assert "libc.so.6" in needs, needs
    too_new = {(lib, v) for lib, versions in needs.items() for v in versions
               if (g := glibc_version(v)) is not None and g > OLDEST_GLIBC}
    assert not too_new, f"{model_identifier}.so needs symbol versions newer than glibc 2.17: {sorted(too_new)}"


@pytest.mark.parametrize("model_identifier", FMUS)
def test_library_needs_only_glibc_and_libgcc(model_identifier):
    elf = library(model_identifier)
    assert elf.header.e_machine == "EM_X86_64" and elf.elfclass == 64
    libraries = needed_libraries(elf)
    assert "libc.so.6" in libraries
    assert libraries <= SYSTEM_LIBRARIES, f"{model_identifier}.so needs {sorted(libraries - SYSTEM_LIBRARIES)}"
    # Every version it binds to is glibc's (or libgcc_s's GCC_x.y): nothing else can be missing.
    other = {v for versions in needed_versions(elf).values() for v in versions
             if not re.fullmatch(r"(GLIBC|GCC)_[\d.]+", v)}
    assert not other, other


def test_glibc_versions_are_compared_as_numbers():
    # 2.3.4 is older than 2.17, 2.28 newer: a string comparison would get both wrong.
    assert glibc_version("GLIBC_2.3.4") < OLDEST_GLIBC < glibc_version("GLIBC_2.28")
    assert glibc_version("GLIBC_PRIVATE") is None
