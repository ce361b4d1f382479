#!/usr/bin/env bash
# scripts/setup.sh: install the Debian packages railquake needs (only those missing)
# and build it (Release) in build/. Idempotent: a second run installs nothing and
# rebuilds only what changed. Usage: scripts/setup.sh [--target T ...] [extra cmake -D options]
# (--target: build only T and what it needs, e.g. railquake alone without the tests, which is
# what scripts/run.sh does; default: everything)
set -euo pipefail
cd "$(dirname "$0")/.."

targets=()
cmake_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --target) [ $# -ge 2 ] || { echo "setup: --target needs a name" >&2; exit 2; }
              targets+=(--target "$2"); shift 2 ;;
    *) cmake_args+=("$1"); shift ;;
  esac
done

# clang: the compiler (below); libclang-rt-dev: its sanitizer runtimes (scripts/test.sh);
# libomp-dev: clang's OpenMP, which SUNDIALS' CMake package asks for (find_dependency(OpenMP))
packages=(build-essential cmake ninja-build pkg-config clang libclang-rt-dev libomp-dev libsundials-dev libeigen3-dev libnlopt-cxx-dev
          nlohmann-json3-dev libgtest-dev libcli11-dev libspectra-dev python3 python3-matplotlib
          libopenmpi-dev openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo > /dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo_cmd=(sudo)
  fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
# the compiler: clang++ unless CXX names another (it builds the tree in about half of
# g++'s CPU time, docs/build.md; g++ builds it too: CXX=g++ CC=gcc scripts/setup.sh in a new
# build folder). an existing build folder keeps the compiler it was made with
if [ -z "${CXX:-}" ] && command -v clang++ > /dev/null && command -v clang > /dev/null; then
  export CXX=clang++ CC=clang
fi
# Ninja for a new build folder (it keeps both cores busy to the end); an existing folder keeps
# the generator it was made with
generator=()
if [ ! -f build/CMakeCache.txt ] && command -v ninja > /dev/null; then generator=(-G Ninja); fi
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$jobs" "${targets[@]}" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "setup: built build/railquake"
