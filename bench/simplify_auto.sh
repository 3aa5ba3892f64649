#!/usr/bin/env bash
# `--simplify auto` (to what the depth cube resolves; meshoptimizer and OpenMesh) against the
# default's fixed 1000 triangles and no simplification, on shared meshes at the default preset otherwise: baked
# triangles, the decimater's deviation, bake time (median of 3 warm runs), what simplification
# alone did to A near the occluder (ray traced, --simplification-error) and the field's error
# against ground truth (aof eval, shell and ground receivers, near: true A >= 0.02).
# Usage: bench/simplify_auto.sh [BUILD_DIR]   (AOF_MESHES: space-separated mesh names)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
meshes=${AOF_MESHES:-stanford-bunny spot fandisk teapot rocker-arm homer}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| mesh | simplify | triangles baked | deviation (bounding radii) | bake s | A change by simplification, MAE near | field MAE near, shell (mean A) | field MAE near, ground (mean A) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|"
for name in $meshes; do
  mesh=../shared/meshes/$name.obj
  for config in 0 1000 auto auto-openmesh; do
    target=${config%-openmesh}
    simplifier=meshoptimizer
    [ "$config" = auto-openmesh ] && simplifier=openmesh
    times=()
    for run in 1 2 3; do
      "$build/aof" bake "$mesh" -o "$out/f.aof" --simplify "$target" --simplifier "$simplifier" --json > "$out/bake.json" 2>/dev/null
      times+=("$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["seconds"])' "$out/bake.json")")
    done
    median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
    "$build/aof" bake "$mesh" -o "$out/f.aof" --simplify "$target" --simplifier "$simplifier" --simplification-error --json > "$out/bake.json" 2>/dev/null
    for set in shell ground; do
      "$build/aof" eval "$mesh" "$out/f.aof" --set $set --count 2000 --rays 256 --json > "$out/$set.json"
    done
    python3 - "$name" "$config" "$median" "$out" <<'PY'
import json, sys
name, target, median, out = sys.argv[1:]
bake = json.load(open(out + "/bake.json"))
label = {"0": "none", "1000": "1000 triangles", "auto": "auto (meshoptimizer)", "auto-openmesh": "auto (OpenMesh)"}[target]
effect = bake["simplificationError"]
change = "%.4f" % effect["mae"] if effect["points"] else "-"
cells = []
for s in ("shell", "ground"):
    near = json.load(open("%s/%s.json" % (out, s)))["field"]["near"]
    cells.append("%.4f (%.3f)" % (near["mae"], near["meanReferenceAo"]))
print("| %s | %s | %d | %.4f | %.2f | %s | %s | %s |" % (name, label, bake["bakedTriangles"], bake["simplifyDeviation"],
      float(median), change, cells[0], cells[1]))
PY
  done
done
