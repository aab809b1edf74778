#!/usr/bin/env python3
"""Mutation testing for the engine's WGSL, which cargo-mutants cannot see.

Each row of MUTATIONS changes one thing in one .wgsl file (drops a clamp, swaps a
comparison, perturbs a constant, removes a term). For each, the script applies the change
(the original text must occur exactly once), runs the GPU tests named in the row, restores
the file (always: also on Ctrl-C or a failed run), and prints one table row: killed (and by
which test), survived, or unviable (the WGSL no longer validates, so every variant fails
naga's CPU validation). Survivors are argued in wgsl_survivors.md beside this script.

    python3 tests/mutants/wgsl_mutants.py            # every mutation
    python3 tests/mutants/wgsl_mutants.py fog alpha  # rows whose id contains a word
    python3 tests/mutants/wgsl_mutants.py --list     # the table of mutations only

Each mutant rebuilds the engine and the named test binaries (debug; about 1-3 min on 2
cores). Results go to stdout and target/mutants/wgsl.md.
"""

import os
import pathlib
import re
import signal
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHADERS = "engine/src/render/shaders/"

# (id, file, original, mutated, what, tests: [(package, test target or "lib", filter)])
MUTATIONS = [
    ("spot-inner-ge", SHADERS + "lighting.wgsl",
     "if (rho > light.cos_half_theta) {", "if (rho >= light.cos_half_theta) {",
     "swap > for >= at the inner cone", [("scene-tests", "edge_cases", "cone")]),
    ("spot-outer-lt", SHADERS + "lighting.wgsl",
     "if (rho <= light.cos_half_phi) {", "if (rho < light.cos_half_phi) {",
     "swap <= for < at the outer cone", [("scene-tests", "edge_cases", "cone")]),
    ("spot-falloff-clamp", SHADERS + "lighting.wgsl",
     "return clamp(pow(t, light.falloff), 0.0, 1.0);", "return pow(t, light.falloff);",
     "drop the falloff clamp", [("scene-tests", "edge_cases", "falloff")]),
    ("range-ge", SHADERS + "lighting.wgsl",
     "if (d > light.range) {", "if (d >= light.range) {",
     "swap > for >= at the range", [("scene-tests", "edge_cases", "range")]),
    ("ndotl-clamp", SHADERS + "lighting.wgsl",
     "let n_dot_l = clamp(dot(n, l), 0.0, 1.0);", "let n_dot_l = dot(n, l);",
     "drop the N.L clamp", [("scene-tests", "vertex_reference", "example")]),
    ("halfway-nonlocal", SHADERS + "lighting.wgsl",
     "h = normalize_or_zero(l + vec3<f32>(0.0, 0.0, -1.0));",
     "h = normalize_or_zero(l + vec3<f32>(0.0, 0.0, 1.0));",
     "flip the non-local viewer's eye direction", [("scene-tests", "vertex_reference", "example")]),
    ("output-saturate", SHADERS + "lighting.wgsl",
     "return LitVertex(saturate(color0), saturate(color1));", "return LitVertex(color0, color1);",
     "drop the output saturation", [("scene-tests", "vertex_reference", "example")]),
    ("fog-saturate", SHADERS + "fog.wgsl",
     "return saturate(f);", "return f;",
     "drop the fog factor clamp", [("scene-tests", "fog_reference", "")]),
    ("fog-start-le", SHADERS + "fog.wgsl",
     "select(0.0, 1.0, d < start)", "select(0.0, 1.0, d <= start)",
     "swap < for <= at FOGSTART == FOGEND",
     [("scene-tests", "wine_fog", ""), ("scene-tests", "fog_reference", "start_equal")]),
    ("alpha-less-le", SHADERS + "output.wgsl",
     "case 1u: { return a8 < r; }", "case 1u: { return a8 <= r; }",
     "swap < for <= in ALPHAFUNC LESS", [("scene-tests", "wine_blend", "")]),
    ("alpha-round-floor", SHADERS + "output.wgsl",
     "let a8 = u32(round(saturate(a) * 255.0));", "let a8 = u32(floor(saturate(a) * 255.0));",
     "floor instead of round before the alpha reference", [("scene-tests", "wine_blend", "")]),
    ("sincos-pio2-lo", SHADERS + "sincos.wgsl",
     "const PIO2_LO: f32 = 4.83826794e-4;", "const PIO2_LO: f32 = 4.8383e-4;",
     "perturb pi/2's low part by 3e-9", [("scene-tests", "water", "sincos")]),
    ("water-slope-term", SHADERS + "water.wgsl",
     "envelope * (w.a.w * sc.y - w.b.y * sc.x) / d", "envelope * (w.a.w * sc.y) / d",
     "remove the damping term of the slope", [("scene-tests", "water", "")]),
    ("water-envelope", SHADERS + "water.wgsl",
     "let envelope = w.a.z * exp(-w.b.y * d);", "let envelope = w.a.z * exp(-w.b.y * d * 0.5);",
     "halve the spatial damping", [("scene-tests", "water", "")]),
    ("texel-centre", SHADERS + "sampling.wgsl",
     "let x = guard_coord(uv.x * size.x - 0.5, size.x, mode_u);",
     "let x = guard_coord(uv.x * size.x, size.x, mode_u);",
     "drop the texel-centre offset (bilinear u)", [("scene-tests", "texture_sampling", "")]),
    ("shadow-uv-flip", SHADERS + "shadow.wgsl",
     "let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);",
     "let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 + ndc.y * 0.5);",
     "flip the shadow map's v", [("scene-tests", "shadows", "")]),
]

