#!/usr/bin/env bash
# Installs every build and run-time dependency from Debian 12's archive (idempotent).
# Run as root on a fresh machine; nothing is downloaded at build time.
set -euo pipefail

# --bench adds what bench/ needs beyond the build (matplotlib for sweep.py's plot, scipy for
# radial_forms.py's fits); --test what
# the suite needs beyond it (a real single-node Slurm for the job-array test: slurm-wlm, munge).
packages=(
  build-essential cmake pkg-config ninja-build git
  pocl-opencl-icd ocl-icd-opencl-dev opencl-c-headers opencl-clhpp-headers clinfo
  libglm-dev libopenmesh-dev libqhull-dev libxxhash-dev
  libembree-dev libmeshoptimizer-dev libtinygltf-dev libdraco-dev libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libgl1 libglx0 libpng-dev glslang-tools
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  clang-15 time python3
)
for option in "$@"; do
  case "$option" in
    --bench) packages+=(python3-matplotlib python3-scipy) ;;
    --test) packages+=(slurm-wlm munge) ;;
    *) echo "setup: unknown option '$option' (--bench, --test)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
