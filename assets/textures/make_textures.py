#!/usr/bin/env python3
"""Writes the example scenes' and the game's textures (run from the repository root).

Procedural, seeded, Python standard library only (zlib + struct), so the files are
reproducible; nothing is downloaded or copied.

assets/textures/bricks.png      128x128 red-brown bricks in grey mortar (textured cube)
assets/textures/tiles.png       128x128 black and white tiles with grout lines (the receding
                                floor: shows aliasing without mipmaps)
assets/textures/arrow.png       64x64 a letter F on a quartered background (the
                                address-mode sheet: mirrored repeats are visible)
assets/textures/checker_dxt1.dds 64x64 DXT1 (BC1) checker with its 4 mip levels stored:
                                each 4x4 block holds at most two colours, encoded exactly
assets/textures/wood.png        64x64 planks (game boats)
assets/textures/rock.png        64x64 speckled grey stone (game rocks)
assets/textures/stone.png       64x64 dressed stone blocks (game breakwaters)
assets/textures/lighthouse.png  64x64 red and white bands (game lighthouse)
assets/textures/sky_{px,nx,py,ny,pz,nz}.png  64x64 faces of a night-sky cube map in D3D9's
                                face order and orientation (+x, -x, +y, -y, +z, -z): stars
                                above the horizon, a warm glow low towards +z (the
                                lighthouse), dark sea below (environment maps)
assets/textures/lightmap.png    64x64 a room's baked light: two warm pools on a dim base,
                                0.5 = unlit (read with MODULATE2X by the light-mapped room)
assets/textures/bricks_normal.png 128x128 tangent-space normal map of bricks.png's bricks
                                (mortar grooves, bevelled edges), n * 0.5 + 0.5, +y along +v
                                (DOT3 bump mapping)
assets/textures/water_dudv.dds  64x64 V8U8 (D3DFMT_V8U8, DDPF_BUMPDUDV) displacement map of
                                crossing ripples, |du|, |dv| <= 0.5 (BUMPENVMAP water)
assets/textures/leaves.png      64x64 RGBA fern fronds: alpha falls from 255 at each leaflet's
                                spine to 0 past its edge (alpha-tested foliage: ALPHAREF
                                picks the outline)
assets/textures/glow.png        64x64 a soft round halo, white, alpha = brightness (additive
                                lantern glows and halos)
"""
import math, random, struct, zlib


def png(path, w, h, rgba):
    raw = b"".join(b"\0" + bytes(rgba[y * w * 4:(y + 1) * w * 4]) for y in range(h))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)

    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(data)


def image(w, h, f):
    px = []
    for y in range(h):
        for x in range(w):
            r, g, b = f(x, y)
            px += [max(0, min(255, int(r))), max(0, min(255, int(g))), max(0, min(255, int(b))), 255]
    return px


def bricks(rng):
    def f(x, y):
        row = y // 16
        off = 16 if row % 2 else 0
        if y % 16 < 2 or (x + off) % 32 < 2:
            return [150 + rng.randint(-8, 8)] * 3
        n = rng.randint(-18, 18)
        return 150 + n, 62 + n // 2, 45 + n // 3
    return image(128, 128, f)


