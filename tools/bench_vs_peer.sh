#!/usr/bin/env bash
# Realtime factor of hoptune's closed-loop FSM at 1.0 m/s against the MuJoCo
# peer (../shared/peers/mujoco-kenken), on one core, alternating the two in
# the same run so that machine noise hits both alike; prints the medians and
# their ratio. With BASELINE=<absolute path to an older hoptune binary in
# <tree>/build/apps/> (for example a build of 7ebe3fc against Debian's
# Simbody) it alternates that one too, run in its own tree, so with that
# revision's model file and parameter set.
#
#   tools/bench_vs_peer.sh [rounds=7] [seconds=10]
#
# Needs the peer built: gcc -O2 -o /tmp/mjbench bench.c -lmujoco -lm
# (Debian libmujoco-dev), or MJBENCH=<path>. Not part of the test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${1:-7}
SECONDS_SIM=${2:-10}
CORE=${CORE:-1}
HOPTUNE=${HOPTUNE:-./build/apps/hoptune}
MJBENCH=${MJBENCH:-/tmp/mjbench}
PEER_XML_DIR=${PEER_XML_DIR:-../shared/peers/mujoco-kenken}
PARAMS=${PARAMS:-results/gait_library_period_one/v_1.00/best_params.yaml}
[ -x "$HOPTUNE" ] || { echo "bench_vs_peer: no $HOPTUNE; build first (bash .ci/build.sh)" >&2; exit 1; }
[ -x "$MJBENCH" ] || { echo "bench_vs_peer: no MuJoCo peer at $MJBENCH; see $PEER_XML_DIR/README.md" >&2; exit 1; }

rtf_hoptune() {  # binary -> realtime factor of the closed-loop case (after the scheme column)
  taskset -c "$CORE" "$1" bench --case fsm --params "$PARAMS" --repeats 1 --duration "$SECONDS_SIM" \
    | awk '/closed-loop FSM/ { for (i = 1; i < NF; ++i) if ($i == "m/s") { print $(i + 2); exit } }'
}
rtf_baseline() {  # an older binary, in its own tree (model and params of that revision)
  (cd "$(dirname "$1")/../.." && taskset -c "$CORE" "$1" bench --params "$PARAMS" --repeats 1 --duration "$SECONDS_SIM") \
    | awk '/closed-loop FSM/ { for (i = 1; i < NF; ++i) if ($i == "m/s") { print $(i + 1); exit } }'
}
rtf_peer() {
  (cd "$PEER_XML_DIR" && taskset -c "$CORE" "$MJBENCH" act rk4 5e-4 1 "$SECONDS_SIM") \
    | sed -nE 's/.*RTF=([0-9.]+).*/\1/p'
}
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2) }'; }

H=(); P=(); B=()
for ((r = 1; r <= ROUNDS; ++r)); do
  H+=("$(rtf_hoptune "$HOPTUNE")")
  P+=("$(rtf_peer)")
  if [ -n "${BASELINE:-}" ]; then B+=("$(rtf_baseline "$BASELINE")"); fi
  echo "round $r: hoptune ${H[-1]}  peer ${P[-1]}${BASELINE:+  baseline ${B[-1]}}"
done
mh=$(printf '%s\n' "${H[@]}" | median)
mp=$(printf '%s\n' "${P[@]}" | median)
# Per-round ratios: the two runs of a round share the machine's state, so
# their median is steadier than the ratio of the two medians when the
# machine's speed drifts during the run.
RP=(); RB=()
for ((r = 0; r < ROUNDS; ++r)); do
  RP+=("$(awk -v a="${H[r]}" -v b="${P[r]}" 'BEGIN { print a / b }')")
  if [ -n "${BASELINE:-}" ]; then RB+=("$(awk -v a="${H[r]}" -v b="${B[r]}" 'BEGIN { print a / b }')"); fi
done
echo "median realtime factor over $ROUNDS rounds of $SECONDS_SIM s on core $CORE:"
echo "  hoptune $mh, MuJoCo peer $mp, ratio of medians $(awk -v a="$mh" -v b="$mp" 'BEGIN { printf "%.2f", a / b }'), median per-round ratio hoptune/peer $(printf '%s\n' "${RP[@]}" | median)"
if [ -n "${BASELINE:-}" ]; then
  mb=$(printf '%s\n' "${B[@]}" | median)
  echo "  baseline $mb, ratio of medians $(awk -v a="$mh" -v b="$mb" 'BEGIN { printf "%.1f", a / b }'), median per-round ratio hoptune/baseline $(printf '%s\n' "${RB[@]}" | median)"
fi
