#!/usr/bin/env bash
# bench/run.sh: the lockstep benchmark, in one sitting. Prints frames per second per
# scenario and vendor next to the DDS round-trip time measured in the same run (ddsperf and
# avfed's own ping-pong), as ratios, and peak memory. Baselines, OpenRTI 0.10 on this machine
# class with 7 federates (OpenRTI is not a Debian package, so it is not rerun here): over TCP
# ~1,250 steps/s = 0.019 frames per Cyclone round trip (target 0.056, 3x); with its federates as
# threads of one process 0.09 frames per round trip (target: alltoall7 on Cyclone >= 1.0x that).
# Also: shared memory on vs off (--no-shm), the memo example with callbacks computing
# (callback_stepping "auto", the default) vs not (false), the in-process executive as the compute
# floor (targets: memo federated >= 0.10x in-process, Fast DDS >= 0.8x Cyclone on alltoall7), the
# memo example's CPU and context switches per frame over all its processes (and the frame rate one
# switch per process and frame would leave), and peak memory of every process at two run lengths
# (flat memory).
# OpenRTI in the same sitting: with OPENRTI_PREFIX naming an OpenRTI 0.10 install (its
# include/rti1516e, lib and bin/rtinode), bench/openrti/alltoall.cpp (the same 7-member lockstep on
# the HLA 1516-2010 API) is built against it and run in every repeat, its members as threads of one
# process (thread:///) and as processes over TCP through rtinode on 127.0.0.1; alltoall7 on Cyclone
# is then compared with those figures directly. Without it, the quoted ones above are used.
# Usage: bench/run.sh [BUILD_DIR] [REPEATS]   (default 5 repeats, medians, every variant interleaved)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
REPS=${2:-5}
BIN=$BUILD/bin
# The test federates (alltoall, relay, oscillator, ...) are a test-only plugin.
export AVFED_PLUGIN_PATH=$BUILD/lib/avfed/test-plugins
[[ -x $BIN/avfed && -x $BIN/avfed-pingpong ]] || { echo "build first: cmake --build $BUILD" >&2; exit 1; }
DOMAIN=77
# ddsperf's own configuration (avfed's processes get theirs from avfed: a CYCLONEDDS_URI in their
# environment would be layered over it, selecting loopback twice).
DDSPERF_URI='<General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery>'

ddsperf_rtt() {  # count-weighted mean RTT in microseconds over 5 s of ddsperf ping-pong (size 200)
  CYCLONEDDS_URI=$DDSPERF_URI ddsperf -i $DOMAIN -D 7 pong > /dev/null 2>&1 &
  local pong=$!
  CYCLONEDDS_URI=$DDSPERF_URI ddsperf -i $DOMAIN -D 5 ping size 200 2>/dev/null | awk '/ size 200 mean /{ for(i=1;i<=NF;i++){ if($i=="mean"){m=$(i+1)} if($i=="cnt"){c=$(i+1)} } sub("us","",m); s+=m*c; n+=c } END { if(n>0) printf "%.2f", s/n; else print "nan" }'
  kill $pong 2>/dev/null || true; wait $pong 2>/dev/null || true
}

own_rtt() {  # vendor -> mean RTT (us) through avfed's transport
  $BIN/avfed-pingpong pong --dds "$1" --domain $DOMAIN > /dev/null 2>&1 &
  local pong=$!
  $BIN/avfed-pingpong ping --dds "$1" --domain $DOMAIN --count 5000 --warmup 500 | sed -E 's/.* mean ([0-9.]+) us.*/\1/'
  wait $pong 2>/dev/null || true
}

