#!/usr/bin/env bash
# Process wall time of `aof bake MESH` at today's default settings, given explicitly (face 16,
# supersampling 1, 6 radial samples, depth cube 24, 1000 triangles, levels of detail on: issue
# 12's target, at most 0.35 s warm for the bunny on 2 cores), and each phase from --json:
# median of RUNS warm runs (after one untimed run that fills the kernel caches). With a second
# binary, the two run alternately, so that both see the same machine load (an earlier build's
# `aof`, say: it must take the same flags, so pass EXTRA= to drop what it lacks). The field
# bake alone: a binary that also bakes self-occlusion by default (issue 18) gets --no-self.
# OWN_DEFAULTS=1 gives no settings instead: each binary bakes at its own defaults (issue 13's
# bound, the default no slower than the build it was filed against, 0ef9a07).
# Usage: bench/bake_wall.sh [MESH] [AOF] [OTHER_AOF]   (RUNS=9, EXTRA="--lod on", OWN_DEFAULTS)
set -euo pipefail
cd "$(dirname "$0")/.."
mesh=${1:-../shared/meshes/stanford-bunny.obj}
binaries=("${2:-build/aof}")
[ $# -ge 3 ] && binaries+=("$3")
runs=${RUNS:-9}
extra=${EXTRA---lod on}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
flags=(--face-size 16 --supersampling 1 --radial-samples 6 --depth-cube 24 --simplify 1000 $extra)
[ -n "${OWN_DEFAULTS:-}" ] && flags=()
own=()
for aof in "${binaries[@]}"; do
  if "$aof" bake --help 2>/dev/null | grep -q -- --no-self; then own+=(--no-self); else own+=(""); fi
done
for index in "${!binaries[@]}"; do
  "${binaries[$index]}" bake "$mesh" -o "$out/warm.aof" "${flags[@]}" ${own[$index]} -q
done
for run in $(seq "$runs"); do
  for index in "${!binaries[@]}"; do
    aof=${binaries[$index]}
    start=$EPOCHREALTIME
    "$aof" bake "$mesh" -o "$out/f.aof" "${flags[@]}" ${own[$index]} --json > "$out/bake-$index-$run.json" 2>/dev/null
    echo "$start $EPOCHREALTIME" > "$out/wall-$index-$run.txt"
  done
done
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
for index in "${!binaries[@]}"; do
  python3 - "$out" "$index" "${binaries[$index]}" "$mesh" <<'PY'
import glob, json, statistics, sys
out, index, aof, mesh = sys.argv[1:5]
walls = [float(b) - float(a) for a, b in (open(f).read().split() for f in glob.glob("%s/wall-%s-*.txt" % (out, index)))]
reports = [json.load(open(f)) for f in glob.glob("%s/bake-%s-*.json" % (out, index))]
print("%s, %s: wall median %.3f s (min %.3f, max %.3f, %d runs)" %
      (aof, mesh.split("/")[-1], statistics.median(walls), min(walls), max(walls), len(walls)))
phases = {}
for r in reports:
    for key, value in r.get("phases", {"coverage": r["coverageSeconds"], "fit": r["fitSeconds"],
                                       "simplify": r["simplifySeconds"]}).items():
        phases.setdefault(key, []).append(value)
print("  phases, median s: " + ", ".join("%s %.3f" % (k, statistics.median(v)) for k, v in phases.items()))
PY
done
