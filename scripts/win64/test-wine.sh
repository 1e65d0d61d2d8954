#!/usr/bin/env bash
# Runs the same stroke through the linux64 .so (natively) and the win64 DLL (under wine)
# with tests/host/fmu_host.c, through the fmi2* and the fmi3* functions, and checks that all
# four give the same peak output.
#
# usage: test-wine.sh DLL_PATH SO_PATH GUID VR_S VR_V VR_F
# env:   AMPLITUDE FREQ STEP DURATION (host arguments), REL_TOL (default 1e-9), WINEPREFIX
# exit:  0 match, 1 mismatch or error, 77 gcc/mingw/wine missing
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO_ROOT=$(cd "$HERE/../.." && pwd)
skip() { echo "test-wine: SKIPPED: $*" >&2; exit 77; }

(($# == 6)) || { echo "usage: $0 DLL_PATH SO_PATH GUID VR_S VR_V VR_F" >&2; exit 1; }
dll=$(realpath "$1") so=$(realpath "$2")
shift 2
host_args=("$@" "${AMPLITUDE:-0.002}" "${FREQ:-5}" "${STEP:-0.001}" "${DURATION:-1}")
for tool in gcc x86_64-w64-mingw32-gcc wine; do
    command -v "$tool" >/dev/null || skip "$tool not found (apt-get install gcc gcc-mingw-w64-x86-64 wine64 wine)"
done

out=${WIN64_BUILD_DIR:-$REPO_ROOT/target/win64-build}/host
mkdir -p "$out"
src=$REPO_ROOT/tests/host/fmu_host.c
gcc -std=c99 -O2 -Wall -Wextra -o "$out/fmu_host" "$src" -ldl -lm
# -static: the exe must not depend on MinGW runtime DLLs that wine cannot find.
x86_64-w64-mingw32-gcc -std=c99 -O2 -Wall -Wextra -static -o "$out/fmu_host.exe" "$src"

linux=$("$out/fmu_host" "$so" "${host_args[@]}")
linux3=$(FMU_HOST_FMI=3 "$out/fmu_host" "$so" "${host_args[@]}")
# Own prefix under /tmp: works as root in CI, where $HOME's prefix may be missing or foreign.
# The first run creates it (several seconds); Mono/Gecko installers are switched off.
export WINEPREFIX=${WINEPREFIX:-/tmp/wine-fmu-host-$(id -u)} WINEARCH=win64 WINEDEBUG=-all \
    WINEDLLOVERRIDES="mscoree,mshtml="
# wine maps / to drive Z:; Windows text-mode stdout ends lines with \r. WINEDEBUG is set
# above, and wine passes FMU_HOST_FMI on to the program like any environment variable.
windows=$(wine "$out/fmu_host.exe" "Z:${dll//\//\\}" "${host_args[@]}" | tr -d '\r')
windows3=$(FMU_HOST_FMI=3 wine "$out/fmu_host.exe" "Z:${dll//\//\\}" "${host_args[@]}" | tr -d '\r')

echo "linux64 peak: $linux (FMI 2.0), $linux3 (FMI 3.0)" >&2
echo "win64   peak: $windows (FMI 2.0), $windows3 (FMI 3.0)" >&2
same() { # what, a, b: relative difference within REL_TOL
    awk -v what="$1" -v a="$2" -v b="$3" -v tol="${REL_TOL:-1e-9}" '
        function abs(x) { return x < 0 ? -x : x }
        BEGIN {
            m = abs(a) > abs(b) ? abs(a) : abs(b)
            rel = m > 0 ? abs(a - b) / m : 0
            printf "%s: relative difference %.3g (tolerance %g)\n", what, rel, tol > "/dev/stderr"
            exit !(rel <= tol)
        }' || { echo "test-wine: FAILED: $1 differ" >&2; exit 1; }
}
same "linux64 and win64 (FMI 2.0)" "$linux" "$windows"
same "linux64 and win64 (FMI 3.0)" "$linux3" "$windows3"
# One library, one implementation: the two standards' functions give the same bits.
[[ $linux == "$linux3" && $windows == "$windows3" ]] ||
    { echo "test-wine: FAILED: the fmi2 and fmi3 functions of one binary differ" >&2; exit 1; }
echo "test-wine: OK" >&2
