#!/usr/bin/env python3
"""Writes scenes/tabletop.gltf: a glTF 2.0 example (docs/SCENES.md) with a torus used by
three nodes (two rigid instances, one under a parent, one stretched: a field of its own), a
small table that only receives, no ground plane, and a camera. Deterministic output.
Usage: scenes/make_tabletop_gltf.py [OUT]"""
import base64
import json
import math
import struct
import sys


def torus(major=0.35, minor=0.12, segments=48, sides=24):
    positions, indices = [], []
    for i in range(segments):
        u = 2 * math.pi * i / segments
        for j in range(sides):
            v = 2 * math.pi * j / sides
            r = major + minor * math.cos(v)
            positions.append((r * math.cos(u), minor * math.sin(v), r * math.sin(u)))
    for i in range(segments):
        for j in range(sides):
            a = i * sides + j
            b = ((i + 1) % segments) * sides + j
            c = ((i + 1) % segments) * sides + (j + 1) % sides
            d = i * sides + (j + 1) % sides
            indices += [a, c, b, a, d, c]
    return positions, indices


def box(x, y, z):
    positions = [(sx * x / 2, sy * y / 2, sz * z / 2) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    indices = []
    for a, b, c, d in faces:
        indices += [a, b, c, a, c, d]
    return positions, indices


def main(out):
    document = {"asset": {"version": "2.0", "generator": "scenes/make_tabletop_gltf.py"},
                "scene": 0, "meshes": [], "accessors": [], "bufferViews": [], "materials": [
                    {"name": "ceramic", "pbrMetallicRoughness": {"baseColorFactor": [0.78, 0.8, 0.85, 1]}},
                    {"name": "wood", "pbrMetallicRoughness": {"baseColorFactor": [0.62, 0.5, 0.38, 1]}}]}
    buffer = bytearray()
    for name, (positions, indices), material in (("torus", torus(), 0), ("table", box(3.0, 0.1, 2.0), 1)):
        start = len(buffer)
        for p in positions:
            buffer += struct.pack("<3f", *p)
        index_start = len(buffer)
        buffer += struct.pack("<%dI" % len(indices), *indices)
        views = len(document["bufferViews"])
        document["bufferViews"] += [{"buffer": 0, "byteOffset": start, "byteLength": index_start - start},
                                    {"buffer": 0, "byteOffset": index_start, "byteLength": len(buffer) - index_start}]
        low = [min(p[k] for p in positions) for k in range(3)]
        high = [max(p[k] for p in positions) for k in range(3)]
        accessors = len(document["accessors"])
        document["accessors"] += [
            {"bufferView": views, "componentType": 5126, "count": len(positions), "type": "VEC3",
             "min": low, "max": high},
            {"bufferView": views + 1, "componentType": 5125, "count": len(indices), "type": "SCALAR"}]
        document["meshes"].append({"name": name, "primitives": [
            {"attributes": {"POSITION": accessors}, "indices": accessors + 1, "material": material}]})
    document["buffers"] = [{"byteLength": len(buffer),
                            "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buffer)).decode()}]
    quarter = math.sqrt(0.5)
    auto = {"aof": {"bake": {"simplify": "auto"}}}
    document["nodes"] = [
        {"name": "table", "mesh": 1, "translation": [0, 0.05, 0], "extras": {"aof": {"casts": False}}},
        {"name": "torus left", "mesh": 0, "translation": [-0.85, 0.22, 0.05], "extras": auto},
        {"name": "stack", "translation": [0.8, 0.0, -0.3], "rotation": [0, quarter, 0, quarter], "children": [3]},
        {"name": "torus right", "mesh": 0, "translation": [0, 0.196, 0], "scale": [0.8, 0.8, 0.8], "extras": auto},
        {"name": "torus stretched", "mesh": 0, "translation": [0.1, 0.22, 0.5], "scale": [1.4, 1, 0.6],
         "extras": auto},
        {"name": "camera", "camera": 0, "translation": [0, 1.55, 2.5],
         "rotation": [-0.2756374, 0, 0, 0.9612617]}]
    document["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.75, "znear": 0.05, "aspectRatio": 1.6}}]
    document["scenes"] = [{"name": "tabletop", "nodes": [0, 1, 2, 4, 5],
                           "extras": {"aof": {"background": [0.55, 0.62, 0.72], "ambient": [0.9, 0.92, 1.0]}}}]
    with open(out, "w") as f:
        json.dump(document, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "scenes/tabletop.gltf")
