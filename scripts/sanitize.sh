#!/usr/bin/env bash
# Builds the project with AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/
# and runs the whole test suite there. Leak detection is off: the OpenCL (PoCL, LLVM) and
# OpenGL (Mesa) drivers keep allocations for the life of the process.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAOF_SANITIZE=ON -DAOF_BUILD_BENCH=OFF
cmake --build build-asan --parallel "$(nproc)"
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)"
