#!/usr/bin/env python3
"""Writes the glTF test assets in this folder (deterministic: rerunning gives identical files).

    python3 tests/data/gltf/make_assets.py

two_boxes.gltf  The valid scene: two unit boxes, two materials, a four-node hierarchy. Data URIs
                only, so the file stands alone.
two_boxes.glb   The same scene as binary glTF, its images stored in bufferViews.
broken_*.gltf   One defect each (see BROKEN below); tests/unit/test_scene_gltf.cpp expects
                exactly one error from each and asserts on its message.

The scene, which the tests check by hand:
  node 0 "root"    T(1, 0, 0) * R_y(90 deg) * S(2), children 1 and 2
  node 1 "box_a"   T(0, 0.5, 0), mesh 0: interleaved position/normal/uv (stride 32),
                   24 vertices, 36 UNSIGNED_SHORT indices, material 0
  node 2 "holder"  matrix = T(0, 0, -2), child 3
  node 3 "box_b"   S(1, 2, 1), mesh 1: separate position and uv views, NO normals (the loader
                   computes flat ones), 36 UNSIGNED_BYTE indices, material 1
  material 0 "red_plastic"     base (0.8, 0.1, 0.1, 1), metallic 0, roughness 0.25
  material 1 "textured_metal"  base (1, 1, 1, 1), metallic 1, roughness 0.5,
                               baseColorTexture = 2x2 RGB PNG (red, green / blue, white),
                               metallicRoughnessTexture = 2x2 RGBA PNG, every texel (0, 128, 255, 255)
Box vertex order matches fg::scene::make_box: faces +X, -X, +Y, -Y, +Z, -Z, each corner
c - u - v, c + u - v, c + u + v, c - u + v with v = cross(n, u).
"""

import base64
import copy
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))

FACES = [  # (outward normal n, in-plane axis u)
    ((1, 0, 0), (0, 0, -1)), ((-1, 0, 0), (0, 0, 1)), ((0, 1, 0), (1, 0, 0)),
    ((0, -1, 0), (1, 0, 0)), ((0, 0, 1), (1, 0, 0)), ((0, 0, -1), (-1, 0, 0)),
]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit_box():
    """24 (position, normal, uv) tuples and 36 indices of the box with half extent 0.5."""
    verts, idx = [], []
    for n, u in FACES:
        v = cross(n, u)
        base = len(verts)
        for s, t in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p = tuple(0.5 * (n[k] + s * u[k] + t * v[k]) for k in range(3))
            verts.append((p, n, ((s + 1) / 2, (1 - t) / 2)))
        idx += [base + i for i in (0, 1, 2, 0, 2, 3)]
    return verts, idx


def png(width, height, pixels, channels):
    """A minimal 8-bit PNG (colour type 2 for RGB, 6 for RGBA) from a flat list of channel values."""
    color_type = {3: 2, 4: 6}[channels]
    row = width * channels
    raw = b"".join(b"\x00" + bytes(pixels[y * row:(y + 1) * row]) for y in range(height))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


BASE_COLOR_PNG = png(2, 2, [255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255], 3)
METAL_ROUGH_PNG = png(2, 2, [0, 128, 255, 255] * 4, 4)


class Buffer:
    """Appends 4-byte-aligned blocks and records one bufferView per block."""

    def __init__(self):
        self.data = bytearray()
        self.views = []

    def add(self, payload, stride=None, target=None):
        while len(self.data) % 4:
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload)}
        if stride:
            view["byteStride"] = stride
        if target:
            view["target"] = target
        self.data += payload
        self.views.append(view)
        return len(self.views) - 1


