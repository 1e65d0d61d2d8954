#!/usr/bin/env bash
# The one test command: every check CI runs, in order, stopping at the first failure.
#
#   1. cargo fmt --check, cargo clippy -D warnings (whole workspace, all targets)
#   2. cargo test (whole workspace but fmu-tests, which needs the packed FMU); the hardening
#      suite in release; the quick memcheck of the C API tests and the hardening suite on
#      those release binaries (scripts/valgrind.sh --quick, ~2.5 min), and beside it, on the
#      core memcheck leaves idle, 60 s of libFuzzer on the C API under ASan/LSan
#      (scripts/fuzz.sh)
#   3. (within 4) the win64 DLL built by Debian's rustc 1.63 (scripts/win64/build-dll.sh):
#      1.63 breakage fails here, not at release
#   4. fmu-pack --require-win64, twice: the two FMI 2.0 FMUs must be byte-identical, and the
#      two FMI 3.0 ones (reproducible)
#   5. the win64 DLL from the FMU under wine against the linux64 .so from the FMU
#      (scripts/win64/test-wine.sh)
#   6. fmu-tests: the FMUs (FMI 2.0 and 3.0) imported by rust-fmi
#   7. the FMPy harness (tests/fmpy/run.sh): validate_fmu, simulate_fmu vs the rig, the FMI 3.0
#      FMU against the FMI 2.0 one (test_fmi3.py)
#   8. fmusim, the Reference FMUs' importer, built from third_party/reference-fmus-fmusim/
#      (scripts/build-fmusim.sh, ~5 s) and run on both FMUs in CS, ME CVODE and ME Euler,
#      against each other and the rig (tests/fmusim/run.sh, ~2 s)
#   9. a quick part of the FMPy harness with CPython under memcheck, failing only on errors
#      and leaks of the FMU's HydraulicTensioner.so (scripts/valgrind-fmpy.sh --quick, ~1.5 min,
#      run beside 8 and 10)
#  10. the chain-drive example's CI case (examples/chain-drive/run.sh --short): the FMU in a
#      running timing drive on Exudyn (its own venv), physics tests of the fast drive, a few
#      ms of the detailed drive, the coupling tests; ~2-4 min
#  11. the README's first command (scripts/quickstart.sh --no-win64) in a copy of the
#      repository in a fresh temporary folder with nothing beside it: the product needs no
#      ../shared; then,
#      with the release `tensioner` it built: docs/cli.md's examples checked against the
#      program (scripts/cli-examples.py --check), and params/paper-fit.json and .ssv must be
#      what `tensioner fit --paper --write-params` writes (the identification is the product's)
#
# usage: scripts/test-all.sh [--no-win64]
#   --no-win64  skip 3 and 5 and pack without the DLL (for machines without the cross
#               toolchain; CI never passes it)
#
# First it installs the Debian packages it needs that are missing (as root; otherwise it
# prints the apt-get line and stops), so the same command works on a fresh machine (CI's
# .ci/run runs exactly this) and costs nothing where everything is there:
#   libclang-dev clang        bindgen in the `fmi` crate (fmu-tests' rust-fmi importer)
#   rustc cargo               Debian's rustc 1.63 / cargo 1.65: the toolchain of the win64 DLL
#   libstd-rust-dev-windows   ... and its x86_64-pc-windows-gnu standard library
#   gcc-mingw-w64-x86-64      the DLL's linker, and the wine test's host .exe
#   wine64 wine               runs that .exe and the DLL
#   python3 python3-venv      the FMPy harness' virtual environment (tests/fmpy/.venv)
#   valgrind                  memcheck (scripts/valgrind.sh, scripts/valgrind-fmpy.sh)
#   jq                        one example of docs/cli.md (scripts/cli-examples.py)
#   cmake make pkg-config     fmusim's build (scripts/build-fmusim.sh; it fetches SUNDIALS 6's
#                             CVODE as the libsundials-dev .deb with apt-get download, unpacked
#                             there, not installed: installing it pulls in MPI and PETSc)
#   libxml2-dev zlib1g-dev    ... fmusim's model-description parser and unzip
#   libminizip-dev
# The machine's own Rust toolchain (rustup: cargo, rustfmt, clippy) is assumed.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

win64=1
for arg in "$@"; do
    case $arg in
        --no-win64) win64=0 ;;
        *) echo "usage: $0 [--no-win64]" >&2; exit 2 ;;
    esac
done

started=$SECONDS
step() { printf '\n==> [%ss] %s\n' "$((SECONDS - started))" "$*"; }

