#!/usr/bin/env bash
# Every measurement docs/BENCHMARKS.md quotes for the coverage kernel (issue 12), in one run on
# one machine, written to docs/benchmarks/: the kernel against the Embree peer on the bake's own
# sample points (coverage_bench), the bake's wall time and phases (bake_wall.sh, against an
# earlier build's `aof` when OTHER_AOF names one), the microbenchmarks (kernel_bench) and the
# levels of detail's effect on error (lod_effect.sh). About 15 minutes on 2 cores.
# Usage: bench/measure_issue12.sh [OTHER_AOF]
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/benchmarks
meshes="../shared/meshes/stanford-bunny.obj ../shared/meshes/spot.obj ../shared/meshes/fandisk.obj ../shared/meshes/homer.obj"
build/bench/coverage_bench --reps 11 $meshes > $out/coverage_bench.txt
if [ $# -ge 1 ]; then
  EXTRA="" bench/bake_wall.sh ../shared/meshes/stanford-bunny.obj build/aof "$1" > $out/bake_wall.txt
else
  bench/bake_wall.sh ../shared/meshes/stanford-bunny.obj > $out/bake_wall.txt
fi
build/bench/kernel_bench > $out/kernel_bench.txt 2>&1
bench/lod_effect.sh > $out/lod_effect.md
