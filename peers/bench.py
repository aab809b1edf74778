#!/usr/bin/env python3
"""The peer comparison's driver (peers/README.md): runs the engine's and Bevy's peer
programs on the shared scenes, configurations interleaved round-robin so the machine's
drift spreads evenly over all of them, and writes one table (stdout and RESULTS.md).

Each run prints `key value...` lines (peer-engine run / bevy-peer): frame_ms, cpu_ms_per_frame,
rss_kib, and in --ttff runs first_steady_unix_ns, which this script turns into the time
from process start (just before exec) to the first frame equal to the steady image.
"""

import argparse
import datetime
import os
import statistics
import subprocess
import sys
import time

SCENES = [
    ("cubes_9_lights", "10k cubes, 1 directional + 8 point/spot"),
    ("cubes_64_point", "10k cubes, 64 small point lights"),
    ("level1", "game level 1 (water, spot, boats, rocks)"),
]
SIZES = ["640x360", "1280x720"]
# (label, program key, extra arguments)
PEERS = [
    ("engine per-pixel", "engine", ["--lighting", "per-pixel"]),
    ("engine per-vertex", "engine", ["--lighting", "per-vertex"]),
    ("Bevy", "bevy", []),
]


def command(bins, key, scene_file, size, extra):
    if key == "engine":
        return [bins["engine"], "run", scene_file, "--size", size] + extra
    return [bins["bevy"], scene_file, "--size", size] + extra


def run(cmd):
    start_ns = time.time_ns()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stdout}\n{p.stderr}")
    out = {}
    for line in p.stdout.splitlines():
        key, _, rest = line.partition(" ")
        out[key] = rest
    out["start_ns"] = start_ns
    return out


def percentile(values, q):
    values = sorted(values)
    k = max(0, min(len(values) - 1, round(q * (len(values) - 1))))
    return values[k]


def stripped_size(path):
    tmp = path + ".stripped"
    subprocess.run(["strip", "-o", tmp, path], check=True)
    size = os.path.getsize(tmp)
    os.remove(tmp)
    return size


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--engine", required=True)
    ap.add_argument("--bevy", required=True)
    ap.add_argument("--scenes", required=True, help="folder of the exported .ron files")
    ap.add_argument("--pictures", required=True, help="folder for the last frames (PNG)")
    ap.add_argument("--out", required=True, help="RESULTS.md to write")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--builds", help="a markdown file of recorded build times to include")
    ap.add_argument("--versions", default="")
    a = ap.parse_args()
    bins = {"engine": a.engine, "bevy": a.bevy}
    os.makedirs(a.pictures, exist_ok=True)
    configs = [(s, size, p) for s in SCENES for size in SIZES for p in PEERS]
    frames = {c: [] for c in range(len(configs))}
    cpu = {c: [] for c in range(len(configs))}
    rss = {c: 0 for c in range(len(configs))}
    ttff = {c: [] for c in range(len(configs))}
    adapter = {}
    for r in range(a.rounds):
        for i, ((scene, _), size, (label, key, extra)) in enumerate(configs):
            f = os.path.join(a.scenes, scene + ".ron")
            extra2 = extra + ["--frames", str(a.frames)]
            if r == 0 and size == SIZES[0]:
                pic = os.path.join(a.pictures, f"{scene}-{label.replace(' ', '-')}.png")
                extra2 += ["--png", pic]
            out = run(command(bins, key, f, size, extra2))
            frames[i] += [float(v) for v in out["frame_ms"].split()]
            cpu[i].append([float(v) for v in out["cpu_ms_per_frame"].split()])
            rss[i] = max(rss[i], int(out["rss_kib"]))
            adapter[key] = out.get("adapter", "?")
            out = run(command(bins, key, f, size, extra + ["--ttff"]))
            ttff[i].append((int(out["first_steady_unix_ns"]) - out["start_ns"]) / 1e6)
            rss[i] = max(rss[i], int(out["rss_kib"]))
            print(f"round {r + 1}/{a.rounds}: {scene} {size} {label}", file=sys.stderr)
    for scene, _ in SCENES:
        pics = [os.path.join(a.pictures, f"{scene}-{label.replace(' ', '-')}.png") for label, _, _ in PEERS]
        subprocess.run(
            [bins["engine"], "montage", "--out", os.path.join(a.pictures, f"{scene}.png")] + pics,
            check=True,
        )
        for p in pics:
            os.remove(p)
    rows = []
    rows.append(
        "| scene | size | peer | median frame ms | p90 ms | engine/Bevy (median) "
        "| app CPU ms/frame | driver (vertex) ms | raster (pixel) ms | first steady frame ms | peak RSS MiB |"
    )
    rows.append("|---|---|---|---|---|---|---|---|---|---|---|")
    med = {i: statistics.median(frames[i]) for i in frames}
    for i, ((scene, desc), size, (label, key, _)) in enumerate(configs):
        bevy_i = next(
            j for j, (s2, z2, p2) in enumerate(configs)
            if s2[0] == scene and z2 == size and p2[1] == "bevy"
        )
        ratio = "" if key == "bevy" else f"{med[i] / med[bevy_i]:.2f}"
        cpu_ms = " | ".join(
            f"{statistics.median(c[k] for c in cpu[i]):.1f}" for k in range(3)
        )
        rows.append(
            f"| {desc} | {size} | {label} | {med[i]:.1f} | {percentile(frames[i], 0.9):.1f} "
            f"| {ratio} | {cpu_ms} | {statistics.median(ttff[i]):.0f} | {rss[i] / 1024:.0f} |"
        )
    sizes = [
        "| binary (release) | size MiB | stripped MiB |",
        "|---|---|---|",
    ]
    for key in ["engine", "bevy"]:
        sizes.append(
            f"| {os.path.basename(bins[key])} | {os.path.getsize(bins[key]) / 2**20:.1f} "
            f"| {stripped_size(bins[key]) / 2**20:.1f} |"
        )
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = [
        "# Peer comparison: the engine and Bevy on the same scenes",
        "",
        f"Measured {now} by `peers/run.sh` ({a.rounds} rounds round-robin, {a.frames} timed "
        f"frames per run, each frame timed until the GPU finished).",
        f"Adapters: engine: {adapter.get('engine')}; Bevy: {adapter.get('bevy')}.",
        f"Versions: {a.versions}",
        "",
    ]
    text = "\n".join(head + rows + [""] + sizes + [""])
    if a.builds and os.path.exists(a.builds):
        text += "\n" + open(a.builds).read()
    print(text)
    with open(a.out, "w") as fh:
        fh.write(text)


if __name__ == "__main__":
    main()