fps_of() {  # scenario vendor [extra avfed run options] -> "fps master_MiB fed_MiB"
  local out
  out=$($BIN/avfed run "$1" --dds "$2" --domain $DOMAIN "${@:3}" 2>&1) || { echo "run of $1 ($2) failed:" >&2; echo "$out" >&2; echo "nan nan nan"; return; }
  local fps mem
  fps=$(sed -n 's/^frames per second: //p' <<<"$out")
  mem=$(sed -n 's/^peak memory: master \([0-9.]*\) MiB, largest federate \([0-9.]*\) MiB.*/\1 \2/p' <<<"$out")
  echo "$fps $mem"
}

median() { sort -g | awk '{a[NR]=$1} END { print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2) }'; }

# scenario -> "fps frames context_switches cpu_seconds processes" of a federated Cyclone run, every
# process of it counted: wait4's resource usage of `avfed run` includes the federates it waited for.
rusage_of() {
  python3 - "$BIN/avfed" run "$1" --dds cyclone --domain $DOMAIN <<'PY'
import os, re, subprocess, sys
p = subprocess.Popen(sys.argv[1:], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
out = p.stdout.read().decode(errors="replace")
_, status, ru = os.wait4(p.pid, 0)
p.returncode = 0  # reaped here, with its usage
frames = re.search(r"^frames: (\d+)$", out, re.M)
fps = re.search(r"^frames per second: (\S+)$", out, re.M)
if status != 0 or not frames or not fps:
    sys.stderr.write("run of %s failed:\n%s" % (sys.argv[3], out))
    print("nan nan nan nan nan")
else:
    federates = len(re.findall(r"^  federate ", out, re.M))
    print(fps.group(1), frames.group(1), ru.ru_nvcsw + ru.ru_nivcsw, ru.ru_utime + ru.ru_stime, federates + 1)
PY
}

echo "avfed lockstep benchmark — $(date -u +%FT%TZ), $(nproc) cores, $REPS repeats (median), load average before: $(cut -d" " -f1-3 /proc/loadavg)"
echo "(a shared machine: other load inflates every figure; compare ratios measured in one sitting)"
rtt_before=$(ddsperf_rtt)
declare -A FPS MEMM MEMF
SCEN=(bench/alltoall2.toml bench/alltoall4.toml bench/alltoall7.toml bench/chain7.toml tests/data/multirate.toml)
# Shared memory on (the default) vs off, on the all-to-all lockstep and the memo example, and the
# memo example in-process (the compute floor).
SHM_SCEN=(bench/alltoall7.toml scenarios/tmx3491-example.toml)
declare -A SHM NOSHM INPROC
MEMO=scenarios/tmx3491-example.toml
tmpdir=$(mktemp -d)
trap 'rm -rf "$tmpdir"' EXIT
ORTI=""
if [[ -n ${OPENRTI_PREFIX:-} ]]; then
  ORTI=$tmpdir/openrti-alltoall
  g++ -O2 -std=c++17 -isystem "$OPENRTI_PREFIX/include/rti1516e" bench/openrti/alltoall.cpp -o "$ORTI" \
    -L"$OPENRTI_PREFIX/lib" -lrti1516e -lfedtime1516e -Wl,-rpath,"$OPENRTI_PREFIX/lib" -pthread ||
    { echo "OPENRTI_PREFIX=$OPENRTI_PREFIX: building bench/openrti/alltoall.cpp against it failed" >&2; exit 1; }
fi
ORTI_FOM=$PWD/bench/openrti/alltoall-fom.xml
ORTI_STEPS=5001  # as many frames as bench/alltoall7.toml
openrti_threads() { timeout 120 "$ORTI" thread:/// "$ORTI_FOM" 7 $ORTI_STEPS | sed -n 's/^steps per second: //p'; }
openrti_tcp() {  # 7 member processes through one rtinode on loopback; the slowest member's rate
  local port=14321 node pids=() i
  "$OPENRTI_PREFIX/bin/rtinode" -i 127.0.0.1:$port > /dev/null 2>&1 &
  node=$!
  for i in $(seq 50); do  # until it listens (5 s at most)
    ss -Hltn "sport = :$port" | grep -q . && break
    sleep 0.1
  done
  for i in 0 1 2 3 4 5 6; do
    timeout 120 "$ORTI" rti://127.0.0.1:$port/ "$ORTI_FOM" 7 $ORTI_STEPS $i > "$tmpdir/openrti$i.out" 2>&1 &
    pids+=($!)
  done
  for i in "${pids[@]}"; do wait "$i" || true; done
  kill $node 2>/dev/null || true; wait $node 2>/dev/null || true
  cat "$tmpdir"/openrti?.out | sed -n 's/^steps per second: //p' | sort -g | head -1
}
ORTI_THR="" ORTI_TCP=""
sed 's/^\[run\]$/[run]\ncallback_stepping = false/' $MEMO > "$tmpdir/memo-own-thread.toml"
sed -E 's/^duration = [0-9]+/duration = 120/' $MEMO > "$tmpdir/memo120.toml"
AUTO="" OWN="" PER_FRAME="" MEMO_PROCS=0
for rep in $(seq "$REPS"); do   # interleaved, so a slow period hits every variant alike
  for s in "${SCEN[@]}"; do
    for v in cyclone fastdds; do
      read -r f mm mf <<<"$(fps_of "$s" $v)"
      FPS[$s,$v]+="$f "; MEMM[$s,$v]="$mm"; MEMF[$s,$v]="$mf"
    done
  done
  if [[ -n $ORTI ]]; then
    thr=$(openrti_threads); tcp=$(openrti_tcp)
    [[ -n $thr && -n $tcp ]] || { echo "OpenRTI run of repeat $rep failed (threads: '$thr', TCP through rtinode on 127.0.0.1:14321: '$tcp')" >&2; exit 1; }
    ORTI_THR+="$thr "; ORTI_TCP+="$tcp "
  fi
  for s in "${SHM_SCEN[@]}"; do
    for v in cyclone fastdds; do
      # Paired, back to back: a figure of the main loop above would meet another load.
      read -r f _ <<<"$(fps_of "$s" $v --no-shm)"; NOSHM[$s,$v]+="$f "
      read -r f _ <<<"$(fps_of "$s" $v)"; SHM[$s,$v]+="$f "
    done
    INPROC[$s]+="$($BIN/avfed run "$s" --executive inprocess 2>&1 | sed -n 's/^frames per second: //p') "
  done
  # Paired: the memo example computing on each federate's own thread, then in the callbacks (Cyclone);
  # the latter run, with a 120 s one after it, also gives what a frame costs every process of the run
  # together (the 120 s run minus the 20 s one: the start-up cancels).
  read -r f _ <<<"$(fps_of "$tmpdir/memo-own-thread.toml" cyclone)"; OWN+="$f "
  read -r f f1 s1 c1 n1 <<<"$(rusage_of $MEMO)"; AUTO+="$f "
  read -r _ f2 s2 c2 _ <<<"$(rusage_of "$tmpdir/memo120.toml")"
  PER_FRAME+="$(awk -v f1="$f1" -v s1="$s1" -v c1="$c1" -v f2="$f2" -v s2="$s2" -v c2="$c2" \
    'BEGIN { printf "%.2f/%.1f", (s2-s1)/(f2-f1), (c2-c1)/(f2-f1)*1e6 }') "
  MEMO_PROCS=$n1
done
rtt_after=$(ddsperf_rtt)
echo "load average after: $(cut -d" " -f1-3 /proc/loadavg)"
own_cyc=$(own_rtt cyclone)
own_fast=$(own_rtt fastdds)
rtt=$(awk -v a="$rtt_before" -v b="$rtt_after" 'BEGIN{printf "%.2f", (a+b)/2}')
echo
echo "round trip (us): ddsperf ping-pong size 200: $rtt_before before, $rtt_after after (used: $rtt)"
echo "                 avfed-pingpong (transport seam, listener echo, condvar wait): cyclone $own_cyc, fastdds $own_fast"
echo
printf "%-28s %-8s %10s %12s %14s %12s %12s\n" scenario dds "frames/s" "fps*RTTdds" "fps*RTTown" "master MiB" "fed MiB"
for s in "${SCEN[@]}"; do
  for v in cyclone fastdds; do
    f=$(tr ' ' '\n' <<<"${FPS[$s,$v]}" | grep -v '^$' | median)
    own=$([[ $v == cyclone ]] && echo "$own_cyc" || echo "$own_fast")
    printf "%-28s %-8s %10.0f %12.4f %14.4f %12s %12s\n" "$(basename "$s")" $v "$f" \
      "$(awk -v f="$f" -v r="$rtt" 'BEGIN{print f*r*1e-6}')" "$(awk -v f="$f" -v r="$own" 'BEGIN{print f*r*1e-6}')" \
      "${MEMM[$s,$v]}" "${MEMF[$s,$v]}"
  done
done
echo
a7=$(tr ' ' '\n' <<<"${FPS[bench/alltoall7.toml,cyclone]}" | grep -v '^$' | median)
c7=$(tr ' ' '\n' <<<"${FPS[bench/chain7.toml,cyclone]}" | grep -v '^$' | median)
awk -v a="$a7" -v c="$c7" -v r="$rtt" -v o="$own_cyc" 'BEGIN {
  x = a*r*1e-6;
  printf "alltoall7 on Cyclone: fps x RTT = %.4f; OpenRTI over TCP 0.019 -> ratio %.2f (target 3: %s); OpenRTI threads 0.09 -> ratio %.2f (target 1: %s)\n", x, x/0.019, (x >= 0.056 ? "met" : "NOT met"), x/0.09, (x >= 0.09 ? "met" : "NOT met");
  layer = 1e6/c/7;
  printf "chain7 on Cyclone: %.1f us per layer = %.2f ddsperf RTT = %.2f avfed-pingpong RTT (target <= 2 RTT)\n", layer, layer/r, layer/o;
}'
if [[ -n $ORTI ]]; then
  thr=$(tr ' ' '\n' <<<"$ORTI_THR" | grep -v '^$' | median)
  tcp=$(tr ' ' '\n' <<<"$ORTI_TCP" | grep -v '^$' | median)
  awk -v a="$a7" -v t="$thr" -v c="$tcp" -v r="$rtt" 'BEGIN {
    printf "OpenRTI 0.10 in this sitting (bench/openrti/alltoall.cpp, 7 members, %d steps): threads %.0f steps/s (fps x RTT %.4f), TCP %.0f (%.4f)\n", '"$ORTI_STEPS"', t, t*r*1e-6, c, c*r*1e-6;
    printf "alltoall7 on Cyclone / OpenRTI threads = %.2f (target 1: %s); / OpenRTI TCP = %.2f (target 3: %s)\n", a/t, (a >= t ? "met" : "NOT met"), a/c, (a >= 3*c ? "met" : "NOT met") }'
