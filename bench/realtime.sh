#!/bin/sh
# Real-time benchmark (docs/realtime.md): in one sitting, the bare absolute-wake-up floor of this
# machine at 32 Hz and 1 kHz, avfed's release lateness for one federate at 1 kHz and for the memo
# example at 32 Hz on Cyclone and Fast DDS (each with and without SCHED_FIFO when permitted), and
# the hardware proxy's round trip through avfed-hwemu against a bare UDP ping-pong of the same size.
#
#   bench/realtime.sh [BUILD_DIR] [SECONDS]     default: build, 10 s per run
#   bench/realtime.sh build 60                  the issue's figures (about 12 minutes)
#   bench/realtime.sh build 600 memo-only       0 overruns at 32 Hz over 10 minutes (memo example, both vendors)
#
# Targets: p99 lateness <= 1.5x the bare floor of the same rate; 0 overruns at 32 Hz; < 0.1 %
# overruns at 1 kHz; proxy round trip p50 <= 2x the bare ping-pong p50.
set -eu
BUILD=${1:-build}
SECONDS_PER_RUN=${2:-10}
ONLY=${3:-all}
SRC=$(cd "$(dirname "$0")/.." && pwd)
BIN="$BUILD/bin"
export AVFED_PLUGIN_PATH="$BUILD/lib/avfed/test-plugins"
TMP=$(mktemp -d /tmp/avfed-rtbench.XXXXXX)
trap 'kill $EMU 2>/dev/null || true; rm -rf "$TMP"' EXIT
EMU=""

# "p50 X  p99 Y  max Z" fields of a line, in microseconds.
us() { # $1 = line, $2 = p50|p99|max
  echo "$1" | sed -n "s/.*$2 \([0-9.]*\) \(us\|ms\).*/\1 \2/p" | awk '{ printf "%.1f", ($2 == "ms") ? $1 * 1000 : $1 }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "n/a" }'; }

FIFO_OK=0
if command -v chrt >/dev/null 2>&1 && chrt -f 10 true 2>/dev/null; then FIFO_OK=1; fi
echo "sitting: $(date -u '+%F %T') UTC, load $(cut -d' ' -f1-3 /proc/loadavg), SCHED_FIFO permitted: $FIFO_OK, $SECONDS_PER_RUN s per run"

floor() { # rate, fifo -> p99 line
  "$BIN/avfed-rtfloor" sleep --rate "$1" --seconds "$SECONDS_PER_RUN" --fifo "$2" 2>/dev/null
}
F32=$(floor 32 0); F1K=$(floor 1000 0)
echo "floor 32 Hz:  $F32"
echo "floor 1 kHz:  $F1K"
if [ $FIFO_OK = 1 ]; then
  F32F=$(floor 32 50); F1KF=$(floor 1000 50)
  echo "floor 32 Hz (FIFO):  $F32F"
  echo "floor 1 kHz (FIFO):  $F1KF"
fi

scenario() { # source, name, fifo -> path with the duration replaced
  out="$TMP/$2.toml"
  sed "s/^duration = .*/duration = $SECONDS_PER_RUN/" "$1" > "$out"
  if [ "$3" != 0 ]; then printf '\n[realtime]\npriority = %s\n' "$3" >> "$out"; fi
  echo "$out"
}

run_rt() { # label, scenario, dds, floor line
  out=$("$BIN/avfed" run "$2" --realtime 1 --dds "$3" 2>&1) || { echo "$1: run failed"; echo "$out" | tail -3; return 0; }
  late=$(echo "$out" | grep '^release lateness:')
  over=$(echo "$out" | grep '^overruns:')
  frames=$(echo "$out" | sed -n 's/^frames: //p')
  n=$(echo "$over" | sed -n 's/^overruns: \([0-9]*\).*/\1/p')
  steps=$(echo "$out" | sed -n 's/.*(\([0-9]*\) steps)$/\1/p' | awk '{ s += $1 } END { print s + 0 }')
  p99=$(us "$late" p99); fp99=$(us "$4" p99)
  echo "$1: $late"
  echo "$1: $over; $(awk -v n="$n" -v f="$steps" 'BEGIN { printf "%.3f", (f > 0) ? (100 * n / f) : 0 }') % of $steps federate frames ($frames instants)"
  echo "$1: p99 lateness / bare floor p99 = $p99 / $fp99 us = $(ratio "$p99" "$fp99") (target <= 1.5)"
}

