#!/usr/bin/env bash
# Configures and builds hoptune in Release into ./build, against the Release
# build of Simbody that .ci/simbody.sh caches outside the checkout (built once
# per machine, about 6 min on 2 cores; reused afterwards). NDEBUG follows that
# library (cmake/HoptuneFlags.cmake). Incremental and idempotent.
#
# ccache, when installed, caches compiled objects in the same machine-level
# cache, so a rebuild of an unchanged tree in a fresh clone compiles nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${HOPTUNE_JOBS:-$(nproc)}"
PREFIX=$(bash .ci/simbody.sh | tail -n 1)
CACHE=$(dirname "$PREFIX")
ARGS=(-DCMAKE_BUILD_TYPE=Release
      -DSimbody_DIR="$PREFIX/lib/cmake/simbody"
      -DHOPTUNE_REQUIRE_RELEASE_SIMBODY=ON)
if command -v ccache >/dev/null 2>&1 && [ "${HOPTUNE_CCACHE:-1}" != 0 ]; then
  mkdir -p "$CACHE/ccache"
  # A launcher list: the cache folder travels with every compile command, so
  # a later `cmake --build build` by hand uses the same cache.
  ARGS+=("-DCMAKE_CXX_COMPILER_LAUNCHER=/usr/bin/env;CCACHE_DIR=$CACHE/ccache;CCACHE_BASEDIR=$PWD;CCACHE_NOHASHDIR=1;CCACHE_MAXSIZE=5G;ccache")
else
  ARGS+=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
fi
cmake -S . -B build "${ARGS[@]}" | grep -E '^-- hoptune:' || true
cmake --build build -j"$JOBS"
