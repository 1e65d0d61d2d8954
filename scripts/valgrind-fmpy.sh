#!/usr/bin/env bash
# The FMPy suite (tests/fmpy) under valgrind memcheck, scoped to the FMU's library: CPython
# runs under memcheck (PYTHONMALLOC=malloc, so that every Python object is a malloc block
# memcheck sees) and loads the packed FMU's binaries/linux64/HydraulicTensioner.so through
# fmpy; scripts/valgrind-fmpy.py reads memcheck's XML and fails only on
#   - invalid reads/writes, uses of uninitialised values, invalid or mismatched frees, ...
#     attributed to HydraulicTensioner.so (where they happened, or where the block involved
#     was allocated or freed), and
#   - definitely or indirectly lost blocks allocated by HydraulicTensioner.so,
# and on failed tests. CPython's own reports are out of scope (it has its share under
# memcheck: uninitialised-value uses in its small-int code, objects never freed at exit,
# ld.so's strncmp reading past a block): they are counted, not judged. The exact rule of
# "attributed to" is in scripts/valgrind-fmpy.py's header.
#
# usage: scripts/valgrind-fmpy.sh [--quick] [pytest arguments (default: the selection below)]
#   no flag: the whole FMPy suite (tests/fmpy/*.py): ~3 min of memcheck on 2 cores.
#   --quick (CI, scripts/test-all.sh; ~1.5 min): test_validate_fmu (fmpy's validation,
#     which loads the library and reads its model description), the baseline case of
#     test_peak_force_matches_the_rig (one fmpy.simulate_fmu run: instantiate, parameters,
#     4 000 doSteps with inputs, outputs, free) and test_instances.py (instantiate/free
#     cycles with failed instantiations and refused calls, fmi2Reset, FMU states saved,
#     serialized, restored into the same and another instance, freed; two instances at
#     once). Left out: the other two rig cases (the same calls with other parameter values)
#     and the step-size tests (the same calls again, 44 000 doSteps: 90 s under memcheck).
# env:
#   HYDRAULIC_TENSIONER_FMU  the FMU to test (CI: the one test-all.sh packed); default: packed
#                            here by fmu-pack --no-win64 into <target dir>/fmu/ (fmu-pack's
#                            own default, <repo>/target/fmu, ignores CARGO_TARGET_DIR). For
#                            file:line in the stacks: CARGO_PROFILE_RELEASE_DEBUG=true
#                            CARGO_TARGET_DIR=target/valgrind scripts/valgrind-fmpy.sh
#   TENSIONER_BIN            the rig CLI of the reference values; default: built here
#   FMPY_VENV                the venv of tests/fmpy/run.sh (default tests/fmpy/.venv; made
#                            by run.sh when missing or out of date)
# Output: <target dir>/valgrind-fmpy/memcheck.xml (the XML log) and pytest.log.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
quick=0
if [[ ${1:-} == --quick ]]; then
    quick=1
    shift
fi
command -v valgrind >/dev/null || { echo "valgrind-fmpy: valgrind not installed (apt-get install valgrind)" >&2; exit 1; }

target_dir=$(cargo metadata --format-version 1 --no-deps |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
out=$target_dir/valgrind-fmpy
mkdir -p "$out"
if [[ -z ${HYDRAULIC_TENSIONER_FMU:-} || -z ${TENSIONER_BIN:-} ]]; then
    cargo build --quiet -p fmu-pack -p tensioner-cli
    : "${TENSIONER_BIN:=$target_dir/debug/tensioner}"
fi
if [[ -z ${HYDRAULIC_TENSIONER_FMU:-} ]]; then
    HYDRAULIC_TENSIONER_FMU=$("$target_dir/debug/fmu-pack" --no-win64 \
        --output "$target_dir/fmu/HydraulicTensioner.fmu" 2>"$out/fmu-pack.log") ||
        { cat "$out/fmu-pack.log" >&2; exit 1; }
fi
[[ -f $HYDRAULIC_TENSIONER_FMU ]] || { echo "valgrind-fmpy: $HYDRAULIC_TENSIONER_FMU: no such FMU" >&2; exit 1; }
# Without the CLI the rig comparisons would be xfailed, not run.
[[ -f $TENSIONER_BIN && -x $TENSIONER_BIN ]] || { echo "valgrind-fmpy: $TENSIONER_BIN: no tensioner CLI" >&2; exit 1; }
# Absolute: pytest runs in tests/fmpy.
HYDRAULIC_TENSIONER_FMU=$(realpath "$HYDRAULIC_TENSIONER_FMU")
TENSIONER_BIN=$(realpath "$TENSIONER_BIN")
export HYDRAULIC_TENSIONER_FMU TENSIONER_BIN

# The venv: tests/fmpy/run.sh makes or updates it; --collect-only runs no test.
venv=${FMPY_VENV:-$ROOT/tests/fmpy/.venv}
if [[ ! -x $venv/bin/python ||
    $(cat "$venv/.requirements.sha256" 2>/dev/null) != $(sha256sum tests/fmpy/requirements.txt | cut -d' ' -f1) ]]; then
    tests/fmpy/run.sh --collect-only -q >/dev/null
fi

if (($# == 0 && quick)); then
    set -- test_fmu.py::test_validate_fmu 'test_fmu.py::test_peak_force_matches_the_rig[baseline]' \
        test_instances.py
fi
rm -f "$out/memcheck.xml"
echo "valgrind-fmpy: $HYDRAULIC_TENSIONER_FMU; pytest ${*:-(every test)} under memcheck"
started=$SECONDS
status=0
# --keep-debuginfo: fmpy unloads the library after each run (dlclose); the stacks of leaks
#   reported at exit would otherwise have lost their frames' object and function names.
# --child-silent-after-fork: the CLI runs in a child process (not traced: no
#   --trace-children), which must not write into the parent's XML between fork and exec.
# --error-limit=no: CPython's own reports must not exhaust memcheck's limit before ours.
# No --error-exitcode: scripts/valgrind-fmpy.py decides from the XML.
(
    cd tests/fmpy
    PYTHONMALLOC=malloc OPENBLAS_NUM_THREADS=1 PYTHONDONTWRITEBYTECODE=1 \
        valgrind --tool=memcheck --xml=yes --xml-file="$out/memcheck.xml" \
        --leak-check=full --show-leak-kinds=definite,indirect --track-origins=yes \
        --keep-debuginfo=yes --child-silent-after-fork=yes --error-limit=no --num-callers=40 \
        "$venv/bin/python" -m pytest -p no:cacheprovider -q -rfEsxX "$@"
) >"$out/pytest.log" 2>&1 || status=$?
result=$(grep -E '^[=]* ?[0-9]+ (passed|failed)' "$out/pytest.log" | tail -1 || true)
echo "valgrind-fmpy: pytest exit $status after $((SECONDS - started)) s: ${result:-no summary} (log: $out/pytest.log)"
scope=0
python3 scripts/valgrind-fmpy.py "$out/memcheck.xml" || scope=$?
if ((status != 0)); then
    tail -40 "$out/pytest.log"
    echo "valgrind-fmpy: FAILED: the tests failed under memcheck (exit $status)" >&2
    exit 1
fi
((scope == 0)) || { echo "valgrind-fmpy: FAILED (XML log: $out/memcheck.xml)" >&2; exit 1; }
