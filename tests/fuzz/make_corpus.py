#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/).

The files are committed; rerun this only to change them:
    python3 tests/fuzz/make_corpus.py
fuzz_scene seeds are small glTF files, valid and broken (the bunny asset is
too big for a seed). A seed may carry an external buffer after the marker
"#qr-bin#" (fuzz_scene.cpp writes it as s.bin next to the scene file).
fuzz_raster seeds are byte strings; fuzz_raster.cpp maps any bytes to a case.
"""
import base64
import json
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
MARKER = b"#qr-bin#"


class Gltf:
    def __init__(self):
        self.doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": []}], "nodes": [],
                    "meshes": [], "accessors": [], "bufferViews": []}
        self.bin = bytearray()

    def view(self, data, stride=0):
        while len(self.bin) % 4:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            v["byteStride"] = stride
        self.bin += data
        self.doc["bufferViews"].append(v)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, view, component, typ, count, offset=0, **extra):
        a = {"bufferView": view, "componentType": component, "type": typ, "count": count, "byteOffset": offset}
        a.update(extra)
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def vec3(self, xyz):
        lo = [min(xyz[i::3]) for i in range(3)]
        hi = [max(xyz[i::3]) for i in range(3)]
        return self.accessor(self.view(struct.pack("<%df" % len(xyz), *xyz)), 5126, "VEC3", len(xyz) // 3,
                             min=lo, max=hi)

    def indices(self, idx, fmt="H", component=5123):
        return self.accessor(self.view(struct.pack("<%d%s" % (len(idx), fmt), *idx)), component, "SCALAR", len(idx))

    def node(self, n, root=False):
        self.doc["nodes"].append(n)
        i = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(i)
        return i

    def mesh(self, primitives, name="mesh"):
        self.doc["meshes"].append({"name": name, "primitives": primitives})
        return len(self.doc["meshes"]) - 1

    def light(self, l):
        self.doc.setdefault("extensionsUsed", ["KHR_lights_punctual"])
        self.doc.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {}).setdefault("lights", []).append(l)

    def embedded(self):
        d = dict(self.doc)
        d["buffers"] = [{"byteLength": len(self.bin),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        return json.dumps(d, separators=(",", ":")).encode()

    def external(self):
        d = dict(self.doc)
        d["buffers"] = [{"byteLength": len(self.bin), "uri": "s.bin"}]
        return json.dumps(d, separators=(",", ":")).encode() + MARKER + bytes(self.bin)

    def glb(self):
        d = dict(self.doc)
        d["buffers"] = [{"byteLength": len(self.bin)}]
        text = json.dumps(d, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        chunk = bytes(self.bin) + b"\0" * (-len(self.bin) % 4)
        total = 12 + 8 + len(text) + 8 + len(chunk)
        return (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(text), 0x4E4F534A) + text +
                struct.pack("<II", len(chunk), 0x004E4942) + chunk)


def tetra():
    """A tetrahedron with normals, a camera, a point light and a Phong material."""
    g = Gltf()
    pos = g.vec3([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1])
    nrm = g.vec3([-0.577, -0.577, -0.577, 1, 0, 0, 0, 1, 0, 0, 0, 1])
    idx = g.indices([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3])
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.4, 1]},
                           "extras": {"phong": {"ka": 0.1, "kd": 0.6, "ks": 0.3, "shininess": 50}}}]
    g.mesh([{"attributes": {"POSITION": pos, "NORMAL": nrm}, "indices": idx, "material": 0}], "tetra")
    g.doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1}}]
    g.light({"type": "point", "color": [1, 1, 1], "intensity": 1})
    root = g.node({"name": "root", "children": [1, 2, 3]}, root=True)
    g.node({"name": "tetra", "mesh": 0, "rotation": [0, 0.3826834, 0, 0.9238795]})
    g.node({"name": "camera", "camera": 0, "translation": [0.3, 0.3, 4]})
    g.node({"name": "lamp", "translation": [2, 5, 3], "extensions": {"KHR_lights_punctual": {"light": 0}}})
    assert root == 0
    return g


def strip_and_fan():
    """A strip and a fan without normals, byte indices; no camera, no light."""
    g = Gltf()
    pos = g.vec3([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0])
    strip = g.indices([0, 1, 2, 3, 4], "B", 5121)
    fan = g.indices([0, 1, 3, 4], "I", 5125)
    g.mesh([{"attributes": {"POSITION": pos}, "indices": strip, "mode": 5},
            {"attributes": {"POSITION": pos}, "indices": fan, "mode": 6}], "strips")
    g.node({"name": "strips", "mesh": 0, "scale": [2, 1, 1]}, root=True)
    return g


def several():
    """Two mesh nodes, two cameras, two lights, a matrix node, interleaved attributes."""
    g = Gltf()
    data = struct.pack("<18f", 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1)
    v = g.view(data, stride=24)
    pos = g.accessor(v, 5126, "VEC3", 3, 0)
    nrm = g.accessor(v, 5126, "VEC3", 3, 12)
    g.mesh([{"attributes": {"POSITION": pos, "NORMAL": nrm}}], "a")
    g.mesh([{"attributes": {"POSITION": pos}}], "b")
    g.doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.05, "zfar": 100}},
                        {"type": "perspective", "perspective": {"yfov": 0.5, "znear": 1}}]
    g.light({"type": "point", "intensity": 2})
    g.light({"type": "spot", "spot": {}})
    g.node({"name": "group", "matrix": [0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 5, 1],
            "children": [1, 2, 3, 4, 5, 6]}, root=True)
    g.node({"name": "a", "mesh": 0})
    g.node({"name": "b", "mesh": 1, "translation": [3, 0, 0]})
    g.node({"name": "cam0", "camera": 0, "translation": [0, 0, 3]})
    g.node({"name": "cam1", "camera": 1, "translation": [0, 0, 6]})
    g.node({"name": "l0", "translation": [0, 3, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}})
    g.node({"name": "l1", "translation": [3, 3, 0], "extensions": {"KHR_lights_punctual": {"light": 1}}})
    return g


def write(target, name, data):
    folder = os.path.join(HERE, "corpus", target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def scene_seeds():
    write("fuzz_scene", "tetra.gltf", tetra().embedded())
    write("fuzz_scene", "tetra.glb", tetra().glb())
    write("fuzz_scene", "tetra_external.gltf", tetra().external())
    write("fuzz_scene", "strip_fan.gltf", strip_and_fan().embedded())
    write("fuzz_scene", "several.gltf", several().embedded())
    write("fuzz_scene", "several.glb", several().glb())
    # Broken ones.
    glb = tetra().glb()
    write("fuzz_scene", "truncated.glb", glb[:-10])
    bad = bytearray(glb)
    bad[12:16] = struct.pack("<I", 0x00FFFFFF)
    write("fuzz_scene", "bad_chunk_length.glb", bytes(bad))
    g = tetra()
    g.doc["accessors"][0]["count"] = 5
    write("fuzz_scene", "accessor_overrun.gltf", g.embedded())
    g = tetra()
    g.doc["bufferViews"][0]["byteStride"] = 8
    write("fuzz_scene", "small_stride.gltf", g.embedded())
    g = tetra()
    g.doc["accessors"][2]["componentType"] = 5126
    write("fuzz_scene", "float_indices.gltf", g.embedded())
    g = tetra()
    g.doc["nodes"][1]["children"] = [0]
    write("fuzz_scene", "cycle.gltf", g.embedded())
    write("fuzz_scene", "missing_bin.gltf", tetra().external().split(MARKER)[0])
    write("fuzz_scene", "not_json.gltf", b'{"asset": {"version": "2.0"}, "nodes": [')


def raster_seeds():
    rng = random.Random(6)
    for k in range(8):
        write("fuzz_raster", "random%d" % k, bytes(rng.randrange(256) for _ in range(64 + 96 * k)))
    write("fuzz_raster", "zeros", bytes(256))
    write("fuzz_raster", "ones", b"\xff" * 256)


if __name__ == "__main__":
    scene_seeds()
    raster_seeds()
