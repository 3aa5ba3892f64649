#!/usr/bin/env bash
# Sets up, builds and runs the main job on its embedded default: bakes the built-in demo
# occluders into aof-demo/ and prints what their fields predict.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/aof demo -o aof-demo
