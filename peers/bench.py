#!/usr/bin/env python3
"""The peer comparison's driver (peers/README.md): runs the engine's and Bevy's peer
programs on the shared scenes, configurations interleaved round-robin so the machine's
drift spreads evenly over all of them, and writes one table (stdout and RESULTS.md).

Each run prints `key value...` lines (peer-engine run / bevy-peer): frame_ms,
cpu_ms_per_frame, rss_kib, and in --ttff runs first_steady_unix_ns, which this script turns
into the time from process start (just before exec) to the first frame equal to the steady
image. First-frame runs disable Mesa's shader disk cache, so every one compiles its shaders
from scratch (a first launch); timing runs keep it (it only saves compile time).
"""

import argparse
import datetime
import os
import shutil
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


def run(cmd, env=None):
    """Runs one measurement; returns its `key value` lines as a dict, or None on failure."""
    start_ns = time.time_ns()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        print(f"FAILED ({p.returncode}): {' '.join(cmd)}\n{p.stdout}\n{p.stderr}", file=sys.stderr)
        return None
    out = {"start_ns": start_ns}
    for line in p.stdout.splitlines():
        key, _, rest = line.partition(" ")
        out[key] = rest
    return out


def percentile(values, q):
    values = sorted(values)
    k = max(0, min(len(values) - 1, round(q * (len(values) - 1))))
    return values[k]


def picture(pictures, scene, label):
    return os.path.join(pictures, f"{scene}-{label.replace(' ', '-')}.png")


class Results:
    """Everything measured, per configuration index."""

    def __init__(self, n):
        self.frames = [[] for _ in range(n)]
        self.cpu = [[] for _ in range(n)]
        self.rss = [0] * n
        self.ttff = [[] for _ in range(n)]
        self.failed = [False] * n
        self.adapter = {}


def measure(a, bins, configs):
    res = Results(len(configs))
    cold = dict(os.environ, MESA_SHADER_CACHE_DISABLE="true")
    for r in range(a.rounds):
        for i, ((scene, _), size, (label, key, extra)) in enumerate(configs):
            f = os.path.join(a.scenes, scene + ".ron")
            timing = extra + ["--frames", str(a.frames)]
            if r == 0 and size == SIZES[0]:
                timing += ["--png", picture(a.pictures, scene, label)]
            out = run(command(bins, key, f, size, timing))
            first = run(command(bins, key, f, size, extra + ["--ttff"]), env=cold)
            if out is None or first is None or int(first.get("first_steady_unix_ns", 0)) == 0:
                res.failed[i] = True
                continue
            res.frames[i] += [float(v) for v in out["frame_ms"].split()]
            res.cpu[i].append([float(v) for v in out["cpu_ms_per_frame"].split()])
            res.ttff[i].append((int(first["first_steady_unix_ns"]) - first["start_ns"]) / 1e6)
            res.rss[i] = max(res.rss[i], int(out["rss_kib"]), int(first["rss_kib"]))
            res.adapter[key] = out.get("adapter", "?")
            print(f"round {r + 1}/{a.rounds}: {scene} {size} {label}", file=sys.stderr)
    return res


def montages(bins, pictures):
    for scene, _ in SCENES:
        pics = [picture(pictures, scene, label) for label, _, _ in PEERS]
        if not all(os.path.exists(p) for p in pics):
            continue
        sheet = os.path.join(pictures, f"{scene}.png")
        subprocess.run([bins["engine"], "montage", "--out", sheet] + pics, check=True)
        for p in pics:
            os.remove(p)


def table(configs, res):
    rows = [
        "| scene | size | peer | median frame ms | p90 ms | engine/Bevy (median) "
        "| app CPU ms/frame | driver (vertex) ms | raster (pixel) ms "
        "| first steady frame ms | peak RSS MiB |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    med = [statistics.median(f) if f else None for f in res.frames]
    for i, ((scene, desc), size, (label, key, _)) in enumerate(configs):
        if med[i] is None:
            rows.append(f"| {desc} | {size} | {label} | failed | | | | | | | |")
            continue
        bevy_i = next(
            j for j, (s2, z2, p2) in enumerate(configs)
            if s2[0] == scene and z2 == size and p2[1] == "bevy"
        )
        ratio = "" if key == "bevy" or med[bevy_i] is None else f"{med[i] / med[bevy_i]:.2f}"
        cpu = " | ".join(f"{statistics.median(c[k] for c in res.cpu[i]):.1f}" for k in range(3))
        rows.append(
            f"| {desc} | {size} | {label} | {med[i]:.1f} | {percentile(res.frames[i], 0.9):.1f} "
            f"| {ratio} | {cpu} | {statistics.median(res.ttff[i]):.0f} | {res.rss[i] / 1024:.0f} |"
        )
    return rows


def sizes(bins):
    rows = ["| binary (release) | size MiB | stripped MiB |", "|---|---|---|"]
    for key in ["engine", "bevy"]:
        path = bins[key]
        stripped = "n/a (no strip)"
        if shutil.which("strip"):
            tmp = path + ".stripped"
            subprocess.run(["strip", "-o", tmp, path], check=True)
            stripped = f"{os.path.getsize(tmp) / 2**20:.1f}"
            os.remove(tmp)
        rows.append(f"| {os.path.basename(path)} | {os.path.getsize(path) / 2**20:.1f} | {stripped} |")
    return rows


def positive(v):
    n = int(v)
    if n < 1:
        raise argparse.ArgumentTypeError(f"{v}: must be at least 1")
    return n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--engine", required=True)
    ap.add_argument("--bevy", required=True)
    ap.add_argument("--scenes", required=True, help="folder of the exported .ron files")
    ap.add_argument("--pictures", required=True, help="folder for the last frames (PNG)")
    ap.add_argument("--out", required=True, help="RESULTS.md to write")
    ap.add_argument("--rounds", type=positive, default=3)
    ap.add_argument("--frames", type=positive, default=30)
    ap.add_argument("--builds", help="a markdown file of recorded build times to include")
    ap.add_argument("--versions", default="")
    a = ap.parse_args()
    bins = {"engine": a.engine, "bevy": a.bevy}
    os.makedirs(a.pictures, exist_ok=True)
    configs = [(s, size, p) for s in SCENES for size in SIZES for p in PEERS]
    res = measure(a, bins, configs)
    montages(bins, a.pictures)
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = [
        "# Peer comparison: the engine and Bevy on the same scenes",
        "",
        f"Measured {now} by `peers/run.sh` ({a.rounds} rounds round-robin, {a.frames} timed "
        "frames per run, each frame timed until the GPU finished; first-frame runs with "
        "Mesa's shader disk cache off).",
        f"Adapters: engine: {res.adapter.get('engine')}; Bevy: {res.adapter.get('bevy')}.",
        f"Versions: {a.versions}",
        "",
    ]
    text = "\n".join(head + table(configs, res) + [""] + sizes(bins) + [""])
    if a.builds and os.path.exists(a.builds):
        text += "\n" + open(a.builds).read()
    print(text)
    with open(a.out, "w") as fh:
        fh.write(text)
    if any(res.failed):
        sys.exit("some runs failed (see above); their rows say so")


if __name__ == "__main__":
    main()
