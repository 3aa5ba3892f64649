#!/usr/bin/python3
"""Markdown tables for docs/BENCHMARKS.md from the sweep's CSV (bench/sweep.py): the presets,
the issue's targets, the peers as ratios to the OpenCL bake at equal error, and every setting.

Usage: bench/report.py [RESULTS_DIR]   (default docs/benchmarks)
"""
import os
import sys

from sweep import read_results  # bench/sweep.py, beside this script

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def find(rows, mesh, setting):
    for row in rows:
        if row["mesh"] == mesh and row["setting"] == setting:
            return row
    return None


def table(header, lines):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---:" if i else "---" for i in range(len(header))) + "|"]
    out += ["| " + " | ".join(str(x) for x in line) + " |" for line in lines]
    return "\n".join(out)


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "docs", "benchmarks")
    rows = read_results(results)
    meshes = list(dict.fromkeys(r["mesh"] for r in rows))
    with open(os.path.join(results, "machine.txt")) as f:
        print("Machine: " + f.readline().strip() + "\n")

    print("### Presets\n")
    lines = []
    for mesh in meshes:
        for preset in ("draft", "default", "high"):
            r = find(rows, mesh, "preset " + preset)
            if r:
                lines.append([mesh, preset, "%.3f" % r["warm_s"], "%.2f" % r["cold_s"], "%.0f" % r["peak_mib"],
                              "%.1f" % r["field_kb"], "%.4f / %.4f" % (r["shell_mae"], r["shell_p95"]),
                              "%.4f / %.4f" % (r["ground_mae"], r["ground_p95"]),
                              "%.3f / %.3f" % (r["shell_mean_ao"], r["ground_mean_ao"]), "%.3f" % r["sphere_roughness"]])
    print(table(["mesh", "preset", "warm s (median)", "cold s", "peak MiB", "field KB", "shell MAE / p95",
                 "ground MAE / p95", "mean AO shell / ground", "roughness"], lines))

    print("\n### Targets\n")
    bunny = "stanford-bunny.obj"
    default, embree = find(rows, bunny, "preset default"), find(rows, bunny, "embree full mesh")
    lines = []
    if default:
        # Issue 13: the default may spend time on accuracy, but be no slower than the 1.0-1.4 s of
        # its day; against that build itself, alternated on one machine: OWN_DEFAULTS=1
        # bench/bake_wall.sh (docs/benchmarks/bake_wall_default.txt). Issue 12's 0.35 s holds at
        # issue 12's settings, given explicitly: bench/bake_wall.sh (docs/benchmarks/bake_wall.txt).
        lines.append(["default preset, stanford-bunny.obj, process wall, warm",
                      "<= 1.4 s (issue 13: no slower than the 1.0-1.4 s of its day)", "%.3f s" % default["warm_s"],
                      "met" if default["warm_s"] <= 1.4 else "not met"])
    if default and embree:
        ratio = embree["coverage_s"] / default["coverage_s"]
        lines.append(["coverage: Embree peer on the full mesh / OpenCL, bunny, default settings", ">= 3x",
                      "%.2fx (%.3f s against %.3f s; error %.4f vs %.4f)" %
                      (ratio, embree["coverage_s"], default["coverage_s"], embree["error"], default["error"]),
                      "met" if ratio >= 3 else "not met"])
        ratio = embree["warm_s"] / default["warm_s"]
        lines.append(["whole bake: Embree peer on the full mesh / OpenCL, bunny", "(the bake's other phases are the same)",
                      "%.2fx (%.3f s against %.3f s)" % (ratio, embree["warm_s"], default["warm_s"]), ""])
    drafts = [find(rows, m, "preset draft") for m in meshes]
    worst = max((r for r in drafts if r), key=lambda r: r["warm_s"])
    lines.append(["draft preset, slowest mesh, warm", "< 1 s", "%.3f s (%s)" % (worst["warm_s"], worst["mesh"]),
                  "met" if worst["warm_s"] < 1 else "not met"])
    sizes = [find(rows, m, "preset default")["field_kb"] for m in meshes if find(rows, m, "preset default")]
    lines.append(["field size at default", "<= 100 KB", "%.1f KB" % max(sizes), "met" if max(sizes) <= 100 else "not met"])
    print(table(["target", "wanted", "measured", ""], lines))

    print("\n### Peers, as ratios to the OpenCL bake\n")
    lines = []
    for mesh in meshes:
        base = find(rows, mesh, "preset default")
        for setting in ("embree default", "embree full mesh", "reference default"):
            peer = find(rows, mesh, setting)
            if base and peer:
                lines.append([mesh, setting, "%.3f" % peer["warm_s"], "%.3f" % peer["coverage_s"],
                              "%.1f" % peer.get("coverage_mtexels_per_s", 0), "%.4f" % peer["error"],
                              "%.3f" % base["warm_s"], "%.3f" % base["coverage_s"], "%.4f" % base["error"],
                              "%.2fx" % (peer["warm_s"] / base["warm_s"]), "%.2fx" % (peer["coverage_s"] / base["coverage_s"])])
    print(table(["mesh", "peer (default settings)", "peer s", "peer coverage s", "peer Mrays/s", "peer error", "OpenCL s",
                 "OpenCL coverage s", "OpenCL error", "bake time ratio", "coverage ratio"], lines))

    print("\n### Equal error: each Embree setting against the fastest OpenCL setting at no more error (and no rougher)\n")
    lines = []
    for mesh in meshes:
        mine = [r for r in rows if r["mesh"] == mesh]
        for peer in (r for r in mine if r["sampler"] == "embree"):
            limit = max(0.05, peer["sphere_roughness"])  # no rougher than the peer, or than smooth
            candidates = [r for r in mine if r["sampler"] == "opencl" and r["error"] <= peer["error"] and
                          r["sphere_roughness"] <= limit]
            if candidates:
                best = min(candidates, key=lambda r: r["warm_s"])
                lines.append([mesh, peer["setting"], "%.3f" % peer["warm_s"], "%.4f" % peer["error"], best["setting"],
                              "%.3f" % best["warm_s"], "%.4f" % best["error"], "%.2fx" % (peer["warm_s"] / best["warm_s"])])
            else:
                lines.append([mesh, peer["setting"], "%.3f" % peer["warm_s"], "%.4f" % peer["error"], "none", "", "", ""])
    print(table(["mesh", "Embree setting", "Embree s", "Embree error", "fastest OpenCL at <= that error", "OpenCL s",
                 "OpenCL error", "ratio"], lines))

    print("\n### Every setting (one dimension varied around the default preset)\n")
    for mesh in meshes:
        print("\n%s (%d triangles)\n" % (mesh, int(find(rows, mesh, "preset default")["mesh_triangles"])))
        lines = []
        for r in (r for r in rows if r["mesh"] == mesh):
            lines.append([r["setting"] + (" *" if r["pareto"] else ""), r["sampler"], int(r["baked_triangles"]),
                          int(r["sample_points"]), "%.3f" % r["warm_s"], "%.2f" % r["cold_s"],
                          "%.3f" % r["simplify_s"], "%.3f" % r["coverage_s"], "%.1f" % r.get("coverage_mtexels_per_s", 0),
                          "%.0f" % r["peak_mib"],
                          "%.1f" % r["field_kb"], "%.4f" % r["error"], "%.4f / %.4f" % (r["shell_p95"], r["ground_p95"]),
                          "%.3f" % r["sphere_roughness"]])
        print(table(["setting (* Pareto)", "sampler", "triangles baked", "sample points", "warm s", "cold s",
                     "simplify s", "coverage s", "Mtexels/s", "peak MiB", "field KB", "MAE near", "p95 shell / ground",
                     "roughness"], lines))


if __name__ == "__main__":
    main()
