#!/usr/bin/env bash
# bench/security.sh: the frame-rate cost of DDS Security (docs/security.md). Baseline: the same
# scenario unsecured, run alternately with the secured one in one sitting (machine drift hits both
# alike). Prints the median frames per second of each, per vendor, and the ratio secured / plain.
#   Usage: bench/security.sh [BUILD_DIR] [REPEATS] [SCENARIO]     default: build 3 bench/alltoall7.toml
# Fast DDS's shared memory is off under security (docs/security.md), on in its plain runs: the
# ratio is what a user sees when turning security on.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
REPS=${2:-3}
SCENARIO=${3:-bench/alltoall7.toml}
BIN=$BUILD/bin
export AVFED_PLUGIN_PATH=$BUILD/lib/avfed/test-plugins
[[ -x $BIN/avfed ]] || { echo "build first: cmake --build $BUILD" >&2; exit 1; }
OUT=$(mktemp -d /tmp/avfed-security-bench.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
$BIN/avfed security init "$SCENARIO" -o "$OUT/keys" > "$OUT/init.log" 2>&1 || { cat "$OUT/init.log" >&2; exit 1; }
cp "$SCENARIO" "$OUT/plain.toml"
{ cat "$SCENARIO"; printf '\n[security]\ndirectory = "%s"\n' "$OUT/keys"; } > "$OUT/secured.toml"

fps() {  # scenario vendor -> frames per second, or nan
  local out
  out=$($BIN/avfed run "$1" --dds "$2" --domain 79 2>&1) || { echo "run failed: $1 $2: $(echo "$out" | grep -m1 error)" >&2; echo nan; return; }
  echo "$out" | sed -n 's/^frames per second: //p'
}
median() { tr ' ' '\n' | grep -v '^$' | grep -v nan | sort -g | awk '{ a[NR] = $1 } END { if (NR == 0) print "nan"; else print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

echo "security cost — $(date -u +%FT%TZ), $(nproc) cores, $REPS repeats (median), $SCENARIO, load before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-10s %12s %12s %8s\n' vendor "fps plain" "fps secured" ratio
for vendor in cyclone fastdds; do
  plain=""; secured=""
  for ((k = 0; k < REPS; ++k)); do
    plain+=" $(fps "$OUT/plain.toml" $vendor)"
    secured+=" $(fps "$OUT/secured.toml" $vendor)"
  done
  p=$(echo "$plain" | median); s=$(echo "$secured" | median)
  printf '%-10s %12s %12s %8s\n' $vendor "$p" "$s" "$(awk -v a="$s" -v b="$p" 'BEGIN { if (b > 0 && a == a + 0) printf "%.3f", a / b; else print "n/a" }')"
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