def build(nan_vertex=None, bad_index=None, images_in_buffer=False):
    """The valid scene as (gltf dict, buffer bytes); the keyword arguments inject data defects."""
    verts, idx = unit_box()
    buf = Buffer()
    interleaved = b"".join(struct.pack("<8f", *p, *n, *uv) for p, n, uv in verts)
    v_a = buf.add(interleaved, stride=32, target=34962)
    a_idx = list(idx)
    if bad_index is not None:
        a_idx[bad_index[0]] = bad_index[1]
    i_a = buf.add(struct.pack("<36H", *a_idx), target=34963)
    positions = [list(p) for p, _, _ in verts]
    if nan_vertex is not None:
        positions[nan_vertex][0] = float("nan")
    p_b = buf.add(b"".join(struct.pack("<3f", *p) for p in positions), target=34962)
    t_b = buf.add(b"".join(struct.pack("<2f", *uv) for _, _, uv in verts), target=34962)
    i_b = buf.add(struct.pack("<36B", *idx), target=34963)

    lo = [min(p[k] for p, _, _ in verts) for k in range(3)]
    hi = [max(p[k] for p, _, _ in verts) for k in range(3)]
    accessors = [
        {"bufferView": v_a, "byteOffset": 0, "componentType": 5126, "count": 24, "type": "VEC3", "min": lo, "max": hi},
        {"bufferView": v_a, "byteOffset": 12, "componentType": 5126, "count": 24, "type": "VEC3"},
        {"bufferView": v_a, "byteOffset": 24, "componentType": 5126, "count": 24, "type": "VEC2"},
        {"bufferView": i_a, "componentType": 5123, "count": 36, "type": "SCALAR"},
        {"bufferView": p_b, "componentType": 5126, "count": 24, "type": "VEC3", "min": lo, "max": hi},
        {"bufferView": t_b, "componentType": 5126, "count": 24, "type": "VEC2"},
        {"bufferView": i_b, "componentType": 5121, "count": 36, "type": "SCALAR"},
    ]
    if images_in_buffer:
        images = [
            {"name": "base_color", "bufferView": buf.add(BASE_COLOR_PNG), "mimeType": "image/png"},
            {"name": "metal_rough", "bufferView": buf.add(METAL_ROUGH_PNG), "mimeType": "image/png"},
        ]
    else:
        images = [
            {"name": "base_color", "uri": "data:image/png;base64," + base64.b64encode(BASE_COLOR_PNG).decode()},
            {"name": "metal_rough", "uri": "data:image/png;base64," + base64.b64encode(METAL_ROUGH_PNG).decode()},
        ]
    s45 = math.sqrt(0.5)
    gltf = {
        "asset": {"version": "2.0", "generator": "framegraph tests/data/gltf/make_assets.py"},
        "scene": 0,
        "scenes": [{"name": "two_boxes", "nodes": [0]}],
        "nodes": [
            {"name": "root", "translation": [1, 0, 0], "rotation": [0, s45, 0, s45], "scale": [2, 2, 2],
             "children": [1, 2]},
            {"name": "box_a", "mesh": 0, "translation": [0, 0.5, 0]},
            {"name": "holder", "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -2, 1], "children": [3]},
            {"name": "box_b", "mesh": 1, "scale": [1, 2, 1]},
        ],
        "meshes": [
            {"name": "box_a", "primitives": [
                {"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0,
                 "mode": 4}]},
            {"name": "box_b", "primitives": [
                {"attributes": {"POSITION": 4, "TEXCOORD_0": 5}, "indices": 6, "material": 1}]},
        ],
        "materials": [
            {"name": "red_plastic", "pbrMetallicRoughness": {
                "baseColorFactor": [0.8, 0.1, 0.1, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.25}},
            {"name": "textured_metal", "pbrMetallicRoughness": {
                "baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.5,
                "baseColorTexture": {"index": 0}, "metallicRoughnessTexture": {"index": 1}}},
        ],
        "textures": [{"sampler": 0, "source": 0}, {"sampler": 0, "source": 1}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "images": images,
        "accessors": accessors,
        "bufferViews": buf.views,
        "buffers": [{"byteLength": len(buf.data)}],
    }
    return gltf, bytes(buf.data)


def embed(gltf, data):
    gltf = copy.deepcopy(gltf)
    gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    return gltf


def write_json(name, gltf):
    with open(os.path.join(HERE, name), "w", encoding="utf-8") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


def write_glb(name, gltf, data):
    doc = json.dumps(gltf, separators=(",", ":")).encode()
    doc += b" " * (-len(doc) % 4)
    data += b"\x00" * (-len(data) % 4)
    body = struct.pack("<II", len(doc), 0x4E4F534A) + doc + struct.pack("<II", len(data), 0x004E4942) + data
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def mutated(edit):
    gltf, data = build()
    gltf = embed(gltf, data)
    edit(gltf)
    return gltf


def set_path(*path_and_value):
    *path, value = path_and_value

    def edit(g):
        node = g
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return edit


# name -> the valid scene with one defect
BROKEN = {
    # buffer 0 points at a file that does not exist
    "broken_missing_buffer.gltf": lambda: mutated(set_path("buffers", 0, "uri", "missing_buffer.bin")),
    # box_a's index 5 is 99, and the box has 24 vertices
    "broken_index_out_of_range.gltf": lambda: embed(*build(bad_index=(5, 99))),
    # box_b's vertex 3 has x = NaN
    "broken_non_finite_position.gltf": lambda: embed(*build(nan_vertex=3)),
    # box_b's POSITION accessor is VEC2
    "broken_position_type.gltf": lambda: mutated(set_path("accessors", 4, "type", "VEC2")),
    # box_b's POSITION accessor claims 1000 vertices, beyond its 288-byte bufferView
    "broken_accessor_out_of_range.gltf": lambda: mutated(set_path("accessors", 4, "count", 1000)),
    # box_b's position bufferView runs 4096 bytes past the end of the buffer
    "broken_buffer_view_out_of_range.gltf": lambda: mutated(set_path("bufferViews", 2, "byteLength", 4096)),
    # box_a is drawn as POINTS
    "broken_points_mode.gltf": lambda: mutated(set_path("meshes", 0, "primitives", 0, "mode", 0)),
    # the default scene has no nodes
    "broken_empty_scene.gltf": lambda: mutated(set_path("scenes", 0, "nodes", [])),
    # box_b's node lists the holder, its parent, as a child: a cycle
    "broken_node_cycle.gltf": lambda: mutated(set_path("nodes", 3, "children", [2])),
}


def main():
    gltf, data = build()
    write_json("two_boxes.gltf", embed(gltf, data))
    glb, glb_data = build(images_in_buffer=True)
    write_glb("two_boxes.glb", glb, glb_data)
    for name, make in BROKEN.items():
        write_json(name, make())
    with open(os.path.join(HERE, "broken_not_json.gltf"), "w", encoding="utf-8") as f:
        f.write("{ this is not JSON\n")


if __name__ == "__main__":
    main()
