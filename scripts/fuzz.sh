#!/usr/bin/env bash
# Runs the libFuzzer target fuzz/fuzz_targets/api_calls.rs (random FMI call sequences on the
# C API, AddressSanitizer + LeakSanitizer, the invariants of hardening/src/calls/) for a
# bounded time, from the committed seeds and regression inputs. New inputs go to a scratch
# corpus (fuzz/target/corpus-work, kept between runs), never into the committed directories;
# a crash is saved under fuzz/artifacts/api_calls/ and fails the run: minimize it
# (`cargo fuzz tmin api_calls <file>`), commit it under fuzz/regressions/api_calls/ and fix.
#
# usage: scripts/fuzz.sh [SECONDS] [-- extra libFuzzer flags]     (default 90 s)
#   FUZZ_STABLE=1: take the fallback path (stable + RUSTC_BOOTSTRAP, no cargo-fuzz) anyway.
#   CI runs the default; by hand e.g. `scripts/fuzz.sh 3600 -- -jobs=2 -workers=2`.
#
# Toolchain: libFuzzer needs unstable flags (-Z sanitizer). Nightly if rustup has it, else the
# stable toolchain with RUSTC_BOOTSTRAP=1 (its ASan runtime ships with rust-std). With
# cargo-fuzz installed it builds through `cargo fuzz build`; without, through cargo with the
# same RUSTFLAGS cargo-fuzz 0.13 passes (no install needed). If neither toolchain can build
# it the script says why and exits 0: the corpus is still replayed by
# `cargo test -p tensioner-hardening --test corpus` on any toolchain.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=90
if [[ $# -gt 0 && $1 != -- ]]; then
    seconds=$1
    shift
fi
[[ ${1:-} == -- ]] && shift
extra=("$@")
[[ $seconds =~ ^[0-9]+$ ]] || { echo "usage: $0 [SECONDS] [-- libFuzzer flags]" >&2; exit 2; }

cd "$ROOT/fuzz"
export CARGO_TARGET_DIR="$ROOT/fuzz/target"
triple=x86_64-unknown-linux-gnu
if [[ $(uname -m) != x86_64 || $(uname -s) != Linux ]]; then
    echo "fuzz: SKIPPED: the fuzz target is built for $triple only (this is $(uname -sm))"
    exit 0
fi

toolchain=()
if [[ -z ${FUZZ_STABLE:-} ]] && rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    toolchain=(+nightly)
    echo "fuzz: toolchain nightly ($(rustc +nightly --version))"
else
    export RUSTC_BOOTSTRAP=1
    echo "fuzz: no nightly toolchain: stable with RUSTC_BOOTSTRAP=1 ($(rustc --version))"
fi

build_log=$(mktemp)
trap 'rm -f "$build_log"' EXIT
if [[ -z ${FUZZ_STABLE:-} ]] && cargo fuzz --version >/dev/null 2>&1; then
    built=$(cargo "${toolchain[@]}" fuzz build api_calls >"$build_log" 2>&1 && echo yes || echo no)
else
    echo "fuzz: cargo-fuzz not installed: building with its flags directly"
    rustflags="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4"
    rustflags+=" -Cllvm-args=-sanitizer-coverage-inline-8bit-counters"
    rustflags+=" -Cllvm-args=-sanitizer-coverage-pc-table"
    rustflags+=" -Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing"
    rustflags+=" -Cllvm-args=-simplifycfg-branch-fold-threshold=0 -Zsanitizer=address"
    rustflags+=" -Cllvm-args=-sanitizer-coverage-stack-depth -Cdebug-assertions -Ccodegen-units=1"
    built=$(RUSTFLAGS="$rustflags" cargo "${toolchain[@]}" build --release --target "$triple" \
        --bin api_calls >"$build_log" 2>&1 && echo yes || echo no)
fi
if [[ $built != yes ]]; then
    tail -20 "$build_log"
    echo "fuzz: SKIPPED: the fuzz target does not build with this toolchain (log above);"
    echo "      the committed corpus is replayed by cargo test -p tensioner-hardening --test corpus"
    exit 0
fi
binary="$CARGO_TARGET_DIR/$triple/release/api_calls"

work="$CARGO_TARGET_DIR/corpus-work"
mkdir -p "$work" "$ROOT/fuzz/artifacts/api_calls"
log="$CARGO_TARGET_DIR/fuzz-last.log"
echo "fuzz: api_calls for ${seconds}s (log: $log)"
set +e
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} "$binary" \
    -artifact_prefix="$ROOT/fuzz/artifacts/api_calls/" \
    -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -print_final_stats=1 \
    "${extra[@]}" "$work" corpus/api_calls regressions/api_calls >"$log" 2>&1
rc=$?
set -e
grep -E 'INITED|DONE|^Done|stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$log" || true
if ((rc != 0)); then
    grep -E -A20 'ERROR|panicked|invariant violated|SUMMARY' "$log" | head -60
    echo "fuzz: FAILED (exit $rc); reproducer(s):"
    ls -1 "$ROOT/fuzz/artifacts/api_calls/" | sed 's/^/  fuzz\/artifacts\/api_calls\//'
    exit 1
fi
echo "fuzz: no crash, hang, leak or invariant violation in ${seconds}s"
