#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang into ./build-fuzz
# (-DHOPTUNE_FUZZ=ON: every library instrumented with coverage, ASan and
# UBSan) and runs each for SECONDS, then merges what it found into the
# committed corpus (docs/fuzzing.md).
#
# Usage: tools/fuzz.sh [TARGET|all] [SECONDS]
#   TARGET   one of the targets below, or all (default)
#   SECONDS  -max_total_time of each target (default 600)
#
# Per target: the corpus is merged into a crash-free start set (inputs that
#   still crash are counted as open findings), new inputs go to a scratch
#   folder, then
#   fuzz_<t> -merge=1 over the named seeds (fuzz/corpus/<t>/seed/, always
#   kept) and the old corpus and the scratch inputs writes the minimized
#   corpus (the seeds plus the inputs that add coverage) back to
#   fuzz/corpus/<t>/. A crash, leak, UB report, timeout or out-of-memory is
#   left in build-fuzz/artifacts/<t>/ (cleared when the target runs again);
# the script then exits 1.
#
# Environment: HOPTUNE_JOBS (compile jobs, default nproc), HOPTUNE_CCACHE=0
# (no ccache), HOPTUNE_FUZZ_BUILD (build folder, default build-fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."

ALL_TARGETS=(model_params fsm_params scenario study hardware_params hardware_sealed
             robot_limits frame frame_sealed sensor_log command_log state_file)
# The longest input worth trying, by kind [bytes]: frames are 48 or 76
# bytes; the largest committed YAML file is about 7 kB; logs get longer.
max_len_of() {
  case "$1" in
    frame|frame_sealed) echo 256 ;;
    sensor_log|command_log) echo 32768 ;;
    *) echo 16384 ;;
  esac
}

TARGET="${1:-all}"
SECONDS_EACH="${2:-600}"
if ! [[ "$SECONDS_EACH" =~ ^[0-9]+$ ]] || [ "$SECONDS_EACH" -lt 1 ]; then
  echo "fuzz.sh: SECONDS must be a positive whole number, not '$SECONDS_EACH'" >&2
  exit 2
fi
TARGETS=()
if [ "$TARGET" = all ]; then
  TARGETS=("${ALL_TARGETS[@]}")
else
  for t in "${ALL_TARGETS[@]}"; do [ "$t" = "$TARGET" ] && TARGETS=("$t"); done
  if [ "${#TARGETS[@]}" -eq 0 ]; then
    echo "fuzz.sh: unknown target '$TARGET' (valid: all ${ALL_TARGETS[*]})" >&2
    exit 2
  fi
fi

JOBS="${HOPTUNE_JOBS:-$(nproc)}"
BUILD="${HOPTUNE_FUZZ_BUILD:-build-fuzz}"
PREFIX=$(bash .ci/simbody.sh | tail -n 1)
CACHE=$(dirname "$PREFIX")
ARGS=(-DCMAKE_BUILD_TYPE=RelWithDebInfo
      -DCMAKE_CXX_COMPILER=clang++
      -DHOPTUNE_FUZZ=ON
      -DSimbody_DIR="$PREFIX/lib/cmake/simbody")
if command -v ccache >/dev/null 2>&1 && [ "${HOPTUNE_CCACHE:-1}" != 0 ]; then
  mkdir -p "$CACHE/ccache"
  ARGS+=("-DCMAKE_CXX_COMPILER_LAUNCHER=/usr/bin/env;CCACHE_DIR=$CACHE/ccache;CCACHE_BASEDIR=$PWD;CCACHE_NOHASHDIR=1;CCACHE_MAXSIZE=5G;ccache")
else
  ARGS+=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
fi
cmake -S . -B "$BUILD" "${ARGS[@]}" | grep -E '^-- hoptune:' || true
BUILD_TARGETS=()
for t in "${TARGETS[@]}"; do BUILD_TARGETS+=("fuzz_$t"); done
cmake --build "$BUILD" -j"$JOBS" --target "${BUILD_TARGETS[@]}"

# The value after `key` on the last line of `file` that has it.
last_field() {
  grep -Eo "$1 *[0-9]+" "$2" | tail -n 1 | grep -Eo '[0-9]+$' || echo 0
}

