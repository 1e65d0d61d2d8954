# shellcheck shell=bash
# Sourced by build-dll.sh and check-163.sh.
#
# Debian's cargo 1.65 cannot load this repository's workspace (edition-2024 manifests
# and a v4 lockfile in the CLI/test members' graphs), so the FMU crate is built from a
# standalone directory: a generated manifest whose [lib] path points back at src/lib.rs,
# the committed scripts/win64/Cargo.lock (v3) and crates vendored by modern cargo.

WIN64_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO_ROOT=$(cd "$WIN64_DIR/../.." && pwd)
BUILD_DIR=${WIN64_BUILD_DIR:-$REPO_ROOT/target/win64-build}
OLD_CARGO=/usr/bin/cargo   # full paths: rustup's shims in PATH would pick 1.95
OLD_RUSTC=/usr/bin/rustc
MSRV=1.63
# Crates whose newest "compatible" version does not build on 1.63 although its
# declared rust-version (if any) says so; applied by --update-lock.
PINS=("serde 1.0.228")

# Exit code 77 = "toolchain missing, skipped" so callers (fmu-pack) can tell it from a failure.
skip() { echo "win64: SKIPPED: $*" >&2; exit 77; }
die() { echo "win64: ERROR: $*" >&2; exit 1; }

need_old_toolchain() {
    [[ -x $OLD_CARGO && -x $OLD_RUSTC ]] ||
        skip "Debian rustc/cargo not found at $OLD_RUSTC, $OLD_CARGO (apt-get install rustc cargo)"
    command -v python3 >/dev/null || skip "python3 not found (needed to generate the manifest)"
}

# Modern cargo is needed for metadata (parses the real workspace) and for vendoring.
find_modern_cargo() {
    local c
    for c in "${MODERN_CARGO:-}" "${CARGO:-}" "${CARGO_HOME:-$HOME/.cargo}/bin/cargo" "$(command -v cargo || true)"; do
        [[ -n $c && -x $c && $c != "$OLD_CARGO" ]] || continue
        # 1.84+ has the rust-version-aware fallback resolver.
        if [[ $("$c" --version) =~ ^cargo\ 1\.([0-9]+) ]] && ((BASH_REMATCH[1] >= 84)); then
            MODERN_CARGO=$c
            return
        fi
    done
    skip "no cargo >= 1.84 found (set MODERN_CARGO=/path/to/cargo)"
}

# usage: prepare_build_dir [--update-lock]
prepare_build_dir() {
    case ${1:-} in "" | --update-lock) ;; *) die "unknown argument '$1' (only --update-lock)" ;; esac
    find_modern_cargo
    mkdir -p "$BUILD_DIR"
    "$MODERN_CARGO" metadata --no-deps --format-version 1 --offline --manifest-path "$REPO_ROOT/Cargo.toml" |
        python3 "$WIN64_DIR/gen-manifest.py" "$REPO_ROOT/Cargo.toml" "$MSRV" >"$BUILD_DIR/Cargo.toml.new"
    # Keep the old file when unchanged so cargo sees nothing new.
    cmp -s "$BUILD_DIR/Cargo.toml.new" "$BUILD_DIR/Cargo.toml" || mv "$BUILD_DIR/Cargo.toml.new" "$BUILD_DIR/Cargo.toml"
    rm -f "$BUILD_DIR/Cargo.toml.new"

    if [[ ${1:-} == --update-lock ]]; then
        rm -f "$BUILD_DIR/Cargo.lock"
        (cd "$BUILD_DIR" && CARGO_RESOLVER_INCOMPATIBLE_RUST_VERSIONS=fallback "$MODERN_CARGO" generate-lockfile)
        local pin name version
        for pin in "${PINS[@]}"; do
            read -r name version <<<"$pin"
            grep -qx "name = \"$name\"" "$BUILD_DIR/Cargo.lock" || continue
            (cd "$BUILD_DIR" && "$MODERN_CARGO" update -p "$name" --precise "$version")
        done
        # cargo 1.65 reads only lockfile versions <= 3.
        grep -qx 'version = 3' "$BUILD_DIR/Cargo.lock" || die "modern cargo wrote a lockfile that is not version 3"
        cp "$BUILD_DIR/Cargo.lock" "$WIN64_DIR/Cargo.lock"
        echo "win64: wrote $WIN64_DIR/Cargo.lock; commit it" >&2
    else
        [[ -f $WIN64_DIR/Cargo.lock ]] || die "$WIN64_DIR/Cargo.lock missing; run build-dll.sh --update-lock"
        cp "$WIN64_DIR/Cargo.lock" "$BUILD_DIR/Cargo.lock"
    fi

    # Vendoring needs the network (or a warm ~/.cargo cache); skip it when the lockfile is unchanged.
    local stamp
    stamp=$(cat "$BUILD_DIR/Cargo.toml" "$BUILD_DIR/Cargo.lock" | sha256sum)
    if [[ ! -d $BUILD_DIR/vendor || $(cat "$BUILD_DIR/vendor.stamp" 2>/dev/null) != "$stamp" ]]; then
        rm -f "$BUILD_DIR/vendor.stamp"
        # --quiet: no "Vendoring ..." lines; stdout (the config snippet to add) is written below.
        (cd "$BUILD_DIR" && "$MODERN_CARGO" vendor --quiet --locked vendor >/dev/null) ||
            die "cargo vendor failed; if the FMU crate's [package] or dependencies changed, run $WIN64_DIR/build-dll.sh --update-lock and commit scripts/win64/Cargo.lock"
        echo "$stamp" >"$BUILD_DIR/vendor.stamp"
    fi

    # Absolute paths, so nothing depends on where cargo is started from.
    cat >"$BUILD_DIR/cargo-config.toml" <<EOF
[source.crates-io]
replace-with = "vendored-sources"
[source.vendored-sources]
directory = "$BUILD_DIR/vendor"
[target.x86_64-pc-windows-gnu]
linker = "x86_64-w64-mingw32-gcc"
EOF
}

# usage: old_cargo_build TARGET_DIR [cargo build args...]
old_cargo_build() {
    local target_dir=$1
    shift
    # Separate target dirs per toolchain: cdylib names carry no hash, so one toolchain's
    # output could silently stand in for the other's. Wrapper/flags meant for 1.95 are dropped.
    (cd "$BUILD_DIR" && env -u RUSTC_WRAPPER -u CARGO_BUILD_RUSTC_WRAPPER -u CARGO_ENCODED_RUSTFLAGS \
        -u CARGO_BUILD_TARGET -u RUSTUP_TOOLCHAIN \
        RUSTC="$OLD_RUSTC" RUSTDOC=/usr/bin/rustdoc CARGO_TARGET_DIR="$target_dir" \
        "$OLD_CARGO" build --release --offline --locked --config "$BUILD_DIR/cargo-config.toml" "$@" >&2)
}
