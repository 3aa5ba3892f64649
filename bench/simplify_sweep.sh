#!/usr/bin/env bash
# Bake time and error against ground truth of stanford-bunny.obj simplified before baking
# (aof bake --simplify N), default settings otherwise. Usage: bench/simplify_sweep.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mesh=${AOF_MESH:-../shared/meshes/stanford-bunny.obj}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| simplify to | triangles baked | bake s | ground MAE near | shell MAE near | ground p95 | shell p95 |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for target in 0 20000 5000 2000 500; do
  line=$("$build/aof" bake "$mesh" -o "$out/f.aof" --simplify "$target" 2>&1 | tail -1)
  seconds=$(echo "$line" | sed -E 's/.* ([0-9.]+) s \(coverage.*/\1/')
  triangles=$(echo "$line" | sed -E 's/.* ([0-9]+) triangles.*/\1/')
  row="| ${target/#0/none} | $triangles | $seconds |"
  for set in ground shell; do
    "$build/aof" eval "$mesh" "$out/f.aof" --set $set --count 2000 --rays 256 --json > "$out/$set.json"
  done
  row="$row $(python3 -c 'import json,sys; g=json.load(open(sys.argv[1]))["field"]["near"]; s=json.load(open(sys.argv[2]))["field"]["near"]; print("%.4f | %.4f | %.4f | %.4f |" % (g["mae"], s["mae"], g["p95"], s["p95"]))' "$out/ground.json" "$out/shell.json")"
  echo "$row"
done