# Two long checks run on one core each (valgrind serializes a program's threads; libFuzzer
# here is one process): each runs beside other steps, on the core those leave idle, instead
# of after them. `beside NAME CMD...` starts CMD in the background with its output in a log;
# `joined NAME` waits for it, prints the log and fails the run if it failed. Whatever is still
# running when the script exits (a failure elsewhere) is stopped.
logs=$(mktemp -d)
declare -A background=()
beside() {
    local name=$1
    shift
    "$@" >"$logs/$name.log" 2>&1 &
    background[$name]=$!
}
joined() {
    local name=$1 status=0
    wait "${background[$name]}" || status=$?
    unset "background[$name]"
    cat "$logs/$name.log"
    ((status == 0)) || { echo "FAILED: $name (exit $status; its output above)" >&2; exit 1; }
}
unpacked=
cleanup() {
    local pid
    for pid in "${background[@]}"; do kill "$pid" 2>/dev/null || true; done
    rm -rf "$logs" ${unpacked:+"$unpacked"}
}
trap cleanup EXIT

packages=(libclang-dev clang python3 python3-venv valgrind jq
    cmake make pkg-config libxml2-dev zlib1g-dev libminizip-dev)
if ((win64)); then
    packages+=(rustc cargo libstd-rust-dev-windows gcc-mingw-w64-x86-64 wine64 wine)
fi
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
    step "installing ${missing[*]}"
    install=(apt-get install -y -qq --no-install-recommends "${missing[@]}")
    if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        "${install[@]}" >/dev/null
    else
        echo "missing Debian packages; as root run: ${install[*]}" >&2
        exit 1
    fi
fi
# Debian's cargo (1.65) lands in /usr/bin: rustup's must come first for everything but the
# win64 scripts, which call /usr/bin/cargo by its full path.
if [[ -d ${CARGO_HOME:-$HOME/.cargo}/bin ]]; then
    export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
fi

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "cargo test --workspace (but fmu-tests, and the hardening suite, run in release below)"
cargo test --workspace --exclude fmu-tests --exclude tensioner-hardening

step "hardening: property, extreme-grid, soak, concurrency, rig-vs-FMU tests (release)"
cargo test --release -p tensioner-hardening

step "memcheck, quick: C API tests, instantiate/free cycles, call sequences, corpus, concurrency (scripts/valgrind.sh --quick); beside it, 60 s of libFuzzer on the C API under AddressSanitizer/LeakSanitizer (scripts/fuzz.sh)"
# The release binaries of the step above (no new build but the lib's unit tests). The fuzzer
# builds in its own target directory (fuzz/target) and reports after memcheck.
beside fuzz scripts/fuzz.sh 60
scripts/valgrind.sh --quick
echo "--- the fuzzer, run beside memcheck:"
joined fuzz

if ((win64)); then
    # The DLL is built by Debian's rustc 1.63 (scripts/win64/build-dll.sh) inside the packing:
    # 1.63 breakage fails there. scripts/win64/check-163.sh, the same build for linux, is for
    # machines without the cross toolchain; here it would compile the crate a second time.
    pack_flags=(--require-win64)
else
    pack_flags=(--no-win64)
fi

step "fmu-pack ${pack_flags[*]} (twice: the archives must be byte-identical)"
# Debug builds of fmu-pack and the CLI: their dependencies are built already by the tests
# above, and neither does heavy work (fmu-pack builds the FMU's library in release itself).
cargo build --quiet -p fmu-pack -p tensioner-cli
target_dir=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
# fmu-pack prints the FMI 2.0 archive's path; the FMI 3.0 one is NAME-fmi3.fmu next to it.
fmu=$("$target_dir/debug/fmu-pack" "${pack_flags[@]}")
fmu3=${fmu%.fmu}-fmi3.fmu
again="$target_dir/fmu/reproducibility-check.fmu"
"$target_dir/debug/fmu-pack" "${pack_flags[@]}" --output "$again" >/dev/null
for pair in "$fmu $again" "$fmu3 ${again%.fmu}-fmi3.fmu"; do
    read -r first second <<<"$pair"
    sha_a=$(sha256sum <"$first" | cut -d' ' -f1)
    sha_b=$(sha256sum <"$second" | cut -d' ' -f1)
    rm -f "$second"
    echo "sha256 $sha_a $first"
    [[ $sha_a == "$sha_b" ]] || { echo "FAILED: packing twice gave different archives: $first ($sha_b)" >&2; exit 1; }
done

if ((win64)); then
    step "win64 DLL under wine vs linux64 .so (scripts/win64/test-wine.sh)"
    unpacked=$(mktemp -d) # removed by cleanup on exit
    python3 -m zipfile -e "$fmu" "$unpacked"
    # GUID and value references from the packed model description, not retyped here.
    read -r guid vr_s vr_v vr_f < <(python3 - "$unpacked/modelDescription.xml" <<'EOF'
import sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
vr = {v.get("name"): v.get("valueReference") for v in root.iter("ScalarVariable")}
print(root.get("guid"), vr["plunger.s"], vr["plunger.v"], vr["plunger.F"])
EOF
)
    scripts/win64/test-wine.sh "$unpacked/binaries/win64/HydraulicTensioner.dll" \
        "$unpacked/binaries/linux64/HydraulicTensioner.so" "$guid" "$vr_s" "$vr_v" "$vr_f"
