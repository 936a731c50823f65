#!/usr/bin/env bash
# Runs every libFuzzer harness of BUILD_DIR (configured with -DAVFED_FUZZ=ON, see fuzz/CMakeLists.txt)
# for SECONDS each: first the regression inputs of fuzz/regressions/<target> (every crash ever found),
# then a fresh copy of the seed corpus (the tree's scenarios, the recording seeds, messages and
# samples written by the harness itself). A crash is copied to fuzz/regressions/<target> when
# --keep is given, and fails the run.
# usage: fuzz/run.sh BUILD_DIR SECONDS [--keep]
set -euo pipefail
BUILD=$1 SECONDS_EACH=$2 KEEP=${3:-}
SRC=$(cd "$(dirname "$0")/.." && pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
if ! compgen -G "$BUILD/bin/*_fuzz" > /dev/null; then
  echo "no fuzzers in $BUILD/bin (configure it with -DAVFED_FUZZ=ON, fuzz/CMakeLists.txt): skipped"
  exit 77
fi
failed=0
for target in scenario_fuzz protocol_fuzz cdr_fuzz mcap_reader_fuzz; do
  bin="$BUILD/bin/$target"
  [[ -x "$bin" ]] || { echo "$target: not built ($bin)"; failed=1; continue; }
  corpus="$WORK/$target"
  mkdir -p "$corpus" "$WORK/$target.crash"
  case $target in
    scenario_fuzz) cp "$SRC"/scenarios/*.toml "$SRC"/tests/data/*.toml "$corpus"/ ;;
    mcap_reader_fuzz) cp "$SRC"/recording/fuzz/corpus/* "$corpus"/ ;;
  esac
  regressions="$SRC/fuzz/regressions/$target"
  if compgen -G "$regressions/*" > /dev/null; then
    "$bin" "$regressions"/* > "$WORK/$target.regress.log" 2>&1 || { cat "$WORK/$target.regress.log"; echo "$target: a regression input fails"; failed=1; }
  fi
  set +e
  AVFED_FUZZ_SEEDS="$corpus" "$bin" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$WORK/$target.crash/" -print_final_stats=1 "$corpus" > "$WORK/$target.log" 2>&1
  rc=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$WORK/$target.log")
  if [[ $rc -ne 0 ]]; then
    tail -40 "$WORK/$target.log"
    echo "$target: CRASH after ${runs:-?} runs"
    if [[ "$KEEP" == --keep ]]; then mkdir -p "$regressions"; cp "$WORK/$target.crash"/* "$regressions"/ 2>/dev/null || true; fi
    failed=1
  else
    echo "$target: ${SECONDS_EACH} s, ${runs:-?} runs, 0 crashes"
  fi
done
exit $failed
