#!/usr/bin/env python3
"""Writes the sample game's generated assets (run from the repository root):

assets/fonts/font5x7.png  a 5x7 pixel font, ASCII 32..95 (lower case is drawn as upper case),
                          16 x 4 cells of 6 x 8 pixels, white on transparent; glyphs drawn by
                          hand for this project.
assets/audio/waves.wav    4 s of looping surf: low-passed noise with a slow swell (mono, 22050 Hz).
assets/audio/splash.wav   a stone dropping in: a short noise burst with a falling blip.
assets/audio/bell.wav     a harbour bell: two decaying inharmonic partials.
assets/audio/crash.wav    a hull on a rock: a low thud and crackle.
assets/meshes/boat.glb    a small boat: a tapered hull and a cabin, no normals (the engine
                          computes them), in glTF's right-handed convention.

Only the Python standard library is used (zlib + struct for PNG, wave for WAV); the random
streams are seeded, so the files are reproducible.
"""
import math, random, struct, wave, zlib, json

GLYPHS = {
    " ": [0, 0, 0, 0, 0, 0, 0],
    "!": [4, 4, 4, 4, 4, 0, 4], '"': [10, 10, 0, 0, 0, 0, 0], "#": [10, 31, 10, 10, 31, 10, 0],
    "$": [4, 15, 20, 14, 5, 30, 4], "%": [25, 25, 2, 4, 8, 19, 19], "&": [12, 18, 20, 8, 21, 18, 13],
    "'": [4, 4, 0, 0, 0, 0, 0], "(": [2, 4, 8, 8, 8, 4, 2], ")": [8, 4, 2, 2, 2, 4, 8],
    "*": [0, 10, 4, 31, 4, 10, 0], "+": [0, 4, 4, 31, 4, 4, 0], ",": [0, 0, 0, 0, 6, 4, 8],
    "-": [0, 0, 0, 31, 0, 0, 0], ".": [0, 0, 0, 0, 0, 6, 6], "/": [1, 1, 2, 4, 8, 16, 16],
    "0": [14, 17, 19, 21, 25, 17, 14], "1": [4, 12, 4, 4, 4, 4, 14], "2": [14, 17, 1, 2, 4, 8, 31],
    "3": [31, 2, 4, 2, 1, 17, 14], "4": [2, 6, 10, 18, 31, 2, 2], "5": [31, 16, 30, 1, 1, 17, 14],
    "6": [6, 8, 16, 30, 17, 17, 14], "7": [31, 1, 2, 4, 8, 8, 8], "8": [14, 17, 17, 14, 17, 17, 14],
    "9": [14, 17, 17, 15, 1, 2, 12], ":": [0, 6, 6, 0, 6, 6, 0], ";": [0, 6, 6, 0, 6, 4, 8],
    "<": [2, 4, 8, 16, 8, 4, 2], "=": [0, 0, 31, 0, 31, 0, 0], ">": [8, 4, 2, 1, 2, 4, 8],
    "?": [14, 17, 1, 2, 4, 0, 4], "@": [14, 17, 1, 13, 21, 21, 14], "A": [14, 17, 17, 31, 17, 17, 17],
    "B": [30, 17, 17, 30, 17, 17, 30], "C": [14, 17, 16, 16, 16, 17, 14], "D": [28, 18, 17, 17, 17, 18, 28],
    "E": [31, 16, 16, 30, 16, 16, 31], "F": [31, 16, 16, 30, 16, 16, 16], "G": [14, 17, 16, 23, 17, 17, 15],
    "H": [17, 17, 17, 31, 17, 17, 17], "I": [14, 4, 4, 4, 4, 4, 14], "J": [7, 2, 2, 2, 2, 18, 12],
    "K": [17, 18, 20, 24, 20, 18, 17], "L": [16, 16, 16, 16, 16, 16, 31], "M": [17, 27, 21, 21, 17, 17, 17],
    "N": [17, 17, 25, 21, 19, 17, 17], "O": [14, 17, 17, 17, 17, 17, 14], "P": [30, 17, 17, 30, 16, 16, 16],
    "Q": [14, 17, 17, 17, 21, 18, 13], "R": [30, 17, 17, 30, 20, 18, 17], "S": [15, 16, 16, 14, 1, 1, 30],
    "T": [31, 4, 4, 4, 4, 4, 4], "U": [17, 17, 17, 17, 17, 17, 14], "V": [17, 17, 17, 17, 17, 10, 4],
    "W": [17, 17, 17, 21, 21, 21, 10], "X": [17, 17, 10, 4, 10, 17, 17], "Y": [17, 17, 17, 10, 4, 4, 4],
    "Z": [31, 1, 2, 4, 8, 16, 31], "[": [14, 8, 8, 8, 8, 8, 14], "\\": [16, 16, 8, 4, 2, 1, 1],
    "]": [14, 2, 2, 2, 2, 2, 14], "^": [4, 10, 17, 0, 0, 0, 0], "_": [0, 0, 0, 0, 0, 0, 31],
}