def tiles(rng):
    def f(x, y):
        if x % 16 < 1 or y % 16 < 1:
            return 90, 90, 90
        v = 235 if (x // 16 + y // 16) % 2 else 30
        n = rng.randint(-6, 6)
        return v + n, v + n, v + n
    return image(128, 128, f)


def arrow():
    def f(x, y):
        q = (x >= 32) + 2 * (y >= 32)
        base = [(200, 60, 60), (60, 160, 60), (60, 90, 200), (220, 200, 60)][q]
        # a white letter F (its orientation shows every mirror)
        if 12 <= x < 20 and 8 <= y < 56:
            return 250, 250, 250
        if 12 <= x < 52 and 8 <= y < 16:
            return 250, 250, 250
        if 12 <= x < 40 and 28 <= y < 36:
            return 250, 250, 250
        return base
    return image(64, 64, f)


def rgb565(c):
    r, g, b = c
    return (r * 31 + 127) // 255 << 11 | (g * 63 + 127) // 255 << 5 | (b * 31 + 127) // 255


def dxt1_checker(path):
    """64x64 checker of 8-texel squares, levels 64, 32, 16, 8 (squares 8, 4, 2, 1 texels)."""
    a, b = (200, 40, 40), (240, 220, 160)   # stored as 5:6:5 endpoints, indices 0 and 1 only
    ca, cb = rgb565(a), rgb565(b)
    if ca < cb:
        ca, cb, a, b = cb, ca, b, a          # c0 > c1: four-colour mode
    levels = []
    for k, size in enumerate([64, 32, 16, 8]):
        square = 8 >> k
        blocks = b""
        for by in range(size // 4):
            for bx in range(size // 4):
                bits = 0
                for j in range(4):
                    for i in range(4):
                        x, y = bx * 4 + i, by * 4 + j
                        first = (x // square + y // square) % 2 == 0
                        bits |= (0 if first else 1) << (2 * (j * 4 + i))
                blocks += struct.pack("<HHI", ca, cb, bits)
        levels.append(blocks)
    flags = 0x1 | 0x2 | 0x4 | 0x1000 | 0x20000 | 0x80000   # caps height width pixelformat mipmapcount linearsize
    header = struct.pack("<4sIIIIIII", b"DDS ", 124, flags, 64, 64, len(levels[0]), 0, len(levels))
    header += b"\0" * 44
    header += struct.pack("<II4sIIIII", 32, 0x4, b"DXT1", 0, 0, 0, 0, 0)
    header += struct.pack("<IIIII", 0x1000 | 0x400000 | 0x8, 0, 0, 0, 0)
    open(path, "wb").write(header + b"".join(levels))


def wood(rng):
    def f(x, y):
        plank = y // 16
        grain = ((x * 3 + plank * 17) % 11) * 3
        if y % 16 == 0:
            return 60, 38, 22
        n = rng.randint(-10, 10)
        return 150 + grain + n, 100 + grain // 2 + n, 55 + n // 2
    return image(64, 64, f)


def rock(rng):
    def f(x, y):
        n = rng.randint(-40, 40)
        v = 120 + n
        return v, v - 4, v - 10
    return image(64, 64, f)


def stone(rng):
    def f(x, y):
        row = y // 16
        off = 8 if row % 2 else 0
        if y % 16 < 1 or (x + off) % 24 < 1:
            return 70, 70, 75
        n = rng.randint(-15, 15)
        return 165 + n, 160 + n, 150 + n
    return image(64, 64, f)


def lighthouse():
    def f(x, y):
        return (225, 40, 35) if (y // 16) % 2 == 0 else (245, 245, 240)
    return image(64, 64, f)


# D3D9's cube faces: the direction of face coordinates (s, t) in [-1, 1], row t = -1 at the
# top (the inverse of the face-selection table in engine/src/texture/cube.rs).
CUBE_FACES = [
    ("px", lambda s, t: (1.0, -t, -s)),
    ("nx", lambda s, t: (-1.0, -t, s)),
    ("py", lambda s, t: (s, 1.0, t)),
    ("ny", lambda s, t: (s, -1.0, -t)),
    ("pz", lambda s, t: (s, -t, 1.0)),
    ("nz", lambda s, t: (-s, -t, -1.0)),
]


def night_sky(rng, d):
    x, y, z = d
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    if y < 0.0:
        return 4, 12, 26  # the sea below the horizon
    base = [10 + 20 * (1 - y) ** 4, 16 + 26 * (1 - y) ** 4, 40 + 40 * (1 - y) ** 4]
    g = (0.28, 0.08, 0.96)  # the lighthouse glow, low over the sea
    c = max(0.0, x * g[0] + y * g[1] + z * g[2])
    glow = math.exp(-(1.0 - c) / 0.02)
    base = [base[0] + 230 * glow, base[1] + 170 * glow, base[2] + 90 * glow]
    if y > 0.08 and rng.random() < 0.025:
        b = rng.randint(140, 255)
        base = [b, b, min(255, b + 20)]
    return base


def sky_faces(rng, out, size=64):
    for name, direction in CUBE_FACES:
        def f(px, py):
            s = (px + 0.5) / size * 2 - 1
            t = (py + 0.5) / size * 2 - 1
            return night_sky(rng, direction(s, t))
        png(out + "sky_" + name + ".png", size, size, image(size, size, f))


def lightmap():
    pools = [(18, 40, 14, (1.0, 0.85, 0.6)), (48, 22, 10, (0.6, 0.7, 1.0))]

    def f(x, y):
        c = [0.22, 0.22, 0.25]
        for px, py, r, tint in pools:
            g = math.exp(-((x - px) ** 2 + (y - py) ** 2) / (2 * r * r))
            c = [c[i] + 0.85 * g * tint[i] for i in range(3)]
        return tuple(min(255, int(v * 255 + 0.5)) for v in c)
    return image(64, 64, f)


def brick_height(x, y):
    """bricks.png's layout as a height field: 0 in the mortar, rising to 1 over 3 texels."""
    x, y = x % 128, y % 128
    row = y // 16
    off = 16 if row % 2 else 0
    dy = min(y % 16 - 2, 15 - y % 16) if y % 16 >= 2 else -1
    xx = (x + off) % 32
    dx = min(xx - 2, 31 - xx) if xx >= 2 else -1
    d = min(dx, dy)
    return 0.0 if d < 0 else min(1.0, (d + 1) / 3.0)


def bricks_normal():
    def f(x, y):
        gx = (brick_height(x + 1, y) - brick_height(x - 1, y)) * 1.5
        gy = (brick_height(x, y + 1) - brick_height(x, y - 1)) * 1.5
        n = (-gx, -gy, 1.0)
        l = math.sqrt(sum(c * c for c in n))
        return tuple(int((c / l * 0.5 + 0.5) * 255 + 0.5) for c in n)
    return image(128, 128, f)


def water_dudv(path, size=64):
    """V8U8: U (low byte) and V (high byte) signed, two crossing ripple trains."""
    data = b""
    for y in range(size):
        for x in range(size):
            a = 2 * math.pi * (2 * x + y) / size
            b = 2 * math.pi * (x - 3 * y) / size
            du = 0.3 * math.sin(a) + 0.2 * math.sin(b)
            dv = 0.3 * math.cos(a) - 0.2 * math.cos(b)
            q = lambda v: int(round(v * 127)) & 0xff
            data += struct.pack("<BB", q(du), q(dv))
    flags = 0x1 | 0x2 | 0x4 | 0x1000 | 0x8   # caps height width pixelformat pitch
    header = struct.pack("<4sIIIIIII", b"DDS ", 124, flags, size, size, size * 2, 0, 1)
    header += b"\0" * 44
    # DDPF_BUMPDUDV, 16 bits: U in 0x00ff, V in 0xff00
    header += struct.pack("<II4sIIIII", 32, 0x80000, b"\0\0\0\0", 16, 0xff, 0xff00, 0, 0)
    header += struct.pack("<IIIII", 0x1000, 0, 0, 0, 0)
    open(path, "wb").write(header + data)


def leaves(rng):
    """Fronds from the bottom centre: leaflets along curved spines, alpha from the distance
    to the nearest leaflet's spine (255 on it, 0 from 1.0 leaflet half-widths out)."""
    fronds = [(-0.9 + 0.45 * i + rng.uniform(-0.1, 0.1), rng.uniform(0.7, 1.0)) for i in range(5)]
    px = []
    for y in range(64):
        for x in range(64):
            u, v = (x + 0.5) / 32 - 1, 1 - (y + 0.5) / 64  # u -1..1, v 0 (bottom) .. 1
            best = 9.0
            for lean, length in fronds:
                # the spine: from (0, 0) leaning by `lean`, curving outwards
                for k in range(1, 9):
                    t = k / 9 * length
                    sx, sy = lean * t + 0.3 * lean * t * t, t
                    half = 0.11 * (1 - t / (length + 0.1))
                    for side in (-1, 1):
                        lx, ly = sx + side * half * 1.6, sy + half * 0.8
                        d = math.hypot((u - (sx + lx) / 2) / (half * 1.2 + 1e-6),
                                       (v - (sy + ly) / 2) / (half * 0.7 + 1e-6))
                        best = min(best, d)
            a = max(0.0, min(1.0, 1.0 - best))
            g = 90 + 100 * a + rng.uniform(-10, 10)
            px += [int(30 + 40 * a), max(0, min(255, int(g))), int(25 + 20 * a), int(a * 255 + 0.5)]
    return px


def glow():
    px = []
    for y in range(64):
        for x in range(64):
            r = math.hypot((x + 0.5) / 32 - 1, (y + 0.5) / 32 - 1)
            a = max(0.0, 1 - r) ** 2
            px += [255, 255, 255, int(a * 255 + 0.5)]
    return px


def main():
    rng = random.Random(20261215)
    out = "assets/textures/"
    png(out + "bricks.png", 128, 128, bricks(rng))
    png(out + "tiles.png", 128, 128, tiles(rng))
    png(out + "arrow.png", 64, 64, arrow())
    dxt1_checker(out + "checker_dxt1.dds")
    png(out + "wood.png", 64, 64, wood(rng))
    png(out + "rock.png", 64, 64, rock(rng))
    png(out + "stone.png", 64, 64, stone(rng))
    png(out + "lighthouse.png", 64, 64, lighthouse())
    sky_faces(rng, out)
    png(out + "lightmap.png", 64, 64, lightmap())
    png(out + "bricks_normal.png", 128, 128, bricks_normal())
    water_dudv(out + "water_dudv.dds")
    png(out + "leaves.png", 64, 64, leaves(random.Random(7)))
    png(out + "glow.png", 64, 64, glow())


if __name__ == "__main__":
    main()
