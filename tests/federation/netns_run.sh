#!/usr/bin/env bash
# Three hosts in network namespaces made here (bridge + veth, own addresses 10.231.0.1-3), lossy
# and delayed links, unicast DDS peers only. Runs the multi-rate federation split over the hosts
# and prints the master's summary. Everything it creates is deleted on exit.
# usage: netns_run.sh BIN_DIR SCENARIO VENDOR LOSS_PROBABILITY DELAY_US [hosts]
# With "hosts" the scenario's [hosts] a, b, c (10.231.0.1-3) place everything: each namespace runs
# `avfed run SCENARIO --host NAME` and nothing else (VENDOR is then only a label).
# Optional environment: JITTER_US (a random extra delay per packet, 0..JITTER_US: reordering),
# PARTITION_AT / PARTITION_S (host b's link drops everything from PARTITION_AT s after the start
# for PARTITION_S s; -1: until the end), ONLY_A (host a's federates, default oscillator,damper),
# START_DROP_MS (every packet of an application writer from host b to host c is dropped for that
# long from the first: the data sessions' opening heartbeats and samples lost), READERS_DROP_MS
# (host b's announcements of its readers to host a dropped for that long: the master matches them
# late), RUN_ARGS (more arguments for every host's `avfed run`, e.g. --realtime 1), CAPTURE (a pcap
# file: every UDP packet crossing the bridge, captured in the bridge's namespace).
set -euo pipefail
BIN=$1 SCENARIO=$2 VENDOR=$3 LOSS=$4 DELAY=$5 MODE=${6:-flags}
TAG=$(( $$ % 100000 ))
NS=(avf${TAG}a avf${TAG}b avf${TAG}c)
BR=avf${TAG}br
echo "namespaces: avf${TAG}"
ADDR=(10.231.0.1 10.231.0.2 10.231.0.3)
RUN_ID=netns$TAG
PIDS=()
NFQ_PIDS=()
JITTER_US=${JITTER_US:-0} PARTITION_AT=${PARTITION_AT:-0} PARTITION_S=${PARTITION_S:-0} START_DROP_MS=${START_DROP_MS:-0} READERS_DROP_MS=${READERS_DROP_MS:-0}
ONLY_A=${ONLY_A:-oscillator,damper}
read -r -a RUN_ARGS <<< "${RUN_ARGS:-}"
TCPDUMP_PID=""
cleanup() {
  # The capture ends first and cleanly (SIGINT flushes the file).
  if [[ -n "$TCPDUMP_PID" ]]; then
    kill -INT "$TCPDUMP_PID" 2>/dev/null || true
    timeout 3 tail --pid="$TCPDUMP_PID" -f /dev/null 2>/dev/null || true
  fi
  # The delay queues first, politely: each prints how many packets it reordered.
  for p in "${NFQ_PIDS[@]:-}"; do [[ -n "$p" ]] && kill -TERM "$p" 2>/dev/null || true; done
  for p in "${NFQ_PIDS[@]:-}"; do [[ -n "$p" ]] && timeout 2 tail --pid="$p" -f /dev/null 2>/dev/null || true; done
  for p in "${PIDS[@]:-}"; do [[ -n "$p" ]] && kill -9 "$p" 2>/dev/null || true; done
  for n in "${NS[@]}" "$BR"; do ip netns pids "$n" 2>/dev/null | xargs -r kill -9 2>/dev/null || true; ip netns del "$n" 2>/dev/null || true; done
}
trap cleanup EXIT
echo "netns_run: namespaces ${NS[*]} $BR" >&2
ip netns add "$BR"
ip -n "$BR" link add br0 type bridge
ip -n "$BR" link set br0 up
if [[ -n "${CAPTURE:-}" ]]; then
  ip netns exec "$BR" tcpdump -i any -U -s 0 -w "$CAPTURE" udp > "$CAPTURE.log" 2>&1 & TCPDUMP_PID=$!
  for _ in $(seq 100); do grep -q "listening on" "$CAPTURE.log" 2>/dev/null && break; sleep 0.05; done
