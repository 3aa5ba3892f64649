#!/usr/bin/env bash
# Makes the current renders the golden images (tests/data/golden_*.png, with the GL renderer
# recorded beside them) and the current encoder the golden field files, through
# aof_accept_goldens (tests/accept_goldens.cpp); the tests themselves never write them.
# Review the diff.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build --target aof_accept_goldens >/dev/null
GALLIUM_DRIVER=llvmpipe POCL_CACHE_DIR=build/pocl-cache AOF_KERNEL_CACHE_DIR=build/kernel-cache AOF_DEVICE=cpu \
  ./build/tests/aof_accept_goldens
git status --short tests/data
