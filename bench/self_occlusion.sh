#!/usr/bin/env bash
# Self-occlusion of every shared mesh (issue 18): the kernel against the Embree packet peer and
# ray-traced ground truth, and against the field bake's time (docs/ACCURACY.md, docs/BENCHMARKS.md).
#   bench/self_occlusion.sh [OUT]   (default docs/benchmarks/self_occlusion.txt; build/ built)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/benchmarks/self_occlusion.txt}
meshes=()
for mesh in ../shared/meshes/*.obj; do meshes+=("$mesh"); done
{
  date -u +%Y-%m-%dT%H:%M:%S+00:00
  lscpu | grep -E "^Model name|^CPU\(s\)" | sed 's/  */ /g'
  build/bench/self_occlusion_bench --reps 5 "${meshes[@]}"
} > "$out.tmp"
mv "$out.tmp" "$out"
grep -v "^#" "$out" | column -t -s $'\t'
