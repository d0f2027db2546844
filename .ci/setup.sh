#!/usr/bin/env bash
# README command 1: install what is missing, build in Release, run the main
# job on its default input. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps.sh
bash .ci/build.sh
echo "setup: running the main job (hoptune simulate, default drop, 5 s) into out/simulate"
./build/apps/hoptune simulate --out out/simulate --plot
