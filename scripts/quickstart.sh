#!/usr/bin/env bash
# Builds the FMU and runs the main job on the built-in defaults: the paper's baseline case
# (100 Hz, 0.2 mm, 0.035 mm gap, 100 degC, 0.1 % air) on the test rig, then every published
# case of the paper (built into the program from data/paper/reported-results.json). Needs
# nothing beside the repository. The win64 DLL is included when Debian's cross toolchain is
# installed; the last line of the packing says which platforms went into the FMU.
#
# usage: scripts/quickstart.sh [--no-win64]
#   --no-win64  pack linux64 only, as on a machine without the cross toolchain
#               (scripts/test-all.sh passes it: its own steps build and test the DLL)
#
# The build tools' own progress lines (cargo's "Compiling ...") go to target/quickstart-build.log,
# shown in full only when a step fails.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
pack_flags=()
for arg in "$@"; do
    case $arg in
        --no-win64) pack_flags=(--no-win64) ;;
        *) echo "usage: $0 [--no-win64]" >&2; exit 2 ;;
    esac
done

mkdir -p target
log=target/quickstart-build.log
: >"$log"

# Runs "$@" with its stderr in the log; on failure prints the log and stops.
quietly() {
    if ! "$@" 2>>"$log"; then
        echo "quickstart: '$*' failed; its output:" >&2
        cat "$log" >&2
        exit 1
    fi
}

echo "Building (a few minutes on a fresh machine; build output in $log) ..."
quietly cargo build --release --quiet -p fmu-pack -p tensioner-cli
# The two programs are run as built, not through `cargo run -p` one at a time: cargo unifies
# the dependencies' features over the packages of each invocation, so building one alone
# after both rebuilt it (some 40 s each, twice).
# (The repository sets no target-dir of its own: cargo's is CARGO_TARGET_DIR or target/.)
release=${CARGO_TARGET_DIR:-target}/release
fmu=$(quietly "$release/fmu-pack" "${pack_flags[@]}")
# fmu-pack's own messages (win64 skipped or built, the platforms), not the compilers'.
grep '^fmu-pack: \(win64\|platforms\)' "$log" || true
# fmu-pack writes the FMI 3.0 archive beside the FMI 2.0 one.
fmu3=${fmu%.fmu}-fmi3.fmu
echo "FMU: $fmu (FMI 2.0), $fmu3 (FMI 3.0)"
echo
"$release/tensioner" rig --plot target/baseline-loop.png
echo
"$release/tensioner" paper
echo
echo "FMU: $fmu, $fmu3   loop plot: target/baseline-loop.png"
