#!/usr/bin/python3
"""The speed/accuracy sweep (docs/BENCHMARKS.md): bakes shared meshes over the bake settings,
the presets and the peer samplers, and measures bake time (cold first run, then the median of
warm runs), peak memory, field size and the error against ray-traced ground truth.

Writes RESULTS_DIR/sweep.csv, RESULTS_DIR/pareto.png (error against bake time, the Pareto
front marked, one colour per mesh) and RESULTS_DIR/machine.txt.

Usage: bench/sweep.py [--build build] [--out bench-results] [--runs 3] [--meshes a.obj,b.obj]
                      [--quick]
"""
import argparse
import csv
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESH_DIR = os.path.join(ROOT, "..", "shared", "meshes")

# One row per setting: the sampler and the aof bake options beyond the default preset. Each
# dimension is varied alone around the default preset (a star), plus the presets and peers.
SETTINGS = [
    ("preset draft", "opencl", ["--preset", "draft"]),
    ("preset default", "opencl", ["--preset", "default"]),
    ("preset high", "opencl", ["--preset", "high"]),
    ("face 8", "opencl", ["--face-size", "8"]),
    ("face 16", "opencl", ["--face-size", "16"]),
    ("face 32", "opencl", ["--face-size", "32"]),
    ("face 64", "opencl", ["--face-size", "64"]),
    ("radial 4", "opencl", ["--radial-samples", "4"]),
    ("radial 8", "opencl", ["--radial-samples", "8"]),
    ("radial 12", "opencl", ["--radial-samples", "12"]),
    ("depth cube 16", "opencl", ["--depth-cube", "16"]),
    ("depth cube 24", "opencl", ["--depth-cube", "24"]),
    ("depth cube 32", "opencl", ["--depth-cube", "32"]),
    ("depth cube 48", "opencl", ["--depth-cube", "48"]),
    # The default before homer's contact set asked for face 20 (issue 13): face 16, a 48 depth
    # cube, filter 0.25.
    ("face 16, depth cube 48, filter 0.25", "opencl",
     ["--face-size", "16", "--depth-cube", "48", "--filter-width", "0.25"]),
    ("supersampling 1", "opencl", ["--supersampling", "1"]),
    # The default until issue 13's footprint finding (docs/ACCURACY.md): one fine texel, filter 0.5.
    ("supersampling 1, filter 0.5", "opencl", ["--supersampling", "1", "--filter-width", "0.5"]),
    ("supersampling 3", "opencl", ["--supersampling", "3"]),
    ("filter 0.2", "opencl", ["--filter-width", "0.2"]),
    ("filter 0.3", "opencl", ["--filter-width", "0.3"]),
    ("filter 0.35", "opencl", ["--filter-width", "0.35"]),
    ("filter 0.5", "opencl", ["--filter-width", "0.5"]),
    ("filter 0.65", "opencl", ["--filter-width", "0.65"]),
    ("face 32, filter 0.5", "opencl", ["--face-size", "32", "--filter-width", "0.5"]),
    ("fp32", "opencl", ["--payload", "fp32"]),
    ("simplify none", "opencl", ["--simplify", "0"]),
    ("simplify 250", "opencl", ["--simplify", "250"]),
    ("simplify 500", "opencl", ["--simplify", "500"]),
    ("simplify 2000", "opencl", ["--simplify", "2000"]),
    ("simplify 8000", "opencl", ["--simplify", "8000"]),
    ("simplify 1000 openmesh", "opencl", ["--simplifier", "openmesh"]),
    ("simplify 250 openmesh", "opencl", ["--simplify", "250", "--simplifier", "openmesh"]),
    ("simplify auto", "opencl", ["--simplify", "auto"]),
    ("simplify auto openmesh", "opencl", ["--simplify", "auto", "--simplifier", "openmesh"]),
    ("lod off", "opencl", ["--lod", "off"]),
    # Peers: the same sample points and fit, Omega and Upsilon from other samplers.
    ("embree default", "embree", []),
    ("embree full mesh", "embree", ["--simplify", "0"]),
    ("embree full mesh, depth cube 16", "embree", ["--simplify", "0", "--depth-cube", "16"]),
    ("embree full mesh, depth cube 32", "embree", ["--simplify", "0", "--depth-cube", "32"]),
    ("embree full mesh, radial 4, depth cube 16", "embree",
     ["--simplify", "0", "--radial-samples", "4", "--depth-cube", "16"]),
    ("reference default", "reference", []),
]
QUICK = {"preset draft", "preset default", "preset high", "lod off", "embree full mesh", "reference default"}
MESHES = ["spot.obj", "stanford-bunny.obj", "fandisk.obj"]
EVAL_POINTS, EVAL_RAYS = 1000, 256


