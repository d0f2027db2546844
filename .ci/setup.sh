#!/usr/bin/env bash
# README command 1: install what is missing, build in Release, run the main
# job on its default input. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps.sh
bash .ci/build.sh
echo "setup: running the main job (hoptune study studies/tuning/quick_1ms.yaml) into out/quick_1ms"
./build/apps/hoptune study studies/tuning/quick_1ms.yaml --out out/quick_1ms --fresh
