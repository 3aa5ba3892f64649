#!/usr/bin/env bash
# Many instances of one mesh in one render (issue 15 item 8): a 32 x 32 grid of one torus on a
# ground, draft fields; prints the render's wall time and peak memory.
#   bench/instances.sh [AOF] [COUNT]   (default build/aof, 1024)
set -euo pipefail
cd "$(dirname "$0")/.."
aof=${1:-build/aof}
count=${2:-1024}
out=$(mktemp -d "${TMPDIR:-/tmp}/aof-instances.XXXXXX")
trap 'rm -rf "$out"' EXIT
python3 - "$count" > "$out/many.json" <<'PY'
import json, math, sys
count = int(sys.argv[1])
side = math.ceil(math.sqrt(count))
objects = [{"mesh": "builtin:torus:major=0.3,minor=0.1",
            "translation": [(i % side) * 0.9 - side * 0.45, 0.1, (i // side) * 0.9 - side * 0.45],
            "bake": {"preset": "draft"}} for i in range(count)]
print(json.dumps({"image": {"width": 320, "height": 240}, "camera": {"eye": [0, 20, 30], "target": [0, 0, 0]},
                  "ground": {"height": 0, "size": side + 10}, "objects": objects}))
PY
/usr/bin/time -f "$count instances: %e s wall, %M KB peak" "$aof" render "$out/many.json" -o "$out/many.png" -q
