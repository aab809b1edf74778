#!/usr/bin/env bash
# The peer comparison (peers/README.md): builds the engine's and Bevy's peer programs in
# release (each in its own target folder, reused), exports the shared scenes, runs every
# configuration round-robin and writes peers/RESULTS.md and peers/pictures/.
#
#   peers/run.sh [--rounds N] [--frames N]      build, export, measure (this machine)
#   peers/run.sh --pack DIR                     build, export, copy stripped binaries, the
#                                               scenes and the driver into DIR (for a machine
#                                               with no toolchain or network)
#   DIR/run.sh --measure-only DIR [--rounds N] [--frames N]
#                                               measure with what --pack wrote
#
# The first run builds Bevy cold (about 9 minutes on 2 cores, peers/BUILD_TIMES.md) and
# needs crates.io once. A cold Bevy build is timed once per Bevy version and recorded in
# peers/BUILD_TIMES.md, not on every run.
set -euo pipefail

rounds=3
frames=30
mode=full
dir=""
value() {
    if [ $# -lt 2 ] || [ -z "$2" ]; then
        echo "peers/run.sh: $1 needs a value" >&2
        exit 2
    fi
}
while [ $# -gt 0 ]; do
    case "$1" in
        --rounds) value "$@"; rounds="$2"; shift 2 ;;
        --frames) value "$@"; frames="$2"; shift 2 ;;
        --pack) value "$@"; mode=pack; dir="$(realpath -m "$2")"; shift 2 ;;
        --measure-only) value "$@"; mode=measure; dir="$(realpath -m "$2")"; shift 2 ;;
        *) echo "peers/run.sh: unknown argument $1" >&2; exit 2 ;;
    esac
done

export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/xdg-runtime-$(id -u)}"
mkdir -p -m 700 "$XDG_RUNTIME_DIR"

if [ "$mode" = measure ]; then
    exec python3 "$dir/bench.py" --engine "$dir/peer-engine" --bevy "$dir/bevy-peer" \
        --scenes "$dir/scenes" --pictures "$dir/pictures" --out "$dir/RESULTS.md" \
        --rounds "$rounds" --frames "$frames" --versions "$(cat "$dir/VERSIONS")"
fi
if [ "$mode" = pack ] && { [ "$rounds" != 3 ] || [ "$frames" != 30 ]; }; then
    echo "peers/run.sh: --rounds and --frames apply when measuring, not to --pack" >&2
fi

root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# explicit target folders: a CARGO_TARGET_DIR in the environment must not move the binaries
cargo build --release --locked -p peer-engine --target-dir "$root/target"
(cd peers/bevy && cargo build --release --locked --target-dir "$root/peers/bevy/target")
engine_bin="$root/target/release/peer-engine"
bevy_bin="$root/peers/bevy/target/release/bevy-peer"
scenes="$root/target/peers/scenes"
"$engine_bin" export --out "$scenes"
bevy_version="$(grep -m1 -A1 '^name = "bevy"$' peers/bevy/Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')"
versions="engine $(git describe --always --dirty) (wgpu 30), Bevy $bevy_version, $(rustc --version)"

if [ "$mode" = pack ]; then
    mkdir -p "$dir/scenes"
    strip -o "$dir/peer-engine" "$engine_bin"
    strip -o "$dir/bevy-peer" "$bevy_bin"
    cp "$scenes"/*.ron "$dir/scenes/"
    cp peers/bench.py peers/run.sh "$dir/"
    echo "$versions" > "$dir/VERSIONS"
    echo "packed into $dir: run $dir/run.sh --measure-only $dir"
    exit 0
fi

python3 peers/bench.py --engine "$engine_bin" --bevy "$bevy_bin" --scenes "$scenes" \
    --pictures peers/pictures --out peers/RESULTS.md --rounds "$rounds" --frames "$frames" \
    --builds peers/BUILD_TIMES.md --versions "$versions"
