#!/usr/bin/env bash
# The release and its reproducibility: `packaging --dist` for PLATFORMS (default linux64) in this
# checkout, then again from a fresh clone of its commit at another path, with another target
# directory and another SOURCE_DATE_EPOCH (a day later), and every library, .fmu and .ssp of the two
# compared byte for byte (diffoscope, when installed, shows what differs). Prints the SHA-256 of
# each file compared. Needs a tree without uncommitted changes: the FMUs name the commit, and a
# clone has only what is committed.
# Usage: packaging/reproducible.sh [WORK_DIR] [PLATFORMS] [--fmus]; the release of this checkout is
# left in WORK_DIR/a/dual-arm-fmus-<version> (for tests/test_release.py: DUALARM_RELEASE_DIR). With
# --fmus only the FMUs and SSPs are built and compared (`packaging --platforms`, no `--dist`): the
# release simulates its FMUs for the reference results, which needs this machine's platform, so
# platforms such as win64 or darwin64 alone are checked this way.
source "$(dirname "${BASH_SOURCE[0]}")/../scripts/env.sh"
cd "$ROOT"
WORK="${1:-${CARGO_TARGET_DIR:-$ROOT/target}/reproducible}"
PLATFORMS="${2:-linux64}"
DIST=(--dist)
[ "${3:-}" = "--fmus" ] && DIST=()
if [ -n "$(git status --porcelain)" ]; then
    echo "reproducible.sh: the tree has uncommitted changes; commit them first" >&2
    git status --short >&2
    exit 1
fi
setup_python
ensure_libarchive
ensure_cargo_cyclonedx
rm -rf "$WORK"
mkdir -p "$WORK"
export DUALARM_VENV="$VENV"
EPOCH_A="$(git log -1 --format=%ct)"
EPOCH_B="$((EPOCH_A + 86400))"

step "the release of $ROOT ($PLATFORMS, SOURCE_DATE_EPOCH=$EPOCH_A)"
SOURCE_DATE_EPOCH="$EPOCH_A" cargo run --release --quiet -p packaging -- "${DIST[@]}" --platforms "$PLATFORMS" --out "$WORK/a"

CLONE="$WORK/another/path/dual-arm"
step "the release of a clone at $CLONE ($PLATFORMS, SOURCE_DATE_EPOCH=$EPOCH_B, its own target directory)"
git clone --quiet --no-hardlinks "$ROOT" "$CLONE"
(cd "$CLONE" && SOURCE_DATE_EPOCH="$EPOCH_B" CARGO_TARGET_DIR="$WORK/target-b" \
    cargo run --release --quiet -p packaging -- "${DIST[@]}" --platforms "$PLATFORMS" --out "$WORK/b")

step "comparing the two builds byte for byte"
if [ "${#DIST[@]}" -eq 0 ]; then
    A="$WORK/a"
    B="$WORK/b"
else
    A="$(ls -d "$WORK"/a/dual-arm-fmus-*)"
    B="$(ls -d "$WORK"/b/dual-arm-fmus-*)"
fi
TARGET_A="${CARGO_TARGET_DIR:-$ROOT/target}"
different=0
compare() {
    if cmp -s "$1" "$2"; then
        printf '%s  %s\n' "$(sha256sum "$1" | cut -d' ' -f1)" "$3"
    else
        echo "DIFFERENT: $3"
        different=1
        if [ -x "$VENV/bin/diffoscope" ]; then
            "$VENV/bin/diffoscope" --text - "$1" "$2" | head -n 200 || true
        fi
    fi
}
# The FMUs, SSPs and (in a release) the SBOMs.
PARTS="$(cd "$A" && { ls -d fmi2 fmi3 sbom 2>/dev/null || true; } | tr '\n' ' ')"
for rel in $(cd "$A" && find $PARTS -name '*.fmu' -o -name '*.ssp' -o -name '*.cdx.json' | sort); do
    compare "$A/$rel" "$B/$rel" "$rel"
done
[ "$(cd "$A" && find $PARTS -type f | sort)" = "$(cd "$B" && find $PARTS -type f | sort)" ] \
    || { echo "DIFFERENT: the two releases hold different files"; different=1; }
for triple in $(cargo run --release --quiet -p packaging -- --platforms "$PLATFORMS" --print-targets); do
    # The FMU libraries (packaging's targets: dual_arm_*), as cargo built them in each target directory.
    for lib in "$TARGET_A/$triple/release/"{libdual_arm_*.so,dual_arm_*.dll,libdual_arm_*.dylib}; do
        [ -f "$lib" ] || continue
        compare "$lib" "$WORK/target-b/$triple/release/$(basename "$lib")" "$triple/$(basename "$lib")"
    done
done
if [ "$different" -ne 0 ]; then
    echo "reproducible.sh: the two builds differ" >&2
    exit 1
fi
echo "the two builds are byte-identical"
