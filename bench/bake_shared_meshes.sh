#!/usr/bin/env bash
# Bakes every mesh in ../shared/meshes/ at default settings and prints one line per mesh
# (device, texels, sample points, time, file size, peak memory), plus wall time and peak
# RSS from /usr/bin/time. Usage: bench/bake_shared_meshes.sh [BUILD_DIR] [extra bake args]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
meshes=${AOF_MESHES:-../shared/meshes}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
for mesh in "$meshes"/*.obj; do
  name=$(basename "$mesh" .obj)
  /usr/bin/time -f "  wall %e s, peak RSS %M KB" "$build/aof" bake "$mesh" -o "$out/$name.aof" "$@" 2>&1
done
