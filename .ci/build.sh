#!/usr/bin/env bash
# Configures and builds hoptune in Release (NDEBUG stripped, see
# cmake/HoptuneFlags.cmake) into ./build. Incremental and idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${HOPTUNE_JOBS:-$(nproc)}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$JOBS"