fi
f7=$(tr ' ' '\n' <<<"${FPS[bench/alltoall7.toml,fastdds]}" | grep -v '^$' | median)
awk -v a="$a7" -v f="$f7" 'BEGIN { printf "alltoall7: Fast DDS / Cyclone = %.2f (target >= 0.8: %s)\n", f/a, (f/a >= 0.8 ? "met" : "NOT met") }'

echo
echo "shared memory (same-host peers; Fast DDS SHM transport; Cyclone through iceoryx, docs/time-protocol.md):"
printf "%-28s %-8s %12s %12s %8s %14s %10s\n" scenario dds "shm fps" "no-shm fps" ratio "inprocess fps" "fed/inproc"
for s in "${SHM_SCEN[@]}"; do
  ip=$(tr ' ' '\n' <<<"${INPROC[$s]}" | grep -v '^$' | median)
  for v in cyclone fastdds; do
    on=$(tr ' ' '\n' <<<"${SHM[$s,$v]}" | grep -v '^$' | median)
    off=$(tr ' ' '\n' <<<"${NOSHM[$s,$v]}" | grep -v '^$' | median)
    printf "%-28s %-8s %12.0f %12.0f %8.2f %14.0f %10.3f\n" "$(basename "$s")" $v "$on" "$off" \
      "$(awk -v a="$on" -v b="$off" 'BEGIN{print a/b}')" "$ip" "$(awk -v a="$on" -v b="$ip" 'BEGIN{print a/b}')"
  done