def run(command, env=None):
    started = time.monotonic()
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    wall = time.monotonic() - started
    if result.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (result.returncode, " ".join(command), result.stderr.strip()))
    return result.stdout, wall


def machine_description(aof):
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    devices, _ = run([aof, "devices"])
    return "%s, %d logical cores, %s\n%s" % (cpu, os.cpu_count(), platform.platform(), devices.strip())


_FIELD_ONLY = {}


def field_only_flags(aof):
    """["--no-self"] where this aof bakes self-occlusion by default (issue 18), [] for an older
    build (bench/roughness.py --aof OLD_AOF: issue 13's bar is the build it was filed against)."""
    if aof not in _FIELD_ONLY:
        help_text, _ = run([aof, "bake", "--help"])
        _FIELD_ONLY[aof] = ["--no-self"] if "--no-self" in help_text else []
    return _FIELD_ONLY[aof]


def bake(aof, mesh, sampler, options, field, cache_dir):
    # Both kernel caches, PoCL's and the project's binary cache, in cache_dir: an empty one
    # is a cold start.
    env = dict(os.environ, POCL_CACHE_DIR=cache_dir, AOF_KERNEL_CACHE_DIR=os.path.join(cache_dir, "kernels"))
    # The field bake alone: aof bake also bakes self-occlusion by default (issue 18, timed by
    # bench/self_occlusion.sh).
    out, wall = run([aof, "bake", mesh, "-o", field, "--sampler", sampler, "--json", "-q"] + field_only_flags(aof) + options,
                    env)
    return json.loads(out), wall


def evaluate(aof, mesh, field):
    errors = {}
    for point_set in ("shell", "ground"):
        out, _ = run([aof, "eval", mesh, field, "--set", point_set, "--count", str(EVAL_POINTS), "--rays",
                      str(EVAL_RAYS), "--json"])
        near = json.loads(out)["field"]["near"]
        errors[point_set] = near
    return errors


def roughness_probe(aof, sampler, options, work, cache_dir):
    """Texel-scale artefacts, which an error averaged over scattered receivers does not see:
    the unit sphere's field (these settings) on a 161 x 161 grid of the plane 1.3 below its
    centre, against the sphere's exact AO (a cap: the model is exact there). Returns the RMS
    of the discrete Laplacian of (field - exact) where the exact AO is at least 0.02, times
    1000: filter 0.5 (0.077) shows blotches in the demo render, filter 0.65 (0.045) does not."""
    import numpy as np
    xs = np.linspace(-2.0, 2.0, 161)
    grid = os.path.join(work, "grid.csv")
    if not os.path.exists(grid):
        with open(grid, "w") as f:
            f.write("x,y,z,nx,ny,nz\n")
            for z in xs:
                for x in xs:
                    f.write("%.6f,-1.3,%.6f,0,1,0\n" % (x, z))
    field = os.path.join(work, "sphere.aof")
    bake(aof, "builtin:sphere", sampler, options, field, cache_dir)
    out, _ = run([aof, "query", field, "--points", grid])
    data = np.loadtxt(out.splitlines()[1:], delimiter=",")
    p, ao = data[:, 0:3], data[:, 6]
    r = np.linalg.norm(p, axis=1)
    h = np.clip(1.0 - np.sqrt(1.0 - 1.0 / r ** 2), 0.0, 1.0)  # Omega / 2 pi
    cb = np.clip(1.3 / r, -1.0, 1.0)  # normal (0, 1, 0), centre at (0, 1.3, 0) relative
    s2 = h * (2 - h)
    sb = np.sqrt(np.maximum(1 - cb * cb, 1e-30))
    x = (1 - h) / np.sqrt(np.maximum(s2, 1e-30))
    y = np.clip(-x * cb / sb, -1, 1)
    q = sb * np.sqrt(1 - y * y)
    partial = np.clip(((cb * np.arccos(y) - x * q) * s2 + np.arctan2(q, x)) / np.pi, 0, 1)
    exact = np.where(cb * cb >= s2, cb * s2, partial)
    n = len(xs)
    error, exact = (ao - exact).reshape(n, n), exact.reshape(n, n)
    laplacian = 4 * error[1:-1, 1:-1] - error[:-2, 1:-1] - error[2:, 1:-1] - error[1:-1, :-2] - error[1:-1, 2:]
    mask = exact[1:-1, 1:-1] >= 0.02
    return 1000.0 * float(np.sqrt(np.mean(laplacian[mask] ** 2)))


