#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, builds examples/field_query against the
# installed package alone (find_package(aofield)), and checks its answer against `aof query`
# on the same field (issue 16 item 8).
#   tests/install_consumer_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source=$1
build=$2
scratch=$(mktemp -d "${TMPDIR:-/tmp}/aof-install.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
for f in bin/aof include/aof/field_evaluator.h include/aof_runtime.h share/aofield/glsl/field.frag \
         share/aofield/glsl/aof_runtime.h share/aofield/glsl/gbuffer_encoding.h lib/cmake/aofield/aofieldConfig.cmake share/doc/aofield/FORMAT.md; do
  [ -e "$scratch/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
cmake -S "$source/examples/field_query" -B "$scratch/example" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/example" >/dev/null
"$scratch/prefix/bin/aof" -q bake builtin:box -o "$scratch/box.aof" --face-size 4 --radial-samples 4 --depth-cube 16 --no-self
answer=$("$scratch/example/field_query" "$scratch/box.aof" 0 -0.55 0 0 1 0)
echo "$answer"
printf 'x,y,z,nx,ny,nz\n0,-0.55,0,0,1,0\n' > "$scratch/p.csv"
expected=$("$scratch/prefix/bin/aof" query "$scratch/box.aof" --points "$scratch/p.csv" | tail -1 | awk -F, '{print $7}')
python3 - "$answer" "$expected" <<'PY'
import sys
answer, expected = sys.argv[1], float(sys.argv[2])
got = float(answer.split()[1])
assert "present" in answer, answer
assert expected > 0.5, expected
assert abs(got - expected) < 1e-5, (got, expected)
print(f"the consumer's A {got:.6f} equals aof query's {expected:.6f}")
PY
