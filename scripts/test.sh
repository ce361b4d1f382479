#!/usr/bin/env bash
# scripts/test.sh: set up, then run the whole test suite twice: the Release build and
# an AddressSanitizer + UndefinedBehaviorSanitizer build (build-asan/). Both must pass.
# Each phase prints its wall time (docs/build.md: what CI spends where).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
phase() { echo "== $1 ($((SECONDS - start)) s since the start)"; }
scripts/setup.sh -DRAILQUAKE_WERROR=ON
jobs=$(nproc 2>/dev/null || echo 2)

phase "tests (Release)"
ctest --test-dir build --output-on-failure -j"$jobs"

phase "build (ASan + UBSan)"
# Debug keeps Eigen's own bounds checks on; -O1 -g1 is the usual sanitizer setting
# (fast enough to compile and run, with line numbers in the reports). clang++ unless CXX
# names another (setup.sh installs it with its sanitizer runtime, libclang-rt-dev): its
# -fsanitize=undefined also checks float-to-integer overflow, and it builds this folder in
# about 85% of g++'s CPU time (docs/build.md)
if [ -z "${CXX:-}" ] && command -v clang++ > /dev/null && command -v clang > /dev/null; then
  export CXX=clang++ CC=clang
fi
generator=()
if [ ! -f build-asan/CMakeCache.txt ] && command -v ninja > /dev/null; then generator=(-G Ninja); fi
cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
      -DRAILQUAKE_SANITIZE=ON -DRAILQUAKE_WERROR=ON > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
cmake --build build-asan -j"$jobs" >> build-asan.log 2>&1 || { tail -50 build-asan.log; exit 1; }
phase "tests (ASan + UBSan)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
phase "done"
