#!/usr/bin/env bash
# The SDK as a user meets it: install the build to a fresh prefix, build examples/energy_monitor
# against it with find_package(avfed) alone, and run the memo's example federation plus the
# example federate from the installed tree, in-process and federated with a recording; the
# digests must agree and the recording must carry (and decode) the example's new type.
#   install_test.sh BUILD_DIR SOURCE_DIR MCAP_NODE_FIXTURE [NODE]
set -euo pipefail
build=$1 src=$2 fixture=$3 node=${4:-}
work=$(mktemp -d /tmp/avfed-install-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
unset AVFED_PLUGIN_PATH  # only what the installation itself finds

cmake --install "$build" --prefix "$prefix" > "$work/install.log"
# The example knows the installation only through CMAKE_PREFIX_PATH: a copy outside the tree.
cp -r "$src/examples/energy_monitor" "$work/example"
cmake -S "$work/example" -B "$work/example/build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/example/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
if grep -q -- "$src" "$work/example/build/CMakeCache.txt" "$work/example/build/build.ninja"; then
  echo "FAIL: the example's build refers to the source tree $src"; exit 1
fi
plugin=$work/example/build/libenergy_monitor.so
[[ -f $plugin ]] || { echo "FAIL: $plugin not built"; exit 1; }

# The installed memo example plus the example federate (its plugin named by the scenario).
scenario=$work/run/memo-energy.toml
mkdir -p "$work/run"
sed "s|^\[run\]$|[run]\nplugins = [\"$plugin\"]|" "$prefix/share/avfed/scenarios/tmx3491-example.toml" > "$scenario"
printf '\n[federates.energy]\nkind = "energy_monitor"\nrate = 32\n' >> "$scenario"
avfed=$prefix/bin/avfed

inproc=$("$avfed" run "$scenario" --executive inprocess) || { echo "$inproc"; echo "FAIL: in-process run"; exit 1; }
fed=$("$avfed" run "$scenario" --record "$work/run/energy.mcap") || { echo "$fed"; echo "FAIL: federated run"; exit 1; }
d_in=$(sed -n 's/^run digest: //p' <<< "$inproc")
d_fed=$(sed -n 's/^run digest: //p' <<< "$fed")
grep -q "federate energy" <<< "$inproc" || { echo "$inproc"; echo "FAIL: the example federate did not run"; exit 1; }
echo "in-process digest $d_in, federated digest $d_fed"
[[ -n $d_in && $d_in == "$d_fed" ]] || { echo "$fed"; echo "FAIL: digests differ"; exit 1; }

info=$("$avfed" mcap info "$work/run/energy.mcap") || { echo "$info"; echo "FAIL: mcap info"; exit 1; }
grep -q "avfed::example::EnergyState" <<< "$info" || { echo "$info"; echo "FAIL: the recording lacks the example's type"; exit 1; }
grep -Eq "energy +.*641" <<< "$info" || { echo "$info"; echo "FAIL: expected 641 samples on topic energy"; exit 1; }
"$avfed" mcap export "$work/run/energy.mcap" --csv "$work/run/csv" --topic energy > /dev/null
head -c 300 "$work/run/csv/energy.csv"; echo

if [[ -n $node && -d $src/tests/node/node_modules ]]; then
  "$fixture" "$work/node" --from "$work/run/energy.mcap" > /dev/null
  "$node" "$src/tests/node/mcap_check.mjs" "$work/node"
else
  echo "note: the Node MCAP check was skipped (node or tests/node/node_modules missing)"
fi
echo "PASS"
