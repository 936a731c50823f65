#!/usr/bin/env bash
# bench/record_cost.sh: frame-rate cost of recording (issue 6). Runs each scenario with and
# without `--record`, interleaved (so drift in machine load hits both alike), and prints the
# median frames per second of each, their ratio, and the recording's size.
#   Usage: bench/record_cost.sh [BUILD_DIR] [REPEATS] [VENDOR]     (target: ratio >= 0.90)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
REPS=${2:-3}
DDS=${3:-cyclone}
BIN=$BUILD/bin
[[ -x $BIN/avfed && -x $BIN/avfed-recorder ]] || { echo "build first: cmake --build $BUILD" >&2; exit 1; }
DOMAIN=78
OUT=$(mktemp -d /tmp/avfed-record-cost.XXXXXX)
trap 'rm -rf "$OUT"' EXIT

fps_of() {  # scenario [--record FILE] -> frames per second
  local out
  out=$($BIN/avfed run "$@" --dds "$DDS" --domain $DOMAIN 2>&1) || { echo "run failed: $*" >&2; echo "$out" >&2; echo nan; return; }
  sed -n 's/^frames per second: //p' <<<"$out"
}

median() { sort -g | awk '{a[NR]=$1} END { print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2) }'; }

printf "%-12s %-8s %12s %12s %8s %10s\n" scenario dds "fps plain" "fps record" ratio "mcap KiB"
for scenario in tests/data/multirate.toml bench/alltoall4.toml; do
  plain=() rec=()
  for ((i = 0; i < REPS; i++)); do
    plain+=("$(fps_of "$scenario")")
    rec+=("$(fps_of "$scenario" --record "$OUT/r.mcap")")
  done
  p=$(printf "%s\n" "${plain[@]}" | median)
  r=$(printf "%s\n" "${rec[@]}" | median)
  size=$(( $(stat -c %s "$OUT/r.mcap") / 1024 ))
  printf "%-12s %-8s %12.1f %12.1f %8.3f %10d\n" "$(basename "$scenario" .toml)" "$DDS" "$p" "$r" \
    "$(awk -v a="$r" -v b="$p" 'BEGIN { print a / b }')" "$size"
done