fi

step "fmu-tests (the FMUs through rust-fmi, FMI 2.0 and 3.0)"
HYDRAULIC_TENSIONER_FMU=$fmu HYDRAULIC_TENSIONER_FMU3=$fmu3 cargo test -p fmu-tests

step "FMPy harness (tests/fmpy/run.sh)"
HYDRAULIC_TENSIONER_FMU=$fmu HYDRAULIC_TENSIONER_FMU3=$fmu3 TENSIONER_BIN="$target_dir/debug/tensioner" tests/fmpy/run.sh

# FMPy under memcheck runs beside fmusim and the chain drive (it reads the packed FMU, which
# the quickstart repacks: it is joined before that).
step "FMPy under memcheck, quick, scoped to HydraulicTensioner.so (scripts/valgrind-fmpy.sh --quick): started, it reports after the chain drive"
HYDRAULIC_TENSIONER_FMU=$fmu TENSIONER_BIN="$target_dir/debug/tensioner" beside fmpy-memcheck scripts/valgrind-fmpy.sh --quick

step "fmusim (Reference FMUs v0.0.39) on the FMI 2.0 and 3.0 FMUs, CS and ME (tests/fmusim/run.sh)"
HYDRAULIC_TENSIONER_FMU=$fmu HYDRAULIC_TENSIONER_FMU3=$fmu3 TENSIONER_BIN="$target_dir/debug/tensioner" tests/fmusim/run.sh


step "chain-drive example, CI case (examples/chain-drive/run.sh --short)"
drive_out=$(HYDRAULIC_TENSIONER_FMU=$fmu examples/chain-drive/run.sh --short | tail -n 1)
python3 - "$drive_out/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
need = ["peak_slack_tension_N", "peak_tensioner_force_N", "real_time_factor", "fmu_time_share"]
missing = [k for k in need if not isinstance(s.get(k), (int, float))]
assert not missing, f"summary.json lacks {missing}"
print("chain drive:", ", ".join(f"{k} = {s[k]:.4g}" for k in need))
EOF

step "FMPy under memcheck (run beside fmusim and the chain drive)"
joined fmpy-memcheck

step "README's first command in a copy of the repository with nothing beside it (scripts/quickstart.sh)"
# The tracked files (and new, not ignored ones) of this work tree, copied into an empty
# temporary folder: no ../shared, no target/. The build cache is shared (CARGO_TARGET_DIR)
# only to save compile time; it holds no sources, and the binaries are rebuilt from the
# copy's path, so a path fixed at build time would point into the empty folder. linux64 only
# (--no-win64), as on a fresh machine without the cross toolchain: steps 3-5 built and tested
# the DLL, and rebuilding it from the copy's path cost about a minute.
alone=$(mktemp -d)
mkdir "$alone/HydraulicTensioner"
git ls-files -z --cached --others --exclude-standard | while IFS= read -r -d '' f; do
    [[ -e $f ]] && printf '%s\0' "$f"
done | tar --null -T - -cf - | tar -xf - -C "$alone/HydraulicTensioner"
(cd "$alone/HydraulicTensioner" &&
    CARGO_TARGET_DIR="$target_dir" scripts/quickstart.sh --no-win64) |
    tee "$alone/quickstart.out"
grep -q 'worst |error|' "$alone/quickstart.out" || { echo "FAILED: quickstart printed no paper comparison" >&2; exit 1; }
rm -rf "$alone"

# The quickstart built the release `tensioner` from the same sources: the two checks that run
# the program at length use it (in the debug build the examples alone took over a minute).
step "docs/cli.md's examples are the program's output (scripts/cli-examples.py --check, the quickstart's release build)"
python3 scripts/cli-examples.py --check --tensioner "$target_dir/release/tensioner"

step "params/paper-fit.json and .ssv are tensioner fit --paper's output (the quickstart's release build)"
fitted=$(mktemp -d)
"$target_dir/release/tensioner" fit --paper --write-params "$fitted/paper-fit.json" >/dev/null
"$target_dir/release/tensioner" fit --paper --write-params "$fitted/paper-fit.ssv" >/dev/null
for f in paper-fit.json paper-fit.ssv; do
    cmp "$fitted/$f" "params/$f" ||
        { echo "FAILED: params/$f is not tensioner fit --paper's result: regenerate it with tensioner fit --paper --write-params params/$f" >&2; exit 1; }
done
rm -rf "$fitted"
