#!/usr/bin/env bash
# Builds hoptune and its tests with gcc's AddressSanitizer and
# UndefinedBehaviorSanitizer into ./build-asan and runs the test suite
# without the four slow results_check shards and install.consumer
# (docs/fuzzing.md).
#
# Same Simbody as .ci/build.sh (the Release build that .ci/simbody.sh
# caches), so NDEBUG follows that library exactly as in the normal build
# (cmake/HoptuneFlags.cmake, simbody#701): this script adds no -DNDEBUG of
# its own. UB aborts the test (-fno-sanitize-recover=undefined).
#
# Usage: tools/sanitize.sh [--build-only] [TARGET...]
#   --build-only  configure and build, run no test
#   TARGET...     build only these targets (default: everything)
# Extra arguments for ctest can be passed in HOPTUNE_CTEST_ARGS (one
# argument per word, e.g. "-R robot_").
# Environment: HOPTUNE_JOBS (default nproc), HOPTUNE_CCACHE=0,
# HOPTUNE_ASAN_BUILD (build folder, default build-asan).
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_ONLY=0
if [ "${1:-}" = --build-only ]; then BUILD_ONLY=1; shift; fi
JOBS="${HOPTUNE_JOBS:-$(nproc)}"
BUILD="${HOPTUNE_ASAN_BUILD:-build-asan}"
PREFIX=$(bash .ci/simbody.sh | tail -n 1)
CACHE=$(dirname "$PREFIX")
SAN="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
ARGS=(-DCMAKE_BUILD_TYPE=RelWithDebInfo
      -DCMAKE_CXX_COMPILER=g++
      -DCMAKE_CXX_FLAGS="$SAN"
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
      -DSimbody_DIR="$PREFIX/lib/cmake/simbody"
      -DHOPTUNE_REQUIRE_RELEASE_SIMBODY=ON)
if command -v ccache >/dev/null 2>&1 && [ "${HOPTUNE_CCACHE:-1}" != 0 ]; then
  mkdir -p "$CACHE/ccache"
  ARGS+=("-DCMAKE_CXX_COMPILER_LAUNCHER=/usr/bin/env;CCACHE_DIR=$CACHE/ccache;CCACHE_BASEDIR=$PWD;CCACHE_NOHASHDIR=1;CCACHE_MAXSIZE=5G;ccache")
else
  ARGS+=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
fi
cmake -S . -B "$BUILD" "${ARGS[@]}" | grep -E '^-- hoptune:' || true
if [ "$#" -gt 0 ]; then
  cmake --build "$BUILD" -j"$JOBS" --target "$@"
else
  cmake --build "$BUILD" -j"$JOBS"
fi
[ "$BUILD_ONLY" = 1 ] && { echo "sanitize.sh: built $BUILD (no tests run)"; exit 0; }

# hard_rss_limit_mb: an input that allocates without end (fuzz/FINDINGS.md,
# finding 2) dies at 2 GB instead of taking the shared machine's memory.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:hard_rss_limit_mb=2048
export UBSAN_OPTIONS=print_stacktrace=1
read -r -a EXTRA <<<"${HOPTUNE_CTEST_ARGS:-}"
LOG="$BUILD/sanitize-ctest.log"
status=0
# install.consumer is left out: it builds a separate CMake project against
# the installed (instrumented) static libraries without the sanitizer
# runtime, which cannot link. So are the Python tests (label python): an
# instrumented extension module cannot load into the uninstrumented
# interpreter (ASan's runtime must come first). docs/fuzzing.md.
ctest --test-dir "$BUILD" -E "results_check|install.consumer" -LE python -j"$JOBS" --output-on-failure "${EXTRA[@]}" \
  >"$LOG" 2>&1 || status=$?
echo "== sanitize.sh summary (full log $LOG)"
grep -E 'tests passed|tests failed|Total Test time' "$LOG" || true
grep -E '^[[:space:]]+[0-9]+ - ' "$LOG" | head -n 40 || true
echo "sanitizer reports: $(grep -cE '^==[0-9]+==ERROR|runtime error:' "$LOG" || true)"
exit "$status"
