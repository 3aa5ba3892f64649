#!/usr/bin/env bash
# Bakes every mesh in ../shared/meshes/ with each preset (draft, default, high) and prints a
# markdown table: triangles, process wall time (median of RUNS warm runs, kernel cache
# primed), peak RSS, field size. Usage: bench/bake_shared_meshes.sh [BUILD_DIR] [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-3}
meshes=${AOF_MESHES:-../shared/meshes}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/aof" bake builtin:box --preset draft -o "$out/prime.aof" -q  # the kernels compile here, once
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $("$build/aof" devices | grep '^default:' | sed 's/^default: //')"
echo
echo "| mesh | triangles | draft s | default s | high s | peak RSS (default) | field KB draft / default / high |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for mesh in "$meshes"/*.obj; do
  name=$(basename "$mesh")
  row="| $name |"
  triangles=""
  sizes=""
  for preset in draft default high; do
    walls=()
    for ((k = 0; k < runs; ++k)); do
      start=$(date +%s.%N)
      /usr/bin/time -f "%M" -o "$out/rss" "$build/aof" bake "$mesh" --preset $preset --no-self -o "$out/f.aof" --json -q > "$out/report.json"
      walls+=("$(echo "$(date +%s.%N) - $start" | bc -l)")
    done
    median=$(printf '%s\n' "${walls[@]}" | sort -g | sed -n "$(( (runs + 1) / 2 ))p")
    [ -z "$triangles" ] && triangles=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["meshTriangles"])' "$out/report.json") && row="$row $triangles |"
    row="$row $(printf '%.3f' "$median") |"
    [ "$preset" = default ] && rss="$(( $(cat "$out/rss") / 1024 )) MiB"
    sizes="$sizes${sizes:+ / }$(python3 -c 'import json,sys; print("%.1f" % (json.load(open(sys.argv[1]))["fileBytes"] / 1000))' "$out/report.json")"
  done
  echo "$row $rss | $sizes |"
done
