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

# lit_scene.gltf: a whole Blender-style scene (engine::load_gltf_scene, assets/scenes/
# gltf_scene.ron): the cube above a brick-textured floor (TEXCOORD_0, the image an external
# file, UV origin top left), a perspective camera, KHR_lights_punctual point, spot and
# directional lights, an emissive-strength material.
cube_doc, cube_data = build(True)
floor_pos = [(-3, 0, -3), (3, 0, -3), (3, 0, 3), (-3, 0, 3)]
floor_nrm = [(0, 1, 0)] * 4
floor_uv = [(0, 2), (2, 2), (2, 0), (0, 0)]
floor_idx = [0, 2, 1, 0, 3, 2]  # CCW seen from +y
data = cube_data
views, accessors = cube_doc["bufferViews"], cube_doc["accessors"]
def add_floor(blob, count, comp, typ, target, mn=None, mx=None):
    global data
    views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob), "target": target})
    acc = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": typ}
    if mn is not None:
        acc["min"], acc["max"] = mn, mx
    accessors.append(acc)
    data = pad4(data + blob)
    return len(accessors) - 1
fp = add_floor(pack("<3f", floor_pos), 4, 5126, "VEC3", 34962, [-3, 0, -3], [3, 0, 3])
fn = add_floor(pack("<3f", floor_nrm), 4, 5126, "VEC3", 34962)
ft = add_floor(pack("<2f", floor_uv), 4, 5126, "VEC2", 34962)
fi = add_floor(pad4(pack("<H", [(i,) for i in floor_idx])), 6, 5123, "SCALAR", 34963)
scene = {
    "asset": {"version": "2.0", "generator": "tools/make_gltf_assets.py (Blender-style)"},
    "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
    "extensions": {"KHR_lights_punctual": {"lights": [
        {"name": "lamp", "type": "point", "color": [1.0, 0.85, 0.6], "intensity": 6.0, "range": 30.0},
        {"name": "spot", "type": "spot", "color": [0.5, 0.7, 1.0], "intensity": 14.0,
         "spot": {"innerConeAngle": 0.25, "outerConeAngle": 0.5}},
        {"name": "sky", "type": "directional", "color": [0.2, 0.22, 0.3], "intensity": 1.0},
    ]}},
    "meshes": [
        {"name": "cube", "primitives": [{"attributes": cube_doc["meshes"][0]["primitives"][0]["attributes"],
                                         "indices": cube_doc["meshes"][0]["primitives"][0]["indices"], "material": 1}]},
        {"name": "floor", "primitives": [{"attributes": {"POSITION": fp, "NORMAL": fn, "TEXCOORD_0": ft},
                                          "indices": fi, "material": 0}]},
    ],
    "materials": [
        {"name": "bricks", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "baseColorTexture": {"index": 0}}},
        {"name": "glow", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1]},
         "emissiveFactor": [0.1, 0.05, 0.0], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}},
    ],
    "textures": [{"source": 0, "sampler": 0}],
    "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
    "images": [{"uri": "../textures/bricks.png"}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.75, "znear": 0.1, "zfar": 100.0}}],
    "nodes": [
        {"name": "Floor", "mesh": 1},
        {"name": "Cube", "mesh": 0, "translation": [0, 0.8, 0], "rotation": [0, 0.3826834, 0, 0.9238795]},
        {"name": "Camera", "camera": 0, "translation": [0, 3.2, 6.5], "rotation": [-0.2079117, 0, 0, 0.9781476]},
        {"name": "Lamp", "translation": [2.0, 2.5, 1.5], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"name": "Spot", "translation": [-1.5, 4.0, -0.5], "rotation": [-0.7071068, 0, 0, 0.7071068],
         "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"name": "Sky", "rotation": [-0.3826834, 0, 0, 0.9238795], "extensions": {"KHR_lights_punctual": {"light": 2}}},
    ],
    "scenes": [{"nodes": [0, 1, 2, 3, 4, 5]}],
    "scene": 0,
    "bufferViews": views,
    "accessors": accessors,
    "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
}
with open("assets/meshes/lit_scene.gltf", "w") as f:
    json.dump(scene, f, indent=1)
    f.write("\n")