def png(path, w, h, rgba):
    raw = b"".join(b"\0" + bytes(rgba[y * w * 4:(y + 1) * w * 4]) for y in range(h))
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(data)

def font():
    w, h = 16 * 6, 4 * 8
    px = [0] * (w * h * 4)
    for code in range(32, 96):
        rows = GLYPHS.get(chr(code), GLYPHS["?"])
        cx, cy = (code - 32) % 16 * 6, (code - 32) // 16 * 8
        for r, bits in enumerate(rows):
            for c in range(5):
                if bits >> (4 - c) & 1:
                    i = ((cy + r) * w + cx + c) * 4
                    px[i:i + 4] = [255, 255, 255, 255]
    png("assets/fonts/font5x7.png", w, h, px)

RATE = 22050

def wav(path, samples):
    with wave.open(path, "wb") as f:
        f.setnchannels(1)
        f.setsampwidth(2)
        f.setframerate(RATE)
        f.writeframes(b"".join(struct.pack("<h", int(max(-1, min(1, s)) * 30000)) for s in samples))

def sounds():
    rng = random.Random(7)
    n = RATE * 4
    lp, out = 0.0, []
    for i in range(n):
        lp += 0.05 * (rng.uniform(-1, 1) - lp)
        swell = 0.55 + 0.45 * math.sin(2 * math.pi * i / n) ** 2  # whole periods: loops cleanly
        out.append(lp * 3.0 * swell)
    wav("assets/audio/waves.wav", out)
    out = []
    for i in range(int(RATE * 0.5)):
        t = i / RATE
        out.append(0.7 * math.exp(-t * 14) * rng.uniform(-1, 1)
                   + 0.5 * math.exp(-t * 9) * math.sin(2 * math.pi * (900 - 1200 * t) * t))
    wav("assets/audio/splash.wav", out)
    out = []
    for i in range(int(RATE * 1.5)):
        t = i / RATE
        out.append(0.45 * math.exp(-t * 2.5) * math.sin(2 * math.pi * 660 * t)
                   + 0.25 * math.exp(-t * 3.5) * math.sin(2 * math.pi * 1780 * t))
    wav("assets/audio/bell.wav", out)
    out = []
    for i in range(int(RATE * 0.7)):
        t = i / RATE
        out.append(0.8 * math.exp(-t * 8) * math.sin(2 * math.pi * 70 * t)
                   + 0.4 * math.exp(-t * 5) * rng.uniform(-1, 1) * (rng.random() < 0.3))
    wav("assets/audio/crash.wav", out)

def boat():
    # hull: a box whose bottom is narrower and whose bow (+z) comes to a point; cabin box on top
    def box(x0, x1, y0, y1, z0, z1):
        p = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
        # CCW seen from outside (right-handed)
        f = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (3, 7, 6, 2), (0, 4, 7, 3), (1, 2, 6, 5)]
        return p, f
    verts, idx = [], []
    def add(p, faces):
        base = len(verts)
        for (a, b, c, d) in faces:
            k = len(verts)
            verts.extend([p[a], p[b], p[c], p[d]])
            idx.extend([k, k + 1, k + 2, k, k + 2, k + 3])
    hull = [(-0.35, 0.0, -0.8), (0.35, 0.0, -0.8), (0.5, 0.35, -0.9), (-0.5, 0.35, -0.9),
            (-0.2, 0.0, 0.6), (0.2, 0.0, 0.6), (0.0, 0.35, 1.1), (0.0, 0.35, 1.1)]
    add(hull, [(0, 3, 2, 1), (0, 1, 5, 4), (3, 7, 6, 2), (0, 4, 7, 3), (1, 2, 6, 5), (3, 2, 6, 7)])
    add(*box(-0.25, 0.25, 0.35, 0.75, -0.6, 0.0))
    pos = b"".join(struct.pack("<3f", *v) for v in verts)
    ind = b"".join(struct.pack("<H", i) for i in idx)
    ind += b"\0" * (-len(ind) % 4)
    data = pos + ind
    mn = [min(v[i] for v in verts) for i in range(3)]
    mx = [max(v[i] for v in verts) for i in range(3)]
    doc = {
        "asset": {"version": "2.0", "generator": "assets/make_game_assets.py"},
        "buffers": [{"byteLength": len(data)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx) * 2}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(verts), "type": "VEC3", "min": mn, "max": mx},
                      {"bufferView": 1, "componentType": 5123, "count": len(idx), "type": "SCALAR"}],
        "meshes": [{"name": "boat", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"name": "boat", "mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(data), 0x004E4942) + data
    open("assets/meshes/boat.glb", "wb").write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)

font()
sounds()
boat()
