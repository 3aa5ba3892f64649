#!/usr/bin/env bash
# kernel_bench's Coverage/SEGMENTS/24 (4096 sample points around a torus of SEGMENTS^2
# triangles) for two builds run alternately, so that both see the same machine load: per
# round, each binary's median over REPS repetitions (time and cycles per pair). The other
# build is an earlier commit's kernel_bench, e.g. built in a worktree:
#   git worktree add /tmp/old COMMIT && cmake -S /tmp/old -B /tmp/old/build -G Ninja \
#     -DCMAKE_BUILD_TYPE=Release -DAOF_BUILD_TESTS=OFF && cmake --build /tmp/old/build --target kernel_bench
# Usage: bench/kernel_ab.sh OTHER_KERNEL_BENCH [SEGMENTS]   (ROUNDS=3, REPS=5)
set -euo pipefail
cd "$(dirname "$0")/.."
other=$1
segments=${2:-32}
for round in $(seq "${ROUNDS:-3}"); do
  for binary in "$other" build/bench/kernel_bench; do
    "$binary" --benchmark_filter="^Coverage/$segments/24/" --benchmark_repetitions="${REPS:-5}" \
      --benchmark_report_aggregates_only=true 2>/dev/null |
      awk -v round="$round" -v binary="$binary" '/_median/ {print "round " round ": " binary ": " $2 " " $3 ", " $7}'
  done
done
