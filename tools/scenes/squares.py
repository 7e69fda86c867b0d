#!/usr/bin/env python3
"""Writes a glTF scene of COUNT squares in a row, each its own mesh node with
its own material, for the scene-limit tests (issue 12): the firmware build
checks that a scene beyond its core's limits (qraster/config.h:
QR_MAX_OBJECTS, QR_MAX_FRAMES) fails to compile with one line.

Each square hangs under DEPTH empty nodes of its own (default 0), so the
scene needs COUNT * (DEPTH + 1) + 3 frames: the root, the squares and their
parents, the camera and the lamp. One file, the buffer a data: URI.

Usage: python3 tools/scenes/squares.py OUT.gltf COUNT [DEPTH]
"""
import base64
import json
import struct
import sys


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__.strip().splitlines()[-1])
    out, count = sys.argv[1], int(sys.argv[2])
    depth = int(sys.argv[3]) if len(sys.argv) == 4 else 0
    if count < 1 or depth < 0:
        sys.exit("squares.py: COUNT >= 1 and DEPTH >= 0")
    positions = [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0]
    indices = [0, 1, 2, 0, 2, 3]
    data = struct.pack("<12f", *positions) + struct.pack("<6H", *indices)
    doc = {
        "asset": {"version": "2.0", "generator": "tools/scenes/squares.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 4,
                       "min": [-1, -1, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5123, "type": "SCALAR", "count": 6}],
        "materials": [],
        "meshes": [],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
        "nodes": [{"name": "scene", "children": []}],
    }
    nodes = doc["nodes"]
    for k in range(count):
        doc["materials"].append({"pbrMetallicRoughness": {"baseColorFactor": [0.3 + 0.6 * k / max(count - 1, 1), 0.6, 0.5, 1]}})
        doc["meshes"].append({"name": "square%d" % k, "primitives": [
            {"attributes": {"POSITION": 0}, "indices": 1, "material": k}]})
        parent = 0
        x = 3.0 * (k - (count - 1) / 2)
        for d in range(depth):
            nodes.append({"name": "holder%d_%d" % (k, d), "children": []})
            nodes[parent]["children"].append(len(nodes) - 1)
            parent = len(nodes) - 1
        nodes.append({"name": "square%d" % k, "mesh": k, "translation": [x, 0, 0]})
        nodes[parent]["children"].append(len(nodes) - 1)
    nodes.append({"name": "camera", "camera": 0, "translation": [0, 0, 3.0 * count + 4]})
    nodes.append({"name": "lamp", "translation": [2, 4, 2.0 * count + 4],
                  "extensions": {"KHR_lights_punctual": {"light": 0}}})
    nodes[0]["children"] += [len(nodes) - 2, len(nodes) - 1]
    with open(out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
