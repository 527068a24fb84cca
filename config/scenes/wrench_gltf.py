#!/usr/bin/env python3
"""Writes wrench.gltf: the demo wrench's body for drawing (glTF 2.0, one buffer inline).

The same parts as the collision shapes of wrench-demo.yaml (tool frame: origin at the
stylus tip, the grip along u = (0, 0.5, 0.866)), with the grip as an octagonal bar
instead of a box. Run it again after changing the shapes: python3 wrench_gltf.py
"""
import base64
import json
import math
import struct

TILT = math.radians(-30)  # rpy [-30, 0, 0]: the part's z axis onto u


def rotate(p):
    x, y, z = p
    c, s = math.cos(TILT), math.sin(TILT)
    return (x, c * y - s * z, s * y + c * z)


def place(points, centre):
    return [tuple(a + b for a, b in zip(rotate(p), centre)) for p in points]


def box(size, centre):
    hx, hy, hz = (s / 2 for s in size)
    corners = [(sx * hx, sy * hy, sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return place(corners, centre), faces


def octagonal_bar(width, thickness, length, centre):
    ring = [(width / 2 * math.cos(a), thickness / 2 * math.sin(a)) for a in
            (math.pi / 8 + i * math.pi / 4 for i in range(8))]
    points = [(x, y, z) for z in (-length / 2, length / 2) for x, y in ring]
    faces = [(i, (i + 1) % 8, 8 + (i + 1) % 8, 8 + i) for i in range(8)]
    faces += [tuple(range(7, -1, -1)), tuple(range(8, 16))]
    return place(points, centre), faces


def triangles(parts):
    positions, indices = [], []
    for points, faces in parts:
        base = len(positions)
        positions += points
        for f in faces:
            for k in range(1, len(f) - 1):
                indices += [base + f[0], base + f[k], base + f[k + 1]]
    return positions, indices


def main():
    parts = [
        octagonal_bar(0.014, 0.005, 0.110, (0.0, 0.0375, 0.0650)),  # grip
        box((0.034, 0.006, 0.016), (0.0, 0.0, 0.0)),                 # head
        box((0.008, 0.006, 0.018), (-0.013, -0.0085, -0.0147)),      # jaws
        box((0.008, 0.006, 0.018), (0.013, -0.0085, -0.0147)),
    ]
    positions, indices = triangles(parts)
    pos_bytes = b"".join(struct.pack("<3f", *p) for p in positions)
    idx_bytes = b"".join(struct.pack("<H", i) for i in indices)
    data = pos_bytes + idx_bytes
    lo = [min(p[k] for p in positions) for k in range(3)]
    hi = [max(p[k] for p in positions) for k in range(3)]
    gltf = {
        "asset": {"version": "2.0", "generator": "config/scenes/wrench_gltf.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": "wrench"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "materials": [{"name": "steel", "pbrMetallicRoughness": {"baseColorFactor": [0.69, 0.71, 0.74, 1.0]}}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos_bytes), "target": 34962},
                        {"buffer": 0, "byteOffset": len(pos_bytes), "byteLength": len(idx_bytes), "target": 34963}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
                       "min": lo, "max": hi},
                      {"bufferView": 1, "componentType": 5123, "count": len(indices), "type": "SCALAR"}],
    }
    with open("wrench.gltf", "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