done
auto=$(tr ' ' '\n' <<<"$AUTO" | grep -v '^$' | median)
own=$(tr ' ' '\n' <<<"$OWN" | grep -v '^$' | median)
ip=$(tr ' ' '\n' <<<"${INPROC[$MEMO]}" | grep -v '^$' | median)
awk -v a="$auto" -v o="$own" -v i="$ip" 'BEGIN {
  printf "memo example, Cyclone, paired: callbacks compute (auto) %.0f fps, own threads (false) %.0f fps: %.2fx\n", a, o, a/o;
  printf "memo example federated / in-process = %.3f (target >= 0.10: %s)\n", a/i, (a/i >= 0.10 ? "met" : "NOT met") }'
# The floor of one process per module on this machine: every process woken once per frame, at what a
# context switch costs here (the run's CPU per frame over its switches per frame).
sw=$(tr ' ' '\n' <<<"$PER_FRAME" | grep -v '^$' | cut -d/ -f1 | median)
cpu=$(tr ' ' '\n' <<<"$PER_FRAME" | grep -v '^$' | cut -d/ -f2 | median)
awk -v sw="$sw" -v cpu="$cpu" -v n="$MEMO_PROCS" -v cores="$(nproc)" -v i="$ip" 'BEGIN {
  per = cpu / sw; floor = cores * 1e6 / (n * per);
  printf "memo example, Cyclone, per frame (120 s run minus 20 s run, all processes): %.0f us of CPU, %.1f context switches (%.1f us of CPU each)\n", cpu, sw, per;
  printf "  one switch per process (%d) per frame at that cost: %.0f fps = %.3fx in-process (the floor of one process per module here)\n", n, floor, floor / i }'

