#!/usr/bin/env bash
# README command 2: install what is missing, build, run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps.sh
bash .ci/build.sh
ctest --test-dir build --output-on-failure -j"${HOPTUNE_JOBS:-$(nproc)}"
