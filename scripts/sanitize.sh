#!/usr/bin/env bash
# Builds the project with AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/
# and runs the whole test suite there. Leak detection is off: the OpenCL (PoCL, LLVM) and
# OpenGL (Mesa) drivers keep allocations for the life of the process.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAOF_SANITIZE=ON -DAOF_BUILD_BENCH=OFF
cmake --build build-asan --parallel "$(nproc)"
# use_sigaltstack=0: LLVM (inside PoCL, compiling kernels) can install its own alternate signal
# stack on a thread, and ASan's thread exit then unmaps that stack as if it were its own, which
# fails: "CHECK failed: sanitizer_posix.cpp:61 unable to unmap" in every test that compiles
# kernels, seen on a 2-core AMD EPYC with Linux 6.18 and not on the Intel machines before
# (google/sanitizers issue 1152; the compiler-rt fix, llvm-project PR 179000, is newer than
# Debian 12's GCC). ASan's own alternate stack only serves stack-overflow reports.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:use_sigaltstack=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)"
