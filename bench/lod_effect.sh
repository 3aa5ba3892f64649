#!/usr/bin/env bash
# Levels of detail by distance (--lod, docs/BAKE.md): each mesh baked with and without them at
# the default preset, the levels made (triangles, deviation, from which hull distance, sample
# points served), the coverage time (median of 3), and the field's error against 1024-ray
# ground truth (aof eval, 1000 receivers per set, near: true A >= 0.02) on the shell and the
# ground sets. Writes a Markdown table on stdout.
# Usage: bench/lod_effect.sh [BUILD_DIR]   (AOF_MESHES: space-separated mesh names)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
meshes=${AOF_MESHES:-stanford-bunny spot teapot suzanne fandisk homer}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| mesh | lod | levels: triangles (from hull distance) | coverage s (median of 3) | field MAE near, shell (mean A) | field MAE near, ground (mean A) |"
echo "|---|---|---|---:|---:|---:|"
for name in $meshes; do
  mesh=../shared/meshes/$name.obj
  for lod in off on; do
    times=()
    for run in 1 2 3; do
      "$build/aof" bake "$mesh" -o "$out/f.aof" --lod $lod --json > "$out/bake.json" 2>/dev/null
      times+=("$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["coverageSeconds"])' "$out/bake.json")")
    done
    median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p | xargs printf "%.3f")
    levels=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
print(", ".join("%d (%.2g)" % (l["triangles"], l["minDistance"]) for l in d["distanceLevels"]))' "$out/bake.json")
    for set in shell ground; do
      "$build/aof" eval "$mesh" "$out/f.aof" --set $set --count 1000 --rays 1024 --json > "$out/$set.json"
    done
    errors=$(python3 -c '
import json, sys
cells = []
for name in sys.argv[1:]:
    near = json.load(open(name))["field"]["near"]
    cells.append("%.4f (%.3f)" % (near["mae"], near["meanReferenceAo"]))
print(" | ".join(cells))' "$out/shell.json" "$out/ground.json")
    echo "| $name | $lod | $levels | $median | $errors |"
  done
done
