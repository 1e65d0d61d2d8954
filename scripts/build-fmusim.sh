#!/usr/bin/env bash
# Builds fmusim, the Reference FMUs' command-line FMI 1.0/2.0/3.0 importer, from the sources
# vendored in third_party/reference-fmus-fmusim/ (a test tool only: never linked into the
# FMU), and prints the binary's path on stdout. A second run rebuilds nothing.
#
# usage: scripts/build-fmusim.sh [BUILD_DIR]   (default: $CARGO_TARGET_DIR or target/, + /fmusim)
#
# needs the Debian packages cmake, gcc, make, pkg-config, libxml2-dev, zlib1g-dev and
# libminizip-dev (scripts/test-all.sh installs them), and CVODE of SUNDIALS 6: its headers
# and static library come from Debian's libsundials-dev package, fetched here with
# `apt-get download` and unpacked into BUILD_DIR instead of installed, because installing it
# pulls in MPI, PETSc, hypre and Trilinos (158 packages, 110 MB) for parallel vectors
# fmusim never uses; one 1.1 MB .deb holds everything fmusim links.
# Compiler output goes to BUILD_DIR/build.log, shown when a step fails.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SRC=$ROOT/third_party/reference-fmus-fmusim
BUILD=${1:-${CARGO_TARGET_DIR:-$ROOT/target}/fmusim}
mkdir -p "$BUILD"
BUILD=$(cd "$BUILD" && pwd)
log=$BUILD/build.log

fail() {
    echo "build-fmusim: $*" >&2
    [[ -s $log ]] && tail -n 40 "$log" >&2
    exit 1
}

for tool in cmake make cc pkg-config apt-get dpkg-deb; do
    command -v "$tool" >/dev/null || fail "'$tool' not found (Debian: apt-get install cmake make gcc pkg-config libxml2-dev zlib1g-dev libminizip-dev)"
done

# SUNDIALS 6's CVODE, unpacked from the .deb (once: the directory is the stamp).
sundials=$BUILD/sundials-dev
if [[ ! -f $sundials/usr/include/cvode/cvode.h ]]; then
    rm -rf "$sundials" "$BUILD"/libsundials-dev_*.deb
    # apt-get download as root warns that the _apt user cannot write here; harmless.
    download() { (cd "$BUILD" && apt-get download -qq libsundials-dev) >>"$log" 2>&1; }
    # Without package lists (a fresh container) it fails: as root, read them once and retry.
    download || { [[ $(id -u) == 0 ]] && apt-get update -qq >>"$log" 2>&1 && download; } ||
        fail "apt-get download libsundials-dev failed (as root, apt-get update first)"
    dpkg-deb -x "$BUILD"/libsundials-dev_*.deb "$sundials"
    rm -f "$BUILD"/libsundials-dev_*.deb
fi
major=$(sed -n 's/^#define SUNDIALS_VERSION_MAJOR \([0-9]*\).*/\1/p' "$sundials/usr/include/sundials/sundials_config.h")
[[ $major == 6 ]] || fail "libsundials-dev is SUNDIALS '$major', this build is for SUNDIALS 6 (third_party/reference-fmus-fmusim/CMakeLists.txt)"
cvode_lib=$(find "$sundials/usr/lib" -name libsundials_cvode.a | head -n 1)
[[ -n $cvode_lib ]] || fail "libsundials_cvode.a not in the libsundials-dev package"

if [[ ! -f $BUILD/build/CMakeCache.txt ]]; then
    cmake -S "$SRC" -B "$BUILD/build" -DCMAKE_BUILD_TYPE=Release \
        -DSUNDIALS_INCLUDE_DIR="$sundials/usr/include" \
        -DSUNDIALS_CVODE_LIBRARY="$cvode_lib" >>"$log" 2>&1 || fail "cmake configure failed"
fi
cmake --build "$BUILD/build" -j1 >>"$log" 2>&1 || fail "cmake --build failed"
[[ -x $BUILD/build/fmusim ]] || fail "no $BUILD/build/fmusim after the build"
echo "$BUILD/build/fmusim"
