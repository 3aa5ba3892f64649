#!/usr/bin/env bash
# Accuracy at default settings for every mesh in ../shared/meshes/: bakes each field, then
# `aof eval` on the ground and shell point sets (2000 receivers, 256 rays), printing the
# markdown table of docs/ACCURACY.md. Usage: bench/accuracy.sh [BUILD_DIR] [FIELD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
fields=${2:-$(mktemp -d)}
meshes=${AOF_MESHES:-../shared/meshes}
mkdir -p "$fields"
echo "| mesh | points | near / all | mean AO (near) | (1) cap model MAE | (1) p95 | (1) max | (2) field MAE | (2) RMSE | (2) p95 | (2) max | (3) bake adds (MAE) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for mesh in "$meshes"/*.obj; do
  name=$(basename "$mesh" .obj)
  [ -f "$fields/$name.aof" ] || "$build/aof" -q bake "$mesh" -o "$fields/$name.aof"
  for set in ground shell; do
    "$build/aof" eval "$mesh" "$fields/$name.aof" --set "$set" --count 2000 --rays 256 --json |
      python3 -c '
import json, sys
r = json.load(sys.stdin)
m, f = r["capModel"]["near"], r["field"]["near"]
print("| %s | %s | %d / %d | %.3f | %.4f | %.4f | %.3f | %.4f | %.4f | %.4f | %.3f | %+.4f |" % (
    sys.argv[1], sys.argv[2], m["points"], r["capModel"]["all"]["points"], m["meanReferenceAo"], m["mae"], m["p95"], m["max"],
    f["mae"], f["rmse"], f["p95"], f["max"], f["mae"] - m["mae"]))' "$name" "$set"
  done
done
