#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + coverage) into build-fuzz/ and runs each
# for SECONDS (default 60) on its corpus in fuzz/corpus/<target>/, where libFuzzer adds the
# new inputs it finds interesting. Crashes are written to build-fuzz/crashes/.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: field self scene gltf points mesh)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
seconds=${1:-60}
shift || true
targets=("${@:-field self scene gltf points mesh}")
CC=clang-15 CXX=clang++-15 cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAOF_FUZZ=ON \
  -DAOF_BUILD_TESTS=OFF -DAOF_BUILD_BENCH=OFF
declare -A binary=([field]=fuzz_field_reader [self]=fuzz_self_reader [scene]=fuzz_scene_parser [gltf]=fuzz_gltf_scene [points]=fuzz_points_csv [mesh]=fuzz_mesh_loader)
for target in ${targets[*]}; do cmake --build build-fuzz --target "${binary[$target]}"; done
mkdir -p build-fuzz/crashes
export ASAN_OPTIONS=detect_leaks=0
for target in ${targets[*]}; do
  echo "== $target: ${seconds} s"
  "build-fuzz/${binary[$target]}" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="build-fuzz/crashes/$target-" "fuzz/corpus/$target" 2>&1 | grep -E "ERROR|SUMMARY|what\(\)|Test unit|^Done" || true
done
