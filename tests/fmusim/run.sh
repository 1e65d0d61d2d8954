#!/usr/bin/env bash
# The fmusim check: builds the Reference FMUs' fmusim (scripts/build-fmusim.sh, a no-op when
# built) and runs test_fmusim.py with pytest in the FMPy harness' venv (tests/fmpy/run.sh
# makes it), which compares fmusim's runs of the FMI 2.0 and FMI 3.0 FMUs with each other and
# with the `tensioner` rig.
#
# usage: tests/fmusim/run.sh [pytest arguments]
# needs: the two FMUs (HYDRAULIC_TENSIONER_FMU, HYDRAULIC_TENSIONER_FMU3; default
#        target/fmu/HydraulicTensioner.fmu and HydraulicTensioner-fmi3.fmu), the `tensioner`
#        CLI (TENSIONER_BIN), and what scripts/build-fmusim.sh needs.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
FMUSIM=$("$ROOT/scripts/build-fmusim.sh")
export FMUSIM
# tests/fmpy/run.sh sets up the venv and runs pytest from tests/fmpy; the path given here
# makes it collect this directory only (with its own conftest.py).
exec "$ROOT/tests/fmpy/run.sh" "$HERE" "$@"
