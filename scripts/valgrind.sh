#!/usr/bin/env bash
# The Rust test suites under valgrind memcheck: no invalid read or write, no use of
# uninitialized memory, no leak (definite or indirect) - in particular over instantiate/free
# cycles. Release builds run by memcheck with --error-exitcode=1 --leak-check=full
# --track-origins=yes; a binary fails on any memcheck error or on a failed test.
# (The FMPy suite under memcheck, through the packed FMU's .so: scripts/valgrind-fmpy.sh.)
#
# usage: scripts/valgrind.sh [--quick]          needs: valgrind (Debian: apt-get install valgrind)
#
#   no flag (by hand, ~7 min with the build on 2 cores, 85 s of it memcheck): a release build
#     WITH debug info (CARGO_PROFILE_RELEASE_DEBUG: stacks with file:line) in its own target
#     directory (VALGRIND_TARGET_DIR, default target/valgrind), and every test binary of the
#     FMU crate (src/ unit tests, among them the C API tests of src/fmi2/tests/; tests/*.rs)
#     and of tensioner-hardening: random call sequences (PROPTEST_CASES, default 48), the fuzz
#     corpus and regression replay, instantiate/free cycles, concurrency (8 threads x 4
#     instances; 1000 steps each), the extreme-operation scenarios, the quick soak (0.2 s
#     simulated); with communication steps capped at 0.02 s (HARDENING_SHORT_STEPS: the
#     1e300 s regression input alone is half a million integrator steps) and without the two
#     grids (729 extreme cases, 216 rig-versus-FMU cases: 10 and more minutes under memcheck).
#   VALGRIND_FULL=1 (the full mode): the same and the two grids, without HARDENING_SHORT_STEPS
#     (ignored with --quick).
#   --quick (CI, scripts/test-all.sh; ~2 min on 2 cores after its hardening step: ~1 min to
#     build the lib's unit-test binary, ~1 min of memcheck): the release build WITHOUT debug
#     info in the ordinary target directory (VALGRIND_TARGET_DIR, else CARGO_TARGET_DIR, else
#     cargo's default), i.e. the very binaries `cargo test --release -p tensioner-hardening`
#     built just before (stacks then name functions, without file:line: rerun without
#     --quick for those). It runs, picked by the test harness' name filters:
#       - hydraulic_tensioner (lib unit tests), filters `fmi2::` and `fmi3::`: the C API tests
#         of both standards (src/fmi2/tests/, src/fmi3/tests.rs and the exports, logging and
#         state unit tests);
#       - every test binary of tensioner-hardening as above (call sequences with
#         PROPTEST_CASES=48 instead of CI's 256, corpus and regression replay, lifecycle =
#         the instantiate/free cycles, concurrency, quick soak, extreme scenarios) with
#         --skip extreme_operation_grid; rig_vs_fmu is not run (one test, the 216-case grid).
#     Left out, and why: the lib's other unit tests and tests/{physics,solver,paper_fit}.rs
#     (safe-Rust numerics with no FFI or unsafe code, whose three extra LTO links alone would
#     cost about a minute more to build), and the two grids (the same C API paths as the
#     scenarios, repeated over hundreds of cases). The no-flag and full modes cover them.
#
# Logs: <target dir>/valgrind-<binary>.log, one per test binary.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
quick=0
for arg in "$@"; do
    case $arg in
        --quick) quick=1 ;;
        *) echo "usage: $0 [--quick]" >&2; exit 2 ;;
    esac
done
command -v valgrind >/dev/null || { echo "valgrind: not installed (apt-get install valgrind)" >&2; exit 1; }

if ((quick)); then
    if [[ -n ${VALGRIND_TARGET_DIR:-} ]]; then export CARGO_TARGET_DIR=$VALGRIND_TARGET_DIR; fi
    # The two builds: hardening exactly as test-all.sh's step before (nothing to do there),
    # and the lib's unit-test binary (the only new compilation).
    builds=("-p tensioner-hardening" "-p hydraulic-tensioner --lib")
else
    export CARGO_PROFILE_RELEASE_DEBUG=true
    export CARGO_TARGET_DIR=${VALGRIND_TARGET_DIR:-$ROOT/target/valgrind}
    builds=("-p hydraulic-tensioner -p tensioner-hardening")
fi
target_dir=$(cargo metadata --format-version 1 --no-deps |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
list=$(mktemp)
trap 'rm -f "$list"' EXIT
build_started=$SECONDS
for b in "${builds[@]}"; do
    # Diagnostics go to stderr rendered; the JSON artifact lines on stdout name the binaries.
    # shellcheck disable=SC2086 # $b is a list of cargo arguments
    cargo test --release --no-run --quiet --message-format=json-render-diagnostics $b |
        python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("profile", {}).get("test") and m.get("executable"):
        print(m["target"]["name"], m["executable"])
' >>"$list"
done
echo "valgrind: built $(wc -l <"$list") test binaries in $((SECONDS - build_started)) s"

# shellcheck disable=SC2054 # the commas are inside valgrind's option values
vg=(valgrind --quiet --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect
    --show-leak-kinds=definite,indirect --track-origins=yes --fair-sched=yes)
export PROPTEST_CASES=${PROPTEST_CASES:-48}
full=${VALGRIND_FULL:-}
if ((quick)); then full=; fi # --quick wins over VALGRIND_FULL
[[ -n $full ]] || export HARDENING_SHORT_STEPS=1
failed=0
ran=0
tests=0
started=$SECONDS
run() { # name, binary, test-harness args...
    local name bin=$2 log status=0 result passed
    name=$(basename "$bin")
    log="$target_dir/valgrind-$name.log"
    shift 2
    local t0=$SECONDS
    "${vg[@]}" "$bin" --test-threads=1 "$@" >"$log" 2>&1 || status=$?
    result=$(grep -E '^test result' "$log" | tail -1 || true)
    passed=$(sed -nE 's/^test result: [a-zA-Z]+\. ([0-9]+) passed.*/\1/p' <<<"$result")
    tests=$((tests + ${passed:-0}))
    if ((status == 0)); then
        echo "valgrind: $name${*:+ $*}: clean ($((SECONDS - t0)) s; $result)"
    else
        # 1: memcheck found an error (--error-exitcode); anything else: the tests failed.
        if ((status == 1)); then
            echo "valgrind: $name: FAILED: memcheck errors (log: $log)"
        else
            echo "valgrind: $name: FAILED: tests failed, exit $status (log: $log)"
        fi
        grep -E '==[0-9]+==|panicked|test result' "$log" | head -60
        failed=$((failed + 1))
    fi
    ran=$((ran + 1))
}
while read -r name bin; do
    case $name in
        hydraulic_tensioner)
            if ((quick)); then run "$name" "$bin" fmi2:: fmi3::; else run "$name" "$bin"; fi
            ;;
        extreme)
            if [[ -n $full ]]; then
                run "$name" "$bin"
            else
                run "$name" "$bin" --skip extreme_operation_grid
            fi
            ;;
        rig_vs_fmu)
            if [[ -n $full ]]; then
                run "$name" "$bin"
            else
                echo "valgrind: $name: skipped (VALGRIND_FULL=1 runs it)"
            fi
            ;;
        *) run "$name" "$bin" ;; # ignored tests (the one-hour soak) stay ignored
    esac
done <"$list"
echo "valgrind: $ran test binaries ($tests tests passed), $failed failed, in $((SECONDS - started)) s of memcheck"
((failed == 0))
