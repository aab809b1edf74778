#!/usr/bin/env bash
# Installs what the tests need (Debian packages, when missing), then runs the format check,
# clippy with warnings as errors, and every test. This is the README's test command and
# what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."

# lavapipe + GL fallback (GPU tests), ALSA headers for rodio, Xvfb for the windowed test
packages=(mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri pkg-config libasound2-dev xvfb)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}"
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if ! command -v cargo >/dev/null; then
    echo "cargo not found: install Rust with https://rustup.rs, then run this again" >&2
    exit 1
fi

# CI=true by default: a missing GPU adapter, GL or Xvfb then fails the tests instead of
# skipping them quietly in captured output. CI=false lets them skip, each printing SKIPPED.
export CI="${CI:-true}"

# The Vulkan loader wants a runtime dir; a headless CI shell often has none.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/xdg-runtime-$(id -u)}"
mkdir -p -m 700 "$XDG_RUNTIME_DIR"

# A clean CI build gains nothing from incremental caches, which cost gigabytes of disk.
if [ "${CI:-}" = "true" ]; then
    export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"
fi

cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace

# Coverage-guided fuzzing, bounded (fuzz/README.md): each CPU target 60 s, the GPU target
# 30 s, starting from the repository's seeds and every kept regression. Its own Cargo
# project (fuzz/), built with cargo-fuzz on the stable toolchain.
if ! command -v cargo-fuzz >/dev/null; then
    cargo install cargo-fuzz --version 0.13.2 --locked
fi
bash fuzz/run.sh ci "${FUZZ_SECONDS:-60}"

# Mutation testing of the change (tests/mutants/mutate.py): the mutants cargo-mutants makes
# in the engine lines changed since the last landed commit (tests/mutants/landed), each
# built and judged by its area's tests, cut after MUTANTS_SECONDS (default 1200 s; 0 skips).
# A missed mutant fails the run. The build is incremental (one engine file changes per
# mutant); the suite above just passed, so the unmutated baseline is not run again.
# cargo-mutants is installed (cargo install) only when the change touches that code.
CARGO_INCREMENTAL=1 python3 tests/mutants/mutate.py diff --seconds "${MUTANTS_SECONDS:-1200}" --skip-baseline
