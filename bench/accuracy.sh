#!/usr/bin/env bash
# Accuracy at default settings for every mesh in ../shared/meshes/: bakes each field, then
# `aof eval` on generated receiver sets, printing a markdown table of docs/ACCURACY.md.
# Usage: bench/accuracy.sh [BUILD_DIR] [FIELD_DIR]
# Environment: AOF_SETS (default "ground shell"), AOF_COUNT (2000), AOF_RAYS (256),
# AOF_MESHES (the folder), AOF_BAKE_FLAGS (extra `aof bake` flags, e.g. "--preset high").
# The table of issue 13: AOF_SETS="contact outer" AOF_COUNT=1000 AOF_RAYS=4096.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
fields=${2:-$(mktemp -d)}
meshes=${AOF_MESHES:-../shared/meshes}
sets=${AOF_SETS:-ground shell}
count=${AOF_COUNT:-2000}
rays=${AOF_RAYS:-256}
mkdir -p "$fields"
echo "| mesh | points | near / all | mean AO (near) | (1) cap model MAE | (1) bias | (1) p95 | (2) field MAE | (2) bias | (2) p95 | (2) max | (3) bake adds (MAE) | field / cap model | ground-truth noise |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for mesh in "$meshes"/*.obj; do
  name=$(basename "$mesh" .obj)
  # shellcheck disable=SC2086
  [ -f "$fields/$name.aof" ] || "$build/aof" -q bake "$mesh" ${AOF_BAKE_FLAGS:-} -o "$fields/$name.aof"
  for set in $sets; do
    "$build/aof" eval "$mesh" "$fields/$name.aof" --set "$set" --count "$count" --rays "$rays" --json |
      python3 -c '
import json, sys
r = json.load(sys.stdin)
m, f = r["capModel"]["near"], r["field"]["near"]
print("| %s | %s | %d / %d | %.3f | %.4f | %+.4f | %.4f | %.4f | %+.4f | %.4f | %.3f | %+.4f | %.2f | %.4f |" % (
    sys.argv[1], sys.argv[2], m["points"], r["capModel"]["all"]["points"], m["meanReferenceAo"], m["mae"], m["bias"], m["p95"],
    f["mae"], f["bias"], f["p95"], f["max"], f["mae"] - m["mae"], r["fieldToCapModelMaeNear"], r["groundTruthNoiseNear"]))' "$name" "$set"
  done
done