for fifo in 0 50; do
  if [ $fifo = 50 ] && [ $FIFO_OK = 0 ]; then break; fi
  tag=""; f32=$F32; f1k=$F1K
  if [ $fifo = 50 ]; then tag=" FIFO"; f32=$F32F; f1k=$F1KF; fi
  if [ "$ONLY" = all ]; then
    run_rt "1 federate 1 kHz (cyclone$tag)" "$(scenario "$SRC/bench/rt1khz.toml" rt1k$fifo $fifo)" cyclone "$f1k"
    run_rt "1 federate 1 kHz (fastdds$tag)" "$(scenario "$SRC/bench/rt1khz.toml" rt1kf$fifo $fifo)" fastdds "$f1k"
  fi
  run_rt "memo example 32 Hz (cyclone$tag)" "$(scenario "$SRC/scenarios/tmx3491-example.toml" memo$fifo $fifo)" cyclone "$f32"
  run_rt "memo example 32 Hz (fastdds$tag)" "$(scenario "$SRC/scenarios/tmx3491-example.toml" memof$fifo $fifo)" fastdds "$f32"
done

[ "$ONLY" = all ] || exit 0
# proxy_vs_bare LABEL SCENARIO NAME: the proxy's round trip (batch, in-process) against a bare
# ping-pong of the proxy's request size. The round trip includes the device's own computing time.
proxy_vs_bare() {
  "$BIN/avfed-hwemu" --scenario "$2" --name "$3" --udp "127.0.0.1:$PORT" > "$TMP/emu.log" 2>&1 &
  EMU=$!
  sleep 0.5
  proxy=$("$BIN/avfed" run "$2" --executive inprocess 2>&1 | grep '^hardware proxy' || true)
  kill $EMU 2>/dev/null || true
  wait $EMU 2>/dev/null || true
  bytes=$(echo "$proxy" | sed -n 's/.*request \([0-9]*\) B.*/\1/p')
  bare=$("$BIN/avfed-rtfloor" udp --size "${bytes:-400}" --count 20000)
  service=$(grep -o 'service p50 .*' "$TMP/emu.log" | tail -1)
  echo "$1 proxy: $proxy"
  echo "$1 device $service"
  echo "$1 bare:  $bare"
  rt=$(us "$proxy" p50); bp=$(us "$bare" p50); sv=$(us "$service" p50)
  echo "$1: proxy round trip p50 / bare UDP ping-pong p50 ($bytes B) = $rt / $bp us = $(ratio "$rt" "$bp") (target <= 2)"
  # The device's own computing (decode, the core's step, encode) is not transport: the same figure
  # without it says what the proxy and its protocol add to a bare exchange.
  net=$(awk -v a="$rt" -v b="$sv" 'BEGIN { printf "%.1f", a - b }')
  echo "$1: (round trip - device service) p50 / bare p50 = $net / $bp us = $(ratio "$net" "$bp")"
}
PORT=$((42000 + $$ % 1000))
DAMPER="$TMP/damper_hw.toml"
sed "s/^duration = .*/duration = $SECONDS_PER_RUN/" "$SRC/tests/data/multirate.toml" |
  sed "s|^config = { damping = 0.2 }|config = { replaces = \"damper\", address = \"127.0.0.1:$PORT\", timeout_ms = 1000, model = { damping = 0.2 } }|" |
  awk '/^\[federates.damper\]/ { c = 1 } c && /^kind = "damper"/ { print "kind = \"hardware\""; c = 0; next } { print }' > "$DAMPER"
proxy_vs_bare "damper (trivial device)" "$DAMPER" damper
# The memo example with control behind the proxy, avfed-hwemu hosting the control computer.
PORT=$((41000 + $$ % 1000))
HW="$TMP/memo_hw.toml"
sed "s/^duration = .*/duration = $SECONDS_PER_RUN/" "$SRC/scenarios/tmx3491-example.toml" |
  sed "s|^config = { model = \"velocity\" }|config = { replaces = \"control\", address = \"127.0.0.1:$PORT\", timeout_ms = 1000, model = { model = \"velocity\" } }|" |
  awk '/^\[federates.control\]/ { c = 1 } c && /^kind = "control"/ { print "kind = \"hardware\""; c = 0; next } { print }' > "$HW"
proxy_vs_bare "memo control computer" "$HW" control