TIMEOUT_S = 1200


def run_tests(tests):
    """Runs each (package, target, filter); returns (killed_by or None, unviable)."""
    env = dict(os.environ, CI="true")
    env.setdefault("XDG_RUNTIME_DIR", f"/tmp/xdg-runtime-{os.getuid()}")
    os.makedirs(env["XDG_RUNTIME_DIR"], mode=0o700, exist_ok=True)
    for package, target, name_filter in tests:
        cmd = ["cargo", "test", "-q", "-p", package]
        cmd += ["--lib"] if target == "lib" else ["--test", target]
        if name_filter:
            cmd += ["--", name_filter]
        try:
            out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True,
                                 timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return f"{target} (timeout)", False
        if out.returncode != 0:
            text = out.stdout + out.stderr
            unviable = re.search(r"naga|validation|ShaderError|Shader \w+ error", text) is not None
            failed = re.findall(r"^    (\S+)$", out.stdout, re.M)
            return f"{target}: {', '.join(failed[:3]) or 'build/run failed'}", unviable
    return None, False


def main(argv):
    words = [a for a in argv if not a.startswith("--")]
    rows = [m for m in MUTATIONS if not words or any(w in m[0] for w in words)]
    if "--list" in argv:
        for m in rows:
            print(f"{m[0]:<20} {m[1]:<40} {m[4]}")
        return 0
    lines = ["| mutation | file | change | result | tests | seconds |",
             "|---|---|---|---|---|---|"]
    print("\n".join(lines), flush=True)
    counts = {"killed": 0, "survived": 0, "unviable": 0}
    for ident, rel, original, mutated, what, tests in rows:
        path = ROOT / rel
        text = path.read_text()
        if text.count(original) != 1:
            print(f"error: {ident}: the original text occurs {text.count(original)} times "
                  f"in {rel}", file=sys.stderr)
            return 2
        start = time.time()
        restore = lambda *_: path.write_text(text)
        previous = signal.signal(signal.SIGINT, lambda *a: (restore(), sys.exit(130)))
        try:
            path.write_text(text.replace(original, mutated))
            killed_by, unviable = run_tests(tests)
        finally:
            restore()
            signal.signal(signal.SIGINT, previous)
        result = "unviable" if unviable else ("killed" if killed_by else "survived")
        counts[result] += 1
        row = (f"| {ident} | {rel.removeprefix(SHADERS)} | {what} | {result} | "
               f"{killed_by or ', '.join(t[1] for t in tests)} | {time.time() - start:.0f} |")
        lines.append(row)
        print(row, flush=True)
    summary = ", ".join(f"{v} {k}" for k, v in counts.items())
    print(f"\n{summary} of {len(rows)}")
    out = ROOT / "target/mutants"
    out.mkdir(parents=True, exist_ok=True)
    (out / "wgsl.md").write_text("\n".join(lines) + f"\n\n{summary} of {len(rows)}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
