#!/usr/bin/env bash
# Runs one fuzz target (or all CPU targets) with cargo-fuzz on the stable toolchain.
#   fuzz/run.sh TARGET [libFuzzer flags...]   e.g. fuzz/run.sh scene_file -runs=1000000
#   fuzz/run.sh ci SECONDS                    every CPU target for SECONDS each, the GPU
#                                             target for SECONDS / 2 (CI)
# The working corpus (fuzz/corpus/TARGET, not committed) starts from the repo's own files
# (seeds below) and fuzz/regressions/TARGET; crashes land in fuzz/artifacts/TARGET and make
# this script fail. See fuzz/README.md.
set -euo pipefail
cd "$(dirname "$0")"
root=..

seed_dirs() {
    case "$1" in
        scene_file) echo "$root/assets/scenes $root/tests/scenes/wine $root/tests/scenes" ;;
        gltf_import) echo "$root/assets/meshes" ;;
        input_script) echo "$root/game/tests/scripts" ;;
        texture_file) echo "$root/assets/textures" ;;
        vs_asm | ps_asm) echo "$root/assets/shaders" ;;
        scene_render) echo "" ;;
        *) echo "unknown target $1 (scene_file, gltf_import, input_script, texture_file, vs_asm, ps_asm, scene_render)" >&2; exit 2 ;;
    esac
}

# libFuzzer limits: inputs up to 64 KiB, 4 GiB of memory (a 2^24-vertex grid is ~1 GiB),
# 60 s per input before it counts as a hang.
limits=(-max_len=65536 -rss_limit_mb=4096 -timeout=60 -print_final_stats=1)

run_one() {
    local target=$1
    shift
    local corpus=corpus/$target
    mkdir -p "$corpus" "artifacts/$target"
    for d in $(seed_dirs "$target") "regressions/$target"; do
        [ -d "$d" ] || continue
        find "$d" -maxdepth 1 -type f \( -name '*.ron' -o -name '*.gltf' -o -name '*.glb' -o -name '*.txt' -o -name '*.png' -o -name '*.dds' -o -name '*.vsh' -o -name '*.psh' -o -name 'crash-*' -o -name '*.bin' \) \
            -exec cp -n {} "$corpus/" \;
    done
    cargo fuzz run --sanitizer none --release "$target" "$corpus" -- \
        "${limits[@]}" -artifact_prefix="artifacts/$target/" "$@"
}

if [ "${1:-}" = ci ]; then
    seconds=${2:-60}
    cargo fuzz build --sanitizer none --release
    for t in scene_file gltf_import input_script texture_file vs_asm ps_asm; do
        echo "== fuzz $t for ${seconds} s"
        run_one "$t" -max_total_time="$seconds"
    done
    echo "== fuzz scene_render (GPU) for $((seconds / 2)) s"
    run_one scene_render -max_total_time="$((seconds / 2))"
else
    [ $# -ge 1 ] || { sed -n 2,7p "$0"; exit 2; }
    run_one "$@"
fi
