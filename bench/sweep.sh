#!/usr/bin/env bash
# The speed/accuracy sweep (docs/BENCHMARKS.md): installs matplotlib from Debian if missing,
# builds, and runs bench/sweep.py with Debian's python3. Usage: bench/sweep.sh [sweep.py options]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --bench >/dev/null
bash scripts/build.sh >/dev/null
exec /usr/bin/python3 bench/sweep.py "$@"
