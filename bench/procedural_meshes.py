#!/usr/bin/python3
"""Occluders the shared meshes do not include, made by formula, so that accuracy claims can
be checked on meshes the presets were not chosen on (docs/ACCURACY.md, "Meshes the presets
never saw"). Writes OBJ files, +y up, into OUT_DIR:

  torus-knot  a (2,3) torus knot tube: genus 1, its ground under loops of itself
  blob        a lumpy, stretched sphere: smooth, closed, nothing like a cap
  table       a top on four thin legs (five closed boxes): contact shadows under a roof
  arch        two pillars and a lintel (overlapping closed boxes): concave, open below
  dumbbell    two balls on a bar (overlapping closed parts)

  /usr/bin/python3 bench/procedural_meshes.py OUT_DIR
  AOF_MESHES=OUT_DIR AOF_SETS="contact outer" AOF_COUNT=1000 AOF_RAYS=4096 bench/accuracy.sh

Deterministic: the blob's lumps come from a fixed seed."""
import os
import sys

import numpy as np


def write_obj(path, vertices, triangles):
    with open(path, "w") as out:
        for v in vertices:
            out.write("v %.6f %.6f %.6f\n" % tuple(v))
        for t in triangles:
            out.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def icosphere(subdivisions):
    """Unit sphere, outward counter-clockwise triangles."""
    t = (1 + 5 ** 0.5) / 2
    vertices = [np.array(v, float) / np.linalg.norm(v) for v in (
        [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
        [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1])]
    triangles = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9],
                 [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2],
                 [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
                 [8, 6, 7], [9, 8, 1]]
    for _ in range(subdivisions):
        midpoints = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoints:
                m = vertices[a] + vertices[b]
                vertices.append(m / np.linalg.norm(m))
                midpoints[key] = len(vertices) - 1
            return midpoints[key]

        finer = []
        for a, b, c in triangles:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            finer += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        triangles = finer
    return np.array(vertices), np.array(triangles)


def closed_tube(curve, radius, along, around):
    """A tube of the given radius around a closed curve u -> point, u in [0, 2 pi)."""
    u = np.linspace(0, 2 * np.pi, along, endpoint=False)
    centres = np.array([curve(x) for x in u])
    vertices = []
    for i in range(along):
        tangent = centres[(i + 1) % along] - centres[i - 1]
        tangent /= np.linalg.norm(tangent)
        normal = np.cross(tangent, [0.3, 1.0, 0.2])
        normal /= np.linalg.norm(normal)
        binormal = np.cross(tangent, normal)
        for j in range(around):
            angle = 2 * np.pi * j / around
            vertices.append(centres[i] + radius * (np.cos(angle) * normal + np.sin(angle) * binormal))
    triangles = []
    for i in range(along):
        for j in range(around):
            a, b = i * around + j, (i + 1) % along * around + j
            c, d = (i + 1) % along * around + (j + 1) % around, i * around + (j + 1) % around
            triangles += [[a, b, c], [a, c, d]]
    vertices, triangles = np.array(vertices), np.array(triangles)
    first = triangles[0]
    facing = np.cross(vertices[first[1]] - vertices[first[0]], vertices[first[2]] - vertices[first[0]])
    if np.dot(facing, vertices[first[0]] - centres[0]) < 0:  # wound inwards: flip every triangle
        triangles = triangles[:, ::-1]
    return vertices, triangles


def boxes(extents):
    """Closed axis-aligned boxes, each (low corner, high corner), outward triangles."""
    vertices, triangles = [], []
    faces = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
             [2, 3, 7], [2, 7, 6], [1, 2, 6], [1, 6, 5], [0, 4, 7], [0, 7, 3]]
    for (x0, y0, z0), (x1, y1, z1) in extents:
        base = len(vertices)
        vertices += [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                     [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]]
        triangles += [[base + a, base + b, base + c] for a, b, c in faces]
    return np.array(vertices, float), np.array(triangles)


def merged(parts):
    vertices, triangles = [], []
    for v, t in parts:
        triangles += (np.asarray(t) + len(vertices)).tolist()
        vertices += np.asarray(v).tolist()
    return np.array(vertices), np.array(triangles)


def torus_knot():
    def curve(u):
        ring = 1 + 0.45 * np.cos(3 * u)
        return np.array([ring * np.cos(2 * u), 0.45 * np.sin(3 * u), ring * np.sin(2 * u)])
    return closed_tube(curve, 0.22, 240, 20)


def blob():
    vertices, triangles = icosphere(4)
    directions = np.random.default_rng(7).normal(size=(6, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    radius = 1 + sum(0.12 * np.cos(3 * (vertices @ d) + k) for k, d in enumerate(directions))
    return vertices * radius[:, None] * np.array([1.6, 0.7, 1.0]), triangles


def table():
    legs = [((sx * 0.9 - 0.06, 0, sz * 0.5 - 0.06), (sx * 0.9 + 0.06, 0.9, sz * 0.5 + 0.06))
            for sx in (-1, 1) for sz in (-1, 1)]
    return boxes([((-1, 0.9, -0.6), (1, 1, 0.6))] + legs)


def arch():
    return boxes([((-1, 0, -0.3), (-0.6, 1.2, 0.3)), ((0.6, 0, -0.3), (1, 1.2, 0.3)),
                  ((-1.1, 1.1, -0.35), (1.1, 1.5, 0.35))])


def dumbbell():
    ball_vertices, ball_triangles = icosphere(3)
    bar = boxes([((-1, 0.48, -0.12), (1, 0.72, 0.12))])
    return merged([(ball_vertices * 0.6 + [-1, 0.6, 0], ball_triangles),
                   (ball_vertices * 0.6 + [1, 0.6, 0], ball_triangles), bar])


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: procedural_meshes.py OUT_DIR")
    os.makedirs(sys.argv[1], exist_ok=True)
    for name, make in (("torus-knot", torus_knot), ("blob", blob), ("table", table),
                       ("arch", arch), ("dumbbell", dumbbell)):
        write_obj(os.path.join(sys.argv[1], name + ".obj"), *make())


if __name__ == "__main__":
    main()
