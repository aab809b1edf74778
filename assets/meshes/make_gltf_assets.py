#!/usr/bin/env python3
"""Writes the glTF test/example meshes in assets/meshes/.
Run from the repository root: python3 assets/meshes/make_gltf_assets.py

cube.gltf: a unit cube, right-handed with counter-clockwise front faces (glTF's convention),
normals and a colour per face (+z red, -z green, +x blue, -x yellow, +y white, -y magenta),
buffer embedded as a base64 data URI.
nodes.glb: the same cube without normals or colours, in a binary GLB, used by two nodes
(a parent translated by +2 x with a child translated by +3 z), for transforms and computed
normals.
"""
import base64, json, struct

faces = [  # normal, u, v with u x v = normal (right-handed, CCW seen from outside)
    ((0, 0, 1), (1, 0, 0), (0, 1, 0), (1, 0, 0, 1)),
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0), (0, 1, 0, 1)),
    ((1, 0, 0), (0, 0, -1), (0, 1, 0), (0, 0, 1, 1)),
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0), (1, 1, 0, 1)),
    ((0, 1, 0), (1, 0, 0), (0, 0, -1), (1, 1, 1, 1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1), (1, 0, 1, 1)),
]
pos, nrm, col, idx = [], [], [], []
for n, u, v, c in faces:
    base = len(pos)
    for su, sv in [(-1, -1), (1, -1), (1, 1), (-1, 1)]:
        pos.append(tuple(0.5 * (n[i] + su * u[i] + sv * v[i]) for i in range(3)))
        nrm.append(n)
        col.append(c)
    idx += [base, base + 1, base + 2, base, base + 2, base + 3]  # CCW from outside

def pack(fmt, rows):
    return b"".join(struct.pack(fmt, *r) for r in rows)

def pad4(b):
    return b + b"\0" * (-len(b) % 4)

def build(with_normals_colours):
    chunks, views, accessors, attrs = b"", [], [], {}
    def add(data, count, comp, typ, target, mn=None, mx=None):
        nonlocal chunks
        views.append({"buffer": 0, "byteOffset": len(chunks), "byteLength": len(data), "target": target})
        acc = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": typ}
        if mn is not None:
            acc["min"], acc["max"] = mn, mx
        accessors.append(acc)
        chunks = pad4(chunks + data)
        return len(accessors) - 1
    attrs["POSITION"] = add(pack("<3f", pos), len(pos), 5126, "VEC3", 34962, [-0.5] * 3, [0.5] * 3)
    if with_normals_colours:
        attrs["NORMAL"] = add(pack("<3f", nrm), len(nrm), 5126, "VEC3", 34962)
        attrs["COLOR_0"] = add(pack("<4f", col), len(col), 5126, "VEC4", 34962)
    ind = add(pad4(pack("<H", [(i,) for i in idx])), len(idx), 5123, "SCALAR", 34963)
    doc = {
        "asset": {"version": "2.0", "generator": "tools/make_gltf_assets.py"},
        "meshes": [{"name": "cube", "primitives": [{"attributes": attrs, "indices": ind}]}],
        "bufferViews": views,
        "accessors": accessors,
    }
    return doc, chunks

doc, data = build(True)
doc["buffers"] = [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}]
doc["nodes"] = [{"name": "cube", "mesh": 0}]
doc["scenes"] = [{"nodes": [0]}]
doc["scene"] = 0
with open("assets/meshes/cube.gltf", "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")

doc, data = build(False)
doc["buffers"] = [{"byteLength": len(data)}]
doc["nodes"] = [
    {"name": "parent", "mesh": 0, "translation": [2, 0, 0], "children": [1]},
    {"name": "child", "mesh": 0, "translation": [0, 0, 3]},
]
doc["scenes"] = [{"nodes": [0]}]
doc["scene"] = 0
js = json.dumps(doc).encode()
js += b" " * (-len(js) % 4)
body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(data), 0x004E4942) + data
with open("assets/meshes/nodes.glb", "wb") as f:
    f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
