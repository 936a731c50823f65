#!/usr/bin/env bash
# bench/record_cost.sh: frame-rate cost of recording (target <= 10 %, i.e. ratio >= 0.90).
# Baseline: the same scenario without `--record`, run alternately with it in one sitting (so drift
# in machine load hits both alike). Prints the median frames per second of each, their ratio, the
# UDP datagrams per run (the recorder is one more reader of every topic: one more datagram per
# sample is its floor on DDS unicast), and the recording's size.
# A third variant splits the cost: a recorder that reads every topic as usual but writes none
# (`include = ["-"]`, so the file holds no messages) costs what taking the samples through DDS
# costs; the rest of the recording cost is serializing, compressing and writing them.
# Scenarios, lengthened so that each run lasts seconds of wall time at this machine class's rates
# (start-up, and the sinks' catch-up at the end, otherwise dominate): the memo example
# (scenarios/tmx3491-example.toml, 600 s of logical time), the multi-rate test federation (2,000 s)
# and alltoall4 (500 s).
# With `spare-core`, every variant runs with the federation on all CPUs but the last and the
# recorder alone on the last one (the recorder's threads are moved there as soon as its process
# appears, and again half a second later for threads it starts with the run): what recording costs
# a host that has a core to spare for it. The plain run is then the federation on those CPUs.
#   Usage: bench/record_cost.sh [BUILD_DIR] [REPEATS] [VENDOR] [spare-core]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
REPS=${2:-5}
DDS=${3:-cyclone}
SPARE=${4:-}
[[ -z $SPARE || $SPARE == spare-core ]] || { echo "4th argument: spare-core or nothing" >&2; exit 1; }
NCPU=$(nproc)
if [[ -n $SPARE ]]; then
  ((NCPU >= 2)) || { echo "spare-core needs 2 CPUs at least" >&2; exit 1; }
  FED_CPUS=0-$((NCPU - 2))
  REC_CPU=$((NCPU - 1))
fi
BIN=$BUILD/bin
# The test federates (alltoall, relay, oscillator, ...) are a test-only plugin.
export AVFED_PLUGIN_PATH=$BUILD/lib/avfed/test-plugins
[[ -x $BIN/avfed && -f $BUILD/lib/avfed/plugins/libavfed_recorder.so ]] || { echo "build first: cmake --build $BUILD" >&2; exit 1; }
DOMAIN=78
OUT=$(mktemp -d /tmp/avfed-record-cost.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
sed 's/^duration = 20$/duration = 600/' scenarios/tmx3491-example.toml > "$OUT/tmx3491-example-600s.toml"
sed 's/^duration = 5 .*/duration = 2000/' tests/data/multirate.toml > "$OUT/multirate-2000s.toml"
sed 's/^duration = 50 .*/duration = 500/' bench/alltoall4.toml > "$OUT/alltoall4-500s.toml"

datagrams() { awk '/^Udp:/ && $2 ~ /^[0-9]/ { print $2 }' /proc/net/snmp; }

# spare-core: moves the run's recorder (its federate process: `--name recorder`) to REC_CPU, every
# thread of it, as soon as it exists and once more 0.5 s later. Runs on REC_CPU itself.
pin_recorder() {
  local pid="" i
  for ((i = 0; i < 5000 && -z $pid; i++)); do
    pid=$(pgrep -f -- "--name recorder --run-id" | head -1 || true)
    [[ -n $pid ]] || sleep 0.002
  done
  [[ -n $pid ]] || return 0
  taskset -a -cp "$REC_CPU" "$pid" > /dev/null 2>&1 || true
  sleep 0.5
  taskset -a -cp "$REC_CPU" "$pid" > /dev/null 2>&1 || true
}

run_once() {  # scenario [--record FILE] -> "fps datagrams"
  local out before after pinner="" ok=1 on_cpus=()
  before=$(datagrams)
  if [[ -n $SPARE ]]; then
    taskset -c "$REC_CPU" bash -c "$(declare -f pin_recorder); REC_CPU=$REC_CPU; pin_recorder" &
    pinner=$!
    on_cpus=(taskset -c "$FED_CPUS")
  fi
  out=$("${on_cpus[@]}" $BIN/avfed run "$@" --dds "$DDS" --domain $DOMAIN 2>&1) || ok=0
  if [[ -n $pinner ]]; then
    kill $pinner 2>/dev/null || true
    wait $pinner 2>/dev/null || true
  fi
  ((ok)) || { echo "run failed: $*" >&2; echo "$out" | tail -5 >&2; echo "nan 0"; return; }
  after=$(datagrams)
  echo "$(sed -n 's/^frames per second: //p' <<<"$out") $((after - before))"
}

median() { sort -g | awk '{a[NR]=$1} END { print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2) }'; }

echo "record cost — $(date -u +%FT%TZ), $(nproc) cores, $REPS repeats (median), $DDS${SPARE:+, federation on CPUs $FED_CPUS and the recorder on CPU $REC_CPU}, load before: $(cut -d" " -f1-3 /proc/loadavg)"
printf "%-26s %10s %10s %7s %11s %7s %12s %12s %9s\n" scenario "fps plain" "fps rec" ratio "fps readonly" ratio "dgrams plain" "dgrams rec" "mcap KiB"
for scenario in "$OUT/tmx3491-example-600s.toml" "$OUT/multirate-2000s.toml" "$OUT/alltoall4-500s.toml"; do
  plain=() rec=() ronly=() dplain=() drec=()
  # The read-only variant: the scenario `--record` derives (written beside the recording), its
  # recorder told to write no topic.
  $BIN/avfed run "$scenario" --record "$OUT/probe.mcap" --dds "$DDS" --domain $DOMAIN >/dev/null 2>&1 ||
    { echo "run failed: $scenario --record" >&2; exit 1; }
  sed "s|^\( *\)file = .*probe.mcap'\$|&\n\1include = ['-']|" "$OUT/probe.mcap.scenario.toml" > "$OUT/readonly.toml"
  grep -q "include = \['-'\]" "$OUT/readonly.toml" || { echo "no recorder config in $OUT/probe.mcap.scenario.toml" >&2; exit 1; }
  for ((i = 0; i < REPS; i++)); do
    read -r f d <<<"$(run_once "$scenario")"; plain+=("$f"); dplain+=("$d")
    read -r f d <<<"$(run_once "$scenario" --record "$OUT/r.mcap")"; rec+=("$f"); drec+=("$d")
    read -r f d <<<"$(run_once "$OUT/readonly.toml")"; ronly+=("$f")
  done
  p=$(printf "%s\n" "${plain[@]}" | median)
  r=$(printf "%s\n" "${rec[@]}" | median)
  ro=$(printf "%s\n" "${ronly[@]}" | median)
  dp=$(printf "%s\n" "${dplain[@]}" | median)
  dr=$(printf "%s\n" "${drec[@]}" | median)
  size=$(( $(stat -c %s "$OUT/r.mcap") / 1024 ))
  printf "%-26s %10.1f %10.1f %7.3f %11.1f %7.3f %12.0f %12.0f %9d\n" "$(basename "$scenario" .toml)" "$p" "$r" \
    "$(awk -v a="$r" -v b="$p" 'BEGIN { print a / b }')" "$ro" "$(awk -v a="$ro" -v b="$p" 'BEGIN { print a / b }')" \
    "$dp" "$dr" "$size"
done
echo "load after: $(cut -d" " -f1-3 /proc/loadavg)"