# Flat memory: the approach scenario for 20 and for 80 s of logical time; every process's peak
# resident set (VmHWM) in the longer run over its peak in the shorter one (1.00 = flat).
echo
echo "peak memory, approach scenario 20 s vs 80 s (largest ratio over every process; 1.00 = flat):"
for d in 20 80; do
  sed -E "s/^duration = [0-9]+/duration = $d/" scenarios/tmx3491-approach.toml > "$tmpdir/approach$d.toml"
done
peaks() {  # summary -> "name MiB" lines (the master as (master))
  sed -nE 's/^ +federate (\S+) .* peak ([0-9.]+) MiB$/\1 \2/p; s/^peak memory: master ([0-9.]+) MiB.*/(master) \1/p'
}
for v in cyclone fastdds; do
  $BIN/avfed run "$tmpdir/approach20.toml" --dds $v --domain $DOMAIN 2>&1 | peaks > "$tmpdir/p20"
  $BIN/avfed run "$tmpdir/approach80.toml" --dds $v --domain $DOMAIN 2>&1 | peaks > "$tmpdir/p80"
  join <(sort "$tmpdir/p20") <(sort "$tmpdir/p80") | awk -v v=$v '
    { r = $3 / $2; if (r > worst) { worst = r; who = $1; a = $2; b = $3 } if ($3 > big) big = $3 }
    END { printf "  %-8s largest process %.1f MiB; worst growth %s %.1f -> %.1f MiB (ratio %.2f, target <= 1.10)\n", v, big, who, a, b, worst }'
done
