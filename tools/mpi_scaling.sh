#!/usr/bin/env bash
# The scaling measurement of docs/cluster.md: studies/tuning/mpi_scaling.yaml
# (without the Poincaré report) on 1 rank × 1 thread (no mpirun), 2 ranks × 1
# thread and 1 rank × 2 threads, REPEATS times each, the three interleaved
# so that a change of the machine's load spreads over all of them. Prints
# one line per run (whole command and search wall times [s], the latter from
# run_info.json) and the medians. Usage: tools/mpi_scaling.sh [REPEATS=3]
set -euo pipefail
cd "$(dirname "$0")/.."
REPEATS="${1:-3}"
BIN=build/apps/hoptune
STUDY=studies/tuning/mpi_scaling.yaml
OUT=$(mktemp -d)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
search_time() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["speeds"][0]["wall_time_s"])' "$1/run_info.json"; }
declare -A total search
echo "load before: $(uptime)"
for r in $(seq "$REPEATS"); do
  for config in 1x1 2x1 1x2; do
    dir="$OUT/$config-$r"
    ranks=${config%x*}; threads=${config#*x}
    start=$(date +%s.%N)
    if [ "$ranks" = 1 ]; then
      "$BIN" study "$STUDY" --out "$dir" --threads "$threads" --no-stability --quiet >/dev/null 2>&1
    else
      mpirun -np "$ranks" --oversubscribe "$BIN" study "$STUDY" --out "$dir" --threads "$threads" \
        --no-stability --quiet >/dev/null 2>&1
    fi
    end=$(date +%s.%N)
    t=$(echo "$end - $start" | bc -l); s=$(search_time "$dir")
    total[$config]+="$t "; search[$config]+="$s "
    printf '%s run %d: total %.2f s, search %.2f s\n' "$config" "$r" "$t" "$s"
  done
done
echo "load after: $(uptime)"
median() { printf '%s\n' $1 | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
for config in 1x1 2x1 1x2; do
  printf 'median %s: total %.2f s, search %.2f s\n' "$config" "$(median "${total[$config]}")" "$(median "${search[$config]}")"
done
# The results must not depend on the configuration (run_info.json aside).
for config in 2x1 1x2; do
  diff -rq -x run_info.json "$OUT/1x1-1" "$OUT/$config-1" && echo "$config: results identical to 1x1"
done
rm -rf "$OUT"
