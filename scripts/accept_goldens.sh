#!/usr/bin/env bash
# Makes the current renders the golden images (tests/data/golden_*.png, with the GL renderer
# recorded beside them) and the current encoder the golden field files. Review the diff.
set -euo pipefail
cd "$(dirname "$0")/.."
export GALLIUM_DRIVER=llvmpipe AOF_UPDATE_GOLDEN=1
./build/tests/aof_tests --gtest_filter='GoldenImage.*:FieldFormat.GoldenFilesPinnedByteForByte'
git status --short tests/data