fi
for i in 0 1 2; do
  n=${NS[$i]}
  ip netns add "$n"
  ip -n "$n" link set lo up
  ip link add "v${TAG}h$i" netns "$n" type veth peer name "v${TAG}b$i" netns "$BR"
  ip -n "$n" link set "v${TAG}h$i" name eth0
  ip -n "$n" addr add "${ADDR[$i]}/24" dev eth0
  ip -n "$n" link set eth0 up
  ip -n "$BR" link set "v${TAG}b$i" master br0
  ip -n "$BR" link set "v${TAG}b$i" up
  ip netns exec "$n" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 || true
  # No multicast leaves a host; random loss on arrival; every departing packet delayed.
  ip netns exec "$n" iptables -A OUTPUT -o eth0 -d 224.0.0.0/4 -j DROP
  ip netns exec "$n" iptables -A INPUT -i eth0 -m statistic --mode random --probability "$LOSS" -j DROP
  if [[ "$DELAY" -gt 0 ]]; then
    ip netns exec "$n" iptables -A OUTPUT -o eth0 -j NFQUEUE --queue-num 0 --queue-bypass
    ip netns exec "$n" "$BIN/nfq_delay" 0 "$DELAY" 300 "$JITTER_US" & NFQ_PIDS+=($!)
  fi
  if [[ "$i" == 1 && "$START_DROP_MS" != 0 ]]; then
    # Host b -> host c through a queue of its own that drops the application writers' first packets.
    ip netns exec "$n" iptables -I OUTPUT 1 -o eth0 -d "${ADDR[2]}" -j NFQUEUE --queue-num 1 --queue-bypass
    ip netns exec "$n" "$BIN/nfq_delay" 1 "$DELAY" 300 "$JITTER_US" "$START_DROP_MS" & NFQ_PIDS+=($!)
  fi
  if [[ "$i" == 1 && "$READERS_DROP_MS" != 0 ]]; then
    # Host b -> host a (the master) through a queue that drops host b's reader announcements.
    ip netns exec "$n" iptables -I OUTPUT 1 -o eth0 -d "${ADDR[0]}" -j NFQUEUE --queue-num 2 --queue-bypass
    ip netns exec "$n" "$BIN/nfq_delay" 2 "$DELAY" 300 "$JITTER_US" "$READERS_DROP_MS" subscriptions & NFQ_PIDS+=($!)
  fi
done
if [[ "$PARTITION_AT" != 0 ]]; then
  (
    sleep "$PARTITION_AT"
    ip netns exec "${NS[1]}" iptables -I INPUT 1 -i eth0 -j DROP
    ip netns exec "${NS[1]}" iptables -I OUTPUT 1 -o eth0 -j DROP
    echo "netns_run: host b cut off at $PARTITION_AT s" >&2
    if [[ "$PARTITION_S" != -1 ]]; then
      sleep "$PARTITION_S"
      ip netns exec "${NS[1]}" iptables -D INPUT -i eth0 -j DROP
      ip netns exec "${NS[1]}" iptables -D OUTPUT -o eth0 -j DROP
      echo "netns_run: host b reconnected after $PARTITION_S s" >&2
    fi
  ) & PIDS+=($!)
fi
if [[ "$MODE" == hosts ]]; then
  ip netns exec "${NS[1]}" "$BIN/avfed" run "$SCENARIO" --host b > "/tmp/$RUN_ID.b.log" 2>&1 & PIDS+=($!)
  ip netns exec "${NS[2]}" "$BIN/avfed" run "$SCENARIO" --host c > "/tmp/$RUN_ID.c.log" 2>&1 & PIDS+=($!)
  set +e
  ip netns exec "${NS[0]}" "$BIN/avfed" run "$SCENARIO" --host a
  rc=$?
  wait "${PIDS[-2]}" "${PIDS[-1]}" 2>/dev/null
  echo "--- host b"; cat "/tmp/$RUN_ID.b.log"; echo "--- host c"; cat "/tmp/$RUN_ID.c.log"
  rm -f "/tmp/$RUN_ID".?.log
  exit $rc
fi
# Vendors per host: mixed puts Fast DDS on host b.
V=("$VENDOR" "$VENDOR" "$VENDOR")
[[ "$VENDOR" == mixed ]] && V=(cyclone fastdds cyclone)
ip netns exec "${NS[1]}" "$BIN/avfed" run "$SCENARIO" --no-master --only sampler,noise,mixer --dds "${V[1]}" \
  --run-id "$RUN_ID" --interface "${ADDR[1]}" "${RUN_ARGS[@]}" > "/tmp/$RUN_ID.b.log" 2>&1 & PIDS+=($!)
ip netns exec "${NS[2]}" "$BIN/avfed" run "$SCENARIO" --no-master --only stats,energy --dds "${V[2]}" \
  --run-id "$RUN_ID" --interface "${ADDR[2]}" "${RUN_ARGS[@]}" > "/tmp/$RUN_ID.c.log" 2>&1 & PIDS+=($!)
set +e
ip netns exec "${NS[0]}" "$BIN/avfed" run "$SCENARIO" --only "$ONLY_A" --dds "${V[0]}" \
  --run-id "$RUN_ID" --interface "${ADDR[0]}" "${RUN_ARGS[@]}"
rc=$?
wait "${PIDS[-2]}" "${PIDS[-1]}" 2>/dev/null
echo "--- host b"; cat "/tmp/$RUN_ID.b.log"; echo "--- host c"; cat "/tmp/$RUN_ID.c.log"
rm -f "/tmp/$RUN_ID".?.log
exit $rc
