#!/usr/bin/env bash
# The chain-drive example: the hydraulic tensioner FMU in a running four-cylinder DOHC timing
# drive on Exudyn.
#
#   examples/chain-drive/run.sh --short   the CI case: pytest tests/test_drive.py (static
#                                         equilibrium, chain speed, power balance, step
#                                         convergence, a few ms of the detailed drive), then
#                                         the fast drive at 3000 rpm
#   examples/chain-drive/run.sh           the long run: fast drive 1000-6000 rpm (parallel
#                                         jobs, progress bar), detailed drive at two speeds
#   ... --coupling explicit|stabilised|force-driven
#                                         the fast drive's coupling (default stabilised; the
#                                         detailed drive stays stabilised: force-driven is
#                                         built for the fast drive only)
#
# Prints the folder it wrote (it holds summary.json). env: HYDRAULIC_TENSIONER_FMU (default
# target/fmu/HydraulicTensioner.fmu, built with cargo when missing), CHAIN_DRIVE_OUT (the
# output folder, default target/chain-drive/<short|long>-<date>), CHAIN_DRIVE_JOBS (2).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
mode=long
coupling=stabilised
while [[ $# -gt 0 ]]; do
    case $1 in
        --short) mode=short ;;
        --coupling) coupling=${2:?--coupling needs explicit, stabilised or force-driven}; shift ;;
        --coupling=*) coupling=${1#--coupling=} ;;
        *) echo "chain-drive: unknown argument $1 (--short, --coupling C)" >&2; exit 2 ;;
    esac
    shift
done

export HYDRAULIC_TENSIONER_FMU=${HYDRAULIC_TENSIONER_FMU:-$ROOT/target/fmu/HydraulicTensioner.fmu}
if [[ ! -f $HYDRAULIC_TENSIONER_FMU ]]; then
    echo "chain-drive: $HYDRAULIC_TENSIONER_FMU missing: cargo run --release -p fmu-pack" >&2
    (cd "$ROOT" && cargo run --release --quiet -p fmu-pack) >&2
fi
PY=$("$HERE/setup_venv.sh")
OUT=${CHAIN_DRIVE_OUT:-$ROOT/target/chain-drive/$mode-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$OUT"
JOBS=${CHAIN_DRIVE_JOBS:-2}
status=0
# Run outside the installed package: exudyn's `types` subpackage shadows the standard
# library's when exudyn's folder is the working directory.
cd "$HERE"
if [[ $mode == short ]]; then
    # the drive's physics and the coupling tests (tests/test_coupling.py)
    "$PY" -m pytest -q -p no:cacheprovider tests/test_drive.py tests/test_coupling.py >&2
    "$PY" drive_job.py --level fast --rpm 3000 --settle-revs 2 --revs 1 --coupling "$coupling" \
        --out "$OUT" >/dev/null
    "$PY" bench.py --short --out "$OUT/bench.json" >&2
else
    # fast drive 1000-6000 rpm, detailed drive at two speeds (1 settling + 1 recorded
    # revolution each), fast vs detailed at 3000 rpm, the bench
    DRPM=${CHAIN_DRIVE_DETAILED_RPM:-3000,4000}
    echo "chain-drive: fast drive 1000-6000 rpm ($JOBS jobs in parallel)" >&2
    "$PY" sweep.py --out "$OUT/fast-sweep" --rpm 1000,2000,3000,4000,5000,6000 --jobs "$JOBS" \
        --progress --coupling "$coupling" >/dev/null
    echo "chain-drive: detailed drive at $DRPM rpm" >&2
    # a detailed job whose solve fails keeps what it recorded (status 3): the run goes on and
    # ends with that status
    "$PY" sweep.py --out "$OUT/detailed" --level detailed --rpm "$DRPM" --jobs "$JOBS" \
        --progress --settle-revs 1 --revs 1 >/dev/null || status=$?
    [[ $status == 0 || $status == 3 ]] || exit "$status"
    "$PY" compare.py --fast "$OUT/fast-sweep/fast-3000rpm" --detailed "$OUT/detailed/detailed-3000rpm" \
        --out "$OUT/compare" >/dev/null
    "$PY" bench.py --out "$OUT/bench.json" >&2
    "$PY" - "$OUT" <<'PYEOF'
import json, sys, os
out = sys.argv[1]
f = json.load(open(os.path.join(out, "fast-sweep", "summary.json")))
d = json.load(open(os.path.join(out, "detailed", "summary.json")))
c = json.load(open(os.path.join(out, "compare", "compare.json")))
b = json.load(open(os.path.join(out, "bench.json")))
cols = ("rpm", "peak_slack_tension_N", "peak_tight_tension_N", "peak_tensioner_force_N",
        "real_time_factor", "fmu_time_share", "in_model_range")
def per_speed(level, s):
    rows = []
    for j in s["jobs"]:
        js = json.load(open(os.path.join(out, s["folder"], f"{level}-{j['rpm']:g}rpm", "summary.json")))
        rows.append(dict({k: js.get(k) for k in cols}, peak_chain_tension_N=js["peak_chain_tension_N"],
                         solver_error=js.get("solver_error")))
    return rows
f["folder"], d["folder"] = "fast-sweep", "detailed"
s = dict(peak_slack_tension_N=f["peak_slack_tension_N"], peak_tensioner_force_N=f["peak_tensioner_force_N"],
         real_time_factor=f["real_time_factor"], real_time_factor_means=f["real_time_factor_means"] + " (fast drive)",
         fmu_time_share=f["fmu_time_share"],
         peaks_mean="over all fast speeds, 6000 rpm (outside the model's range) included; "
                    "the *_in_model_range_N figures leave out-of-range speeds out",
         peak_slack_tension_in_model_range_N=max(j["peak_slack_tension_N"] for j in f["jobs"] if j["in_model_range"]),
         peak_tensioner_force_in_model_range_N=max(j["peak_tensioner_force_N"] for j in f["jobs"] if j["in_model_range"]),
         fast_against_speed=per_speed("fast", f), detailed_against_speed=per_speed("detailed", d),
         fast_rpm_outside_model_range=f.get("rpm_outside_model_range"),
         fast_vs_detailed_3000rpm=c, bench=b["cases"], fast=f, detailed=d)
json.dump(s, open(os.path.join(out, "summary.json"), "w"), indent=1)
PYEOF
fi
echo "$OUT"
exit "$status"