export HOPTUNE_SOURCE_DIR="$PWD"
SUMMARY=()
FAILED=0
for t in "${TARGETS[@]}"; do
  exe="$BUILD/fuzz/fuzz_$t"
  corpus="fuzz/corpus/$t"
  work="$BUILD/work/$t"
  artifacts="$BUILD/artifacts/$t"
  rm -rf -- "$work" "$artifacts"
  mkdir -p -- "$work/start" "$work/new" "$work/merged" "$artifacts" "$corpus/seed"
  log="$work/fuzz.log"
  max_len=$(max_len_of "$t")
  echo "== $t: ${SECONDS_EACH} s, -max_len=$max_len, log $log"
  # The fuzzing starts from the corpus minus its inputs that still crash
  # (open findings, crash-* files): a merge skips those, a fuzzing run
  # would stop at the first.
  "$exe" -merge=1 -timeout=5 -rss_limit_mb=2048 -max_len="$max_len" \
         -artifact_prefix="$work/known-" "$work/start" "$corpus" >"$work/start.log" 2>&1 || true
  known=$(grep -c 'MERGE-OUTER: attempt' "$work/start.log" || true)
  known=$(( known > 0 ? known - 1 : 0 ))
  if [ "$known" -gt 0 ]; then
    FAILED=1
    echo "   $known corpus input(s) still crash (open findings; see $work/start.log)"
  fi
  status=0
  "$exe" -max_total_time="$SECONDS_EACH" -timeout=5 -rss_limit_mb=2048 -max_len="$max_len" \
         -print_final_stats=1 -artifact_prefix="$artifacts/" \
         "$work/new" "$work/start" >"$log" 2>&1 || status=$?
  runs=$(last_field 'stat::number_of_executed_units:' "$log")
  rate=$(last_field 'stat::average_exec_per_sec:' "$log")
  cov0=$(grep -E 'INITED' "$log" | grep -Eo 'cov: [0-9]+' | grep -Eo '[0-9]+' | head -n 1 || true)
  cov1=$(last_field 'cov:' "$log")
  new_units=$(last_field 'stat::new_units_added:' "$log")
  crashes=$(find "$artifacts" -type f | wc -l)
  if [ "$status" -ne 0 ] || [ "$crashes" -gt 0 ]; then
    FAILED=1
    echo "   FINDING (exit $status): see $log and $artifacts/"
    grep -E '^==[0-9]+==ERROR|runtime error|hoptune fuzz finding|^ +#[0-4] ' "$log" | head -n 12 || true
  fi
  # Merge: the named seeds first (kept whole), then the old corpus and the
  # new inputs, each kept only when it adds coverage.
  cp -- "$corpus"/seed/* "$work/merged/" 2>/dev/null || true
  "$exe" -merge=1 -timeout=5 -rss_limit_mb=2048 -max_len="$max_len" \
         -artifact_prefix="$artifacts/" "$work/merged" "$corpus" "$work/new" \
         >"$work/merge.log" 2>&1 || { echo "   merge failed: see $work/merge.log"; FAILED=1; }
  if ! grep -q 'MERGE-OUTER: .* new files' "$work/merge.log"; then
    echo "   merge did not finish; corpus left as it was"
  else
    find "$corpus" -maxdepth 1 -type f ! -name 'crash-*' -delete
    for f in "$work/merged"/*; do
      [ -e "$corpus/seed/$(basename -- "$f")" ] || cp -- "$f" "$corpus/"
    done
  fi
  kept=$(find "$corpus" -type f | wc -l)
  [ "$kept" -le 300 ] || echo "   note: $kept corpus files, above the ~300 policy (docs/fuzzing.md)"
  SUMMARY+=("$(printf '%-16s runs %10s  exec/s %7s  cov %5s -> %-5s new units %5s  corpus %4s  crashes %s  still crashing %s' \
              "$t" "$runs" "$rate" "${cov0:-?}" "$cov1" "$new_units" "$kept" "$crashes" "$known")")
done

echo
echo "== summary (${SECONDS_EACH} s each)"
printf '%s\n' "${SUMMARY[@]}"
du -sh fuzz/corpus | sed 's/^/corpus size: /'
exit "$FAILED"
