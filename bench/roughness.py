#!/usr/bin/python3
"""The sweep's sphere roughness probe (bench/sweep.py, roughness_probe) for one set of bake
flags, without the sweep: texel-scale blotches, which an error averaged over scattered
receivers does not see. Prints the roughness and the bunny's warm process wall (median).

  /usr/bin/python3 bench/roughness.py [--aof build/aof] [--runs 5] [--mesh MESH] -- BAKE_FLAGS...

Lower is smoother; the sweep keeps settings above 0.05 off its front (ROUGHNESS_LIMIT)."""
import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep  # noqa: E402  (the probe and the bake runner live there)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aof", default="build/aof")
    parser.add_argument("--runs", type=int, default=5, help="warm bakes of --mesh to time (0: none)")
    parser.add_argument("--mesh", default="../shared/meshes/stanford-bunny.obj")
    parser.add_argument("flags", nargs="*", help="aof bake flags (after --)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        cache = os.path.join(work, "cache")
        os.makedirs(cache)
        roughness = sweep.roughness_probe(args.aof, "opencl", args.flags, work, cache)
        walls = []
        if args.runs > 0:
            field = os.path.join(work, "mesh.aof")
            sweep.bake(args.aof, args.mesh, "opencl", args.flags, field, cache)  # fills the kernel caches
            for _ in range(args.runs):
                walls.append(sweep.bake(args.aof, args.mesh, "opencl", args.flags, field, cache)[1])
    line = "flags [%s]  roughness %.5f" % (" ".join(args.flags), roughness)
    if walls:
        line += "  %s warm %.3f s (median of %d)" % (os.path.basename(args.mesh), statistics.median(walls), len(walls))
    print(line)


if __name__ == "__main__":
    main()