# Settings rougher than this (roughness_probe) show texel blotches: never on the front.
ROUGHNESS_LIMIT = 0.05


def pareto_front(rows):
    """Smooth rows (roughness within ROUGHNESS_LIMIT) not dominated in (warm seconds, error):
    no other smooth row is at least as fast and as accurate, and better in one."""
    rows = [r for r in rows if r["sphere_roughness"] <= ROUGHNESS_LIMIT]
    front = []
    for row in rows:
        dominated = any(other["warm_s"] <= row["warm_s"] and other["error"] <= row["error"] and
                        (other["warm_s"] < row["warm_s"] or other["error"] < row["error"]) for other in rows)
        if not dominated:
            front.append(row)
    return front


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(9, 6), dpi=110)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    markers = {"opencl": "o", "embree": "s", "reference": "^"}
    for index, mesh in enumerate(sorted({r["mesh"] for r in rows})):
        mine = [r for r in rows if r["mesh"] == mesh]
        colour = colours[index % len(colours)]
        for sampler, marker in markers.items():
            points = [r for r in mine if r["sampler"] == sampler and r["sphere_roughness"] <= ROUGHNESS_LIMIT]
            rough = [r for r in mine if r["sampler"] == sampler and r["sphere_roughness"] > ROUGHNESS_LIMIT]
            if points:
                axes.scatter([r["warm_s"] for r in points], [r["error"] for r in points], c=colour, marker=marker,
                             s=28, alpha=0.55, label="%s (%s)" % (mesh, sampler))
            if rough:
                axes.scatter([r["warm_s"] for r in rough], [r["error"] for r in rough], facecolors="none",
                             edgecolors=colour, marker=marker, s=28, alpha=0.7)
        front = sorted(pareto_front(mine), key=lambda r: r["warm_s"])
        axes.plot([r["warm_s"] for r in front], [r["error"] for r in front], c=colour, lw=1.5)
        for r in front:
            axes.annotate(r["setting"], (r["warm_s"], r["error"]), fontsize=6, xytext=(3, 3),
                          textcoords="offset points", color=colour)
    axes.set_xscale("log")
    axes.set_xlabel("bake time, warm kernel cache, median (s)")
    axes.set_ylabel("MAE near the occluder vs ray-traced ground truth (mean of shell and ground sets)")
    axes.set_title("aofield: error against bake time; lines join each mesh's Pareto front\n"
                   "(hollow: texel blotches, sphere roughness > %.2f, kept off the front)" % ROUGHNESS_LIMIT, fontsize=10)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=6, ncol=2)
    figure.tight_layout()
    figure.savefig(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--out", default=os.path.join(ROOT, "bench-results"))
    parser.add_argument("--runs", type=int, default=3, help="warm runs per setting (median)")
    parser.add_argument("--meshes", default=",".join(MESHES))
    parser.add_argument("--quick", action="store_true", help="presets and peers only")
    parser.add_argument("--only", default="", help="semicolon-separated setting names to run (default: all)")
    parser.add_argument("--replot", action="store_true", help="only redraw OUT/pareto.png and the front from OUT/sweep.csv")
    parser.add_argument("--update", action="store_true",
                        help="keep the rows of OUT/sweep.csv that this run does not measure again")
    args = parser.parse_args()
    aof = os.path.join(args.build, "aof")
    os.makedirs(args.out, exist_ok=True)
    if args.replot:
        write_outputs(read_results(args.out), args.out)
        return
    with open(os.path.join(args.out, "machine.txt"), "w") as out:
        out.write(machine_description(aof) + "\n")
    rows = []
    roughness = {}
    work = tempfile.mkdtemp(prefix="aof-sweep-")
    warm_cache = os.path.join(work, "pocl-warm")
    bake(aof, "builtin:box", "opencl", ["--preset", "draft"], os.path.join(work, "prime.aof"), warm_cache)
    try:
        for mesh_name in args.meshes.split(","):
            mesh = os.path.join(MESH_DIR, mesh_name)
            for setting, sampler, options in SETTINGS:
                if args.quick and setting not in QUICK:
                    continue
                if args.only and setting not in args.only.split(";"):
                    continue
                field = os.path.join(work, "field.aof")
                cold_cache = tempfile.mkdtemp(dir=work)  # empty: the kernels compile in this run
                _, cold_wall = bake(aof, mesh, sampler, options, field, cold_cache)
                shutil.rmtree(cold_cache)
                walls, reports = [], []
                for _ in range(args.runs):
                    report, wall = bake(aof, mesh, sampler, options, field, warm_cache)
                    walls.append(wall)
                    reports.append(report)
                errors = evaluate(aof, mesh, field)
                report = reports[-1]
                row = {
                    "mesh": mesh_name,
                    "setting": setting,
                    "sampler": sampler,
                    "face_size": report["settings"]["faceSize"],
                    "supersampling": report["settings"]["supersampling"],
                    "radial_samples": report["settings"]["radialSamples"],
                    "depth_cube": report["settings"]["depthCube"],
                    "simplify": report["settings"]["simplify"],
                    "simplifier": report["settings"]["simplifier"],
                    "fp16": int(report["settings"]["fp16"]),
                    "mesh_triangles": report["meshTriangles"],
                    "baked_triangles": report["bakedTriangles"],
                    "sample_points": report["samplePoints"],
                    "cold_s": round(cold_wall, 3),
                    "warm_s": round(statistics.median(walls), 3),
                    "warm_min_s": round(min(walls), 3),
                    "warm_max_s": round(max(walls), 3),
                    "bake_s": round(statistics.median(r["seconds"] for r in reports), 3),
                    "simplify_s": round(statistics.median(r["simplifySeconds"] for r in reports), 3),
                    "coverage_s": round(statistics.median(r["coverageSeconds"] for r in reports), 3),
                    "fit_s": round(statistics.median(r["fitSeconds"] for r in reports), 3),
                    "peak_mib": round(max(r["peakMemoryBytes"] for r in reports) / 2**20, 1),
                    "field_kb": round(report["fileBytes"] / 1000, 1),
                    "shell_mae": round(errors["shell"]["mae"], 5),
                    "shell_p95": round(errors["shell"]["p95"], 5),
                    "shell_mean_ao": round(errors["shell"]["meanReferenceAo"], 4),
                    "ground_mae": round(errors["ground"]["mae"], 5),
                    "ground_p95": round(errors["ground"]["p95"], 5),
                    "ground_mean_ao": round(errors["ground"]["meanReferenceAo"], 4),
                }
                row["error"] = round((row["shell_mae"] + row["ground_mae"]) / 2, 5)
                # Depth-cube texels (rays, for the ray casters) per second of coverage.
                texels = row["sample_points"] * 6 * row["depth_cube"] ** 2
                row["coverage_mtexels_per_s"] = round(texels / max(row["coverage_s"], 1e-6) / 1e6, 1)
                if setting not in roughness:
                    roughness[setting] = roughness_probe(aof, sampler, options, work, warm_cache)
                row["sphere_roughness"] = round(roughness[setting], 4)
                rows.append(row)
                print("%-20s %-32s warm %7.3f s (cold %7.3f s)  error %.4f  p95 %.4f/%.4f  %6.1f KB  roughness %.3f" %
                      (mesh_name, setting, row["warm_s"], row["cold_s"], row["error"], row["shell_p95"],
                       row["ground_p95"], row["field_kb"], row["sphere_roughness"]), flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if args.update and os.path.exists(os.path.join(args.out, "sweep.csv")):
        measured = {(r["mesh"], r["setting"]) for r in rows}
        kept = [r for r in read_results(args.out) if (r["mesh"], r["setting"]) not in measured]
        order = {name: i for i, (name, _, _) in enumerate(SETTINGS)}
        mesh_order = {m: i for i, m in enumerate(dict.fromkeys([r["mesh"] for r in kept] + [r["mesh"] for r in rows]))}
        rows = sorted(kept + rows, key=lambda r: (mesh_order[r["mesh"]], order.get(r["setting"], 999)))
    write_outputs(rows, args.out)


def read_results(out_dir):
    """OUT/sweep.csv's rows, numbers as numbers (bench/report.py reads them this way too)."""
    def number(text):
        for kind in (int, float):
            try:
                return kind(text)
            except ValueError:
                pass
        return text
    with open(os.path.join(out_dir, "sweep.csv")) as f:
        return [{key: number(value) for key, value in row.items()} for row in csv.DictReader(f)]


def write_outputs(rows, out_dir):
    for row in rows:
        row.pop("pareto", None)
    fronts = {id(r) for mesh in {r["mesh"] for r in rows} for r in pareto_front([x for x in rows if x["mesh"] == mesh])}
    for row in rows:
        row["pareto"] = int(id(row) in fronts)
    with open(os.path.join(out_dir, "sweep.csv"), "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    plot(rows, os.path.join(out_dir, "pareto.png"))
    print("wrote %s/sweep.csv and pareto.png" % out_dir)


if __name__ == "__main__":
    main()
