#!/usr/bin/env bash
# docs/BATCH.md's measurements on scenes/batch.json (ten objects: four instances of spot, two
# of the bunny, a teapot, and three meshes far from every receiver): baking every object on
# its own at the default preset against `aof bake SCENE` with an empty cache, then again
# with the cache filled; and the scene's error against ray-traced ground truth.
# Usage: bench/batch_scene.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
scene=scenes/batch.json
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/aof" bake builtin:box --preset draft -o "$out/prime.aof" -q  # kernels compiled once, before timing
now() { date +%s.%N; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
start=$(now)
python3 -c 'import json,sys; [print(o["mesh"]) for o in json.load(open(sys.argv[1]))["objects"]]' "$scene" |
  while read -r mesh; do
    path=$mesh
    case "$mesh" in builtin:*) ;; *) path="$(dirname "$scene")/$mesh" ;; esac
    "$build/aof" bake "$path" -o "$out/each.aof" -q
  done
echo "every object on its own (default preset): $(echo "$(now) - $start" | bc -l | cut -c1-6) s"
start=$(now)
"$build/aof" bake "$scene" --cache "$out/cache" --json > "$out/first.json"
echo "aof bake SCENE, empty cache: $(echo "$(now) - $start" | bc -l | cut -c1-6) s"
python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print("  fields baked %d, cached %d, objects skipped %d" % (r["baked"], r["cached"], len(r["skipped"]))); [print("  %s: %d instances, %s" % (f["mesh"], len(f["objects"]), f["status"])) for f in r["fields"]]; [print("  skipped %s: %s" % (s["name"], s["reason"])) for s in r["skipped"]]' "$out/first.json"
start=$(now)
"$build/aof" bake "$scene" --cache "$out/cache" --json > "$out/second.json"
echo "aof bake SCENE again: $(echo "$(now) - $start" | bc -l | cut -c1-6) s"
python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print("  fields baked %d, cached %d" % (r["baked"], r["cached"]))' "$out/second.json"
"$build/aof" eval --scene "$scene" --size 320x180 --rays 256
